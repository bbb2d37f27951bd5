# limner_format: the pack format. Depends on zstd and xxHash only.
file(GLOB LIMNER_FORMAT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(limner_format STATIC ${LIMNER_FORMAT_SOURCES})
target_include_directories(limner_format PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(limner_format PRIVATE limner_warnings zstd::libzstd_shared PkgConfig::XXHASH Threads::Threads)
