add_executable(test_cubes test_graph_cut.cpp test_synthesis.cpp test_compose.cpp)
target_link_libraries(test_cubes PRIVATE limner_baker limner_warnings GTest::gtest_main TBB::tbb)
target_include_directories(test_cubes PRIVATE ${CMAKE_SOURCE_DIR}/baker/src)
gtest_discover_tests(test_cubes)
