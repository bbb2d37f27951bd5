# render_bench: seconds per frame (slice, volume) headless on EGL, GPU texture memory by section,
# open-to-first-frame time, and VTK 9.1 peers (vtk_peer.py under Xvfb) on the same volume.
add_executable(render_bench render_bench.cpp engine_pack.cpp rebrick.cpp)
target_link_libraries(render_bench PRIVATE limner_runtime limner_renderer_flags limner_baker limner_format limner_warnings ZLIB::ZLIB OpenGL::OpenGL)
target_include_directories(render_bench PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)
target_compile_definitions(render_bench PRIVATE LIMNER_SHARED_DATA="${LIMNER_SHARED_DATA}"
                                                LIMNER_BENCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
