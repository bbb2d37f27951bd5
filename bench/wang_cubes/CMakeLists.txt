add_executable(wang_cubes wang_cubes.cpp)
target_link_libraries(wang_cubes PRIVATE limner_baker limner_warnings TBB::tbb)
target_compile_definitions(wang_cubes PRIVATE LIMNER_SHARED_DATA="${LIMNER_SHARED_DATA}")
