# gradients_bench: GRAD stored in the pack, derived at load by the GPU pass, or computed in the shader.
add_executable(gradients_bench gradients_bench.cpp)
target_link_libraries(gradients_bench PRIVATE limner_runtime limner_format limner_renderer_flags limner_warnings)
