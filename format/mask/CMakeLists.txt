# limner_format_mask: the MASK section's codec (SPEC.md "MASK"), on OpenVDB and its oneTBB. A
# sub-target so that the reader core stays zstd + xxHash; the baker and its tests link it, the
# runtime not (it draws from LABL and BNDY).
add_library(limner_format_mask STATIC src/mask_vdb.cpp src/mask_distance.cpp)
target_include_directories(limner_format_mask PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(limner_format_mask PUBLIC limner_format_read PRIVATE limner_warnings OpenVDB::openvdb TBB::tbb)
