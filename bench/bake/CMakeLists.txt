add_executable(bake_bench bake_bench.cpp)
target_link_libraries(bake_bench PRIVATE limner_baker limner_format limner_warnings TBB::tbb)
target_compile_definitions(bake_bench PRIVATE LIMNER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
