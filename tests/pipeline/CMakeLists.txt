add_executable(test_pipeline test_max_box.cpp test_sample_select.cpp test_recipe.cpp test_bake.cpp
                             test_real_samples.cpp)
target_link_libraries(test_pipeline PRIVATE limner_baker limner_format limner_warnings GTest::gtest_main
                      nlohmann_json::nlohmann_json)
target_compile_definitions(test_pipeline PRIVATE LIMNER_SHARED_DATA="${LIMNER_SHARED_DATA}"
                                                 LIMNER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(test_pipeline DISCOVERY_TIMEOUT 60)
# limner-bake bake on bad sample input, run as a user would (exit code, stderr, no output).
add_executable(test_bake_cli test_bake_cli.cpp)
target_link_libraries(test_bake_cli PRIVATE limner_baker limner_warnings GTest::gtest_main)
target_compile_definitions(test_bake_cli PRIVATE LIMNER_BAKE="$<TARGET_FILE:limner-bake>")
add_dependencies(test_bake_cli limner-bake)
gtest_discover_tests(test_bake_cli)
# The CLI answers --help and --version, and refuses a missing recipe without a crash.
add_test(NAME pipeline_cli_help COMMAND limner-bake bake --help)
add_test(NAME pipeline_cli_version COMMAND limner-bake --version)
add_test(NAME pipeline_cli_missing_recipe COMMAND limner-bake bake no_such_recipe.json --out x.limner)
set_tests_properties(pipeline_cli_missing_recipe PROPERTIES WILL_FAIL TRUE)
# The MASK section's per-object level sets (encode/decode, refusals), with OpenVDB to look inside.
add_executable(test_mask_vdb test_mask_vdb.cpp)
target_link_libraries(test_mask_vdb PRIVATE limner_baker limner_warnings OpenVDB::openvdb TBB::tbb GTest::gtest_main)
gtest_discover_tests(test_mask_vdb)
