# limner_runtime: the embeddable player library (C API). Depends only on limner_format,
# GL/EGL, OpenVDB (mask section) and libpng; never on the baker or OpenImageIO.
file(GLOB LIMNER_RUNTIME_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(limner_runtime STATIC ${LIMNER_RUNTIME_SOURCES})
target_include_directories(limner_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                          PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(limner_runtime PUBLIC limner_format PRIVATE limner_warnings)
target_compile_definitions(limner_runtime PRIVATE LIMNER_VERSION_STRING="${PROJECT_VERSION}")

file(GLOB LIMNER_PLAY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tool/*.cpp)
add_executable(limner-play ${LIMNER_PLAY_SOURCES})
target_link_libraries(limner-play PRIVATE limner_runtime limner_format limner_warnings CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(limner-play PRIVATE LIMNER_VERSION_STRING="${PROJECT_VERSION}")
