add_executable(test_cubes test_graph_cut.cpp test_synthesis.cpp test_compose.cpp)
target_link_libraries(test_cubes PRIVATE limner_baker limner_warnings GTest::gtest_main TBB::tbb)
target_include_directories(test_cubes PRIVATE ${CMAKE_SOURCE_DIR}/baker/src)
gtest_discover_tests(test_cubes)

add_executable(test_cubes_cli test_cli.cpp)
target_link_libraries(test_cubes_cli PRIVATE limner_baker limner_warnings GTest::gtest_main)
target_compile_definitions(test_cubes_cli PRIVATE LIMNER_BAKE="$<TARGET_FILE:limner-bake>"
                                                  LIMNER_SHARED_DATA="${LIMNER_SHARED_DATA}")
add_dependencies(test_cubes_cli limner-bake)
gtest_discover_tests(test_cubes_cli)
