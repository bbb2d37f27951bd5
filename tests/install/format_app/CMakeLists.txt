# An app on the installed Limner::format (static): its zstd and xxHash come through LimnerConfig.cmake.
cmake_minimum_required(VERSION 3.25)
project(limner_format_app LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(Limner CONFIG REQUIRED)
add_executable(format_app main.cpp)
target_link_libraries(format_app PRIVATE Limner::format)
