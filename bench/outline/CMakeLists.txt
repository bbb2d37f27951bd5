# outline_bench: object outlines in 8 px/voxel slices, nearest-voxel labels vs the BNDY boundary
# field in the same run: share of boundary pixel edges on the voxel grid, area per object.
if(NOT TARGET limner_runtime)
  return()
endif()
add_executable(outline_bench outline_bench.cpp)
target_link_libraries(outline_bench PRIVATE limner_runtime limner_renderer_flags limner_format limner_warnings)
