# lattice_bench: does the cube grid show in rendered slices? Gradient energy at the cube-boundary
# phase over the median phase, for the cube period and unrelated periods, with the atlas gutter
# and with the 1.0 lookup (LIMNER_RENDERER_CLAMP_CUBES) in the same run.
if(NOT TARGET limner_runtime)
  return()
endif()
add_executable(lattice_bench lattice_bench.cpp)
target_link_libraries(lattice_bench PRIVATE limner_runtime limner_renderer_flags limner_format limner_warnings)
