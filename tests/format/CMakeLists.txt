# Pack format tests. make_golden is built by hand only (it regenerates tests/golden/).
set(LIMNER_GOLDEN_DIR "${CMAKE_SOURCE_DIR}/tests/golden")

add_executable(make_golden EXCLUDE_FROM_ALL make_golden.cpp)
target_link_libraries(make_golden PRIVATE limner_format limner_warnings OpenVDB::openvdb)

add_executable(limner_format_tests test_pack_roundtrip.cpp test_pack_corruption.cpp test_pack_version.cpp
                                   test_pack_golden.cpp test_pack_write.cpp test_pack_boundary.cpp test_pack_views.cpp
                                   test_pack_gpu.cpp)
target_link_libraries(limner_format_tests PRIVATE limner_format limner_warnings GTest::gtest_main)
target_compile_definitions(limner_format_tests PRIVATE LIMNER_GOLDEN_DIR="${LIMNER_GOLDEN_DIR}")
gtest_discover_tests(limner_format_tests DISCOVERY_TIMEOUT 60)

if(TARGET limner-play)
  add_test(NAME format.cli_info_validate
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:limner-play> ${LIMNER_GOLDEN_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/cli_scratch)
endif()

# Seeds of the section-view fuzzer (format/fuzz/corpus/views_*.limner); built by hand only.
add_executable(make_fuzz_seeds EXCLUDE_FROM_ALL make_fuzz_seeds.cpp)
target_link_libraries(make_fuzz_seeds PRIVATE limner_format limner_warnings)
