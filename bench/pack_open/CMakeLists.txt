# pack_open: open/validate time vs pack size, xxHash64 throughput, zstd on a real volume.
if(NOT TARGET ZLIB::ZLIB)
  message(STATUS "bench/pack_open skipped: ZLIB::ZLIB is found with the baker (LIMNER_BUILD_BAKER=ON)")
  return()
endif()
add_executable(pack_open pack_open.cpp)
target_link_libraries(pack_open PRIVATE limner_format limner_warnings ZLIB::ZLIB)
target_compile_definitions(pack_open PRIVATE LIMNER_SHARED_DATA="${LIMNER_SHARED_DATA}")
