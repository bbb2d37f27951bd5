# libFuzzer targets for the pack reader and the section views (LIMNER_FUZZ=ON, clang); scripts/test
# runs them for 30 s and 20 s.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "LIMNER_FUZZ needs clang (CC=clang CXX=clang++)")
endif()
set(LIMNER_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)

# The reader's sources are built again with the sanitizers and coverage instrumentation.
file(GLOB LIMNER_FUZZ_FORMAT_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/format/src/*.cpp)
add_executable(fuzz_pack_reader fuzz_pack_reader.cpp ${LIMNER_FUZZ_FORMAT_SOURCES})
target_include_directories(fuzz_pack_reader PRIVATE ${CMAKE_SOURCE_DIR}/format/include ${CMAKE_SOURCE_DIR}/format/src
                                                   ${CMAKE_SOURCE_DIR}/tests/format)  # reseal.h
target_compile_options(fuzz_pack_reader PRIVATE ${LIMNER_FUZZ_FLAGS})
target_link_options(fuzz_pack_reader PRIVATE ${LIMNER_FUZZ_FLAGS})
target_link_libraries(fuzz_pack_reader PRIVATE limner_warnings zstd::libzstd_shared PkgConfig::XXHASH Threads::Threads)

# libFuzzer target for the section views (pack_views.h). scripts/test runs it for 20 s with
# pack.dict and the seeds in corpus/ (views_*.limner come from tests/format/make_fuzz_seeds.cpp).
add_executable(fuzz_pack_views fuzz_pack_views.cpp ${LIMNER_FUZZ_FORMAT_SOURCES})
target_include_directories(fuzz_pack_views PRIVATE ${CMAKE_SOURCE_DIR}/format/include ${CMAKE_SOURCE_DIR}/format/src
                                                  ${CMAKE_SOURCE_DIR}/tests/format)  # reseal.h
target_compile_options(fuzz_pack_views PRIVATE ${LIMNER_FUZZ_FLAGS})
target_link_options(fuzz_pack_views PRIVATE ${LIMNER_FUZZ_FLAGS})
target_link_libraries(fuzz_pack_views PRIVATE limner_warnings zstd::libzstd_shared PkgConfig::XXHASH Threads::Threads)
