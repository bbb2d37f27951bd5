# A minimal GLFW host app embedding the runtime's C API (through limner.hpp).
add_executable(limner_embed_sample main.cpp)
target_link_libraries(limner_embed_sample PRIVATE limner_runtime glfw limner_warnings)
