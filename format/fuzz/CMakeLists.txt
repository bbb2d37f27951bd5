# libFuzzer targets for the pack reader and the section views (LIMNER_FUZZ=ON, clang); scripts/test
# runs them for 30 s and 20 s.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "LIMNER_FUZZ needs clang (CC=clang CXX=clang++)")
endif()
set(LIMNER_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)

# The reader's sources (and common/'s) are built again with the sanitizers and coverage instrumentation.
file(GLOB LIMNER_FUZZ_FORMAT_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/format/src/*.cpp ${CMAKE_SOURCE_DIR}/common/src/*.cpp)

# One libFuzzer target over the reader's sources, with reseal.h.
function(limner_format_fuzz_target name)
  add_executable(${name} ${name}.cpp ${LIMNER_FUZZ_FORMAT_SOURCES})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/common/include ${CMAKE_SOURCE_DIR}/format/include
                                             ${CMAKE_SOURCE_DIR}/format/src
                                             ${CMAKE_SOURCE_DIR}/tests/format)  # reseal.h
  target_compile_options(${name} PRIVATE ${LIMNER_FUZZ_FLAGS})
  target_link_options(${name} PRIVATE ${LIMNER_FUZZ_FLAGS})
  target_link_libraries(${name} PRIVATE limner_warnings zstd::libzstd_shared PkgConfig::XXHASH Threads::Threads)
endfunction()
limner_format_fuzz_target(fuzz_pack_reader)

# libFuzzer target for the section views (pack_views.h). scripts/test runs it for 20 s with
# pack.dict and the seeds in corpus/ (views_*.limner come from tests/format/make_fuzz_seeds.cpp).
limner_format_fuzz_target(fuzz_pack_views)
