# libFuzzer targets of the baker (LIMNER_FUZZ=ON with the baker, clang): the recipe parser, the
# volume readers, the VIEW schema and the MASK codec. scripts/test runs each for a bounded time with its
# dictionary and seed corpus (corpus/<target>/, <target>.dict).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "LIMNER_FUZZ needs clang (CC=clang CXX=clang++)")
endif()
set(LIMNER_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
                      -fsanitize-ignorelist=${CMAKE_CURRENT_SOURCE_DIR}/ubsan_ignore.txt)
set(BAKER ${CMAKE_SOURCE_DIR}/baker)

# The sources under test are built again with the sanitizers and coverage; the format library too
# (the recipe names pack codecs; the decoder's results are Result values).
file(GLOB LIMNER_FUZZ_FORMAT_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/format/src/*.cpp ${CMAKE_SOURCE_DIR}/common/src/*.cpp)
add_library(limner_fuzz_format STATIC ${LIMNER_FUZZ_FORMAT_SOURCES})
target_include_directories(limner_fuzz_format PUBLIC ${CMAKE_SOURCE_DIR}/common/include ${CMAKE_SOURCE_DIR}/format/include)
target_compile_options(limner_fuzz_format PRIVATE ${LIMNER_FUZZ_FLAGS})
target_link_libraries(limner_fuzz_format PRIVATE zstd::libzstd_shared PkgConfig::XXHASH Threads::Threads)

function(limner_baker_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${name}.cpp ${F_SOURCES})
  target_include_directories(${name} PRIVATE ${BAKER}/include ${BAKER}/src ${CMAKE_SOURCE_DIR}/format/view/include
                             ${CMAKE_SOURCE_DIR}/format/mask/include ${CMAKE_SOURCE_DIR}/format/mask/src)
  target_compile_options(${name} PRIVATE ${LIMNER_FUZZ_FLAGS})
  target_link_options(${name} PRIVATE ${LIMNER_FUZZ_FLAGS})
  target_compile_definitions(${name} PRIVATE LIMNER_VERSION_STRING="${PROJECT_VERSION}")
  target_link_libraries(${name} PRIVATE limner_fuzz_format limner_warnings ${F_LIBS})
endfunction()

limner_baker_fuzzer(fuzz_recipe SOURCES ${BAKER}/src/pipeline/recipe.cpp ${CMAKE_SOURCE_DIR}/format/view/src/view_section.cpp
                    LIBS nlohmann_json::nlohmann_json)
file(GLOB LIMNER_FUZZ_IO_SOURCES CONFIGURE_DEPENDS ${BAKER}/src/io/*.cpp)
limner_baker_fuzzer(fuzz_volume_readers SOURCES ${LIMNER_FUZZ_IO_SOURCES}
                    LIBS limner_nifti limner_teem limner_oiio OpenVDB::openvdb ZLIB::ZLIB nlohmann_json::nlohmann_json)
# The VIEW schema (format/view/): parse, write, parse again.
limner_baker_fuzzer(fuzz_view_section SOURCES ${CMAKE_SOURCE_DIR}/format/view/src/view_section.cpp
                    LIBS nlohmann_json::nlohmann_json)
# The MASK codec (encode_object_masks / decode_object_masks), structure-aware: see the target.
limner_baker_fuzzer(fuzz_mask_decoder SOURCES ${CMAKE_SOURCE_DIR}/format/mask/src/mask_vdb.cpp ${CMAKE_SOURCE_DIR}/format/mask/src/mask_distance.cpp
                    LIBS OpenVDB::openvdb TBB::tbb)
