add_executable(test_solid test_solid.cpp)
target_link_libraries(test_solid PRIVATE limner_baker limner_warnings GTest::gtest_main)
gtest_discover_tests(test_solid)
