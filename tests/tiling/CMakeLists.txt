add_executable(test_tiling test_tiling.cpp)
target_link_libraries(test_tiling PRIVATE limner_baker limner_warnings GTest::gtest_main)
gtest_discover_tests(test_tiling)
