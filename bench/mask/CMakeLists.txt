# mask_bench: the MASK section on a recipe's labels, the 1.1 Int32Grid (baseline) vs the 1.2 level sets.
if(NOT TARGET limner_baker)
  return()
endif()
add_executable(mask_bench mask_bench.cpp)
target_include_directories(mask_bench PRIVATE ${CMAKE_SOURCE_DIR}/baker/src)
target_link_libraries(mask_bench PRIVATE limner_baker limner_format limner_warnings TBB::tbb)
