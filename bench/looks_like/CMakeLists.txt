# looks_like_bench: how much each object's rendered texture looks like its example image
# (docs/cubes.md, "Looks like its example"): bidirectional nearest-patch distance of 5x5 CIELab
# patches at three octaves, over a flat fill's; the same measure as ../shared/tools/looks_like.
if(NOT TARGET limner_runtime OR NOT TARGET limner_baker)
  return()
endif()
add_executable(looks_like_bench looks_like_bench.cpp planes.cpp measure.cpp)
target_link_libraries(looks_like_bench PRIVATE limner_runtime limner_renderer_flags limner_format limner_baker limner_warnings
                                               TBB::tbb nlohmann_json::nlohmann_json)
