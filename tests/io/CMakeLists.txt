add_executable(test_io test_io.cpp test_truncated.cpp)
target_link_libraries(test_io PRIVATE limner_baker limner_warnings GTest::gtest_main ZLIB::ZLIB)
target_compile_definitions(test_io PRIVATE LIMNER_TEST_DATA="${LIMNER_TEST_DATA}")
gtest_discover_tests(test_io DISCOVERY_TIMEOUT 60)
