# The embedding sample: a host app on the runtime's C API (through limner.hpp). It builds inside
# the Limner tree and on its own against an installed Limner:
#   cmake -S samples/embed -B build/embed -DCMAKE_PREFIX_PATH=/path/to/prefix && cmake --build build/embed
# With GLFW it opens a window; --headless renders through the library's EGL context either way.
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.25)
  project(limner_embed_sample LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 17)
  find_package(Limner 0.1 CONFIG REQUIRED)
  find_package(glfw3 CONFIG QUIET)
endif()

add_executable(limner_embed_sample main.cpp)
target_link_libraries(limner_embed_sample PRIVATE Limner::runtime)
if(TARGET glfw)
  target_link_libraries(limner_embed_sample PRIVATE glfw)
  target_compile_definitions(limner_embed_sample PRIVATE LIMNER_EMBED_HAVE_GLFW=1)
endif()
if(TARGET limner_warnings)
  target_link_libraries(limner_embed_sample PRIVATE limner_warnings)
endif()
