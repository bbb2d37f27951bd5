add_executable(test_pipeline test_max_box.cpp test_recipe.cpp test_bake.cpp)
target_link_libraries(test_pipeline PRIVATE limner_baker limner_format limner_warnings GTest::gtest_main
                      nlohmann_json::nlohmann_json)
target_compile_definitions(test_pipeline PRIVATE LIMNER_SHARED_DATA="${LIMNER_SHARED_DATA}")
gtest_discover_tests(test_pipeline DISCOVERY_TIMEOUT 60)
