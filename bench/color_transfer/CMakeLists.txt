add_executable(color_transfer color_transfer.cpp)
target_link_libraries(color_transfer PRIVATE limner_baker limner_warnings TBB::tbb)
target_compile_definitions(color_transfer PRIVATE LIMNER_SHARED_DATA="${LIMNER_SHARED_DATA}")
