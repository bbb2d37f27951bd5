# limner_runtime: the embeddable player library (C API). Depends only on limner_format,
# GL/EGL, OpenVDB (mask section, one adapter file) and libpng; never on the baker or OpenImageIO.

# shaders/*.glsl become string literals in shaders_embedded.h at build time.
file(GLOB LIMNER_SHADER_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/shaders/*.glsl)
set(LIMNER_SHADER_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/shaders_embedded.h)
add_custom_command(
  OUTPUT ${LIMNER_SHADER_HEADER}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${LIMNER_SHADER_HEADER} "-DINPUTS=${LIMNER_SHADER_FILES}"
          -P ${PROJECT_SOURCE_DIR}/shaders/embed_shaders.cmake
  DEPENDS ${LIMNER_SHADER_FILES} ${PROJECT_SOURCE_DIR}/shaders/embed_shaders.cmake
  COMMENT "Embedding GLSL shaders"
  VERBATIM)

file(GLOB LIMNER_RUNTIME_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(limner_runtime STATIC ${LIMNER_RUNTIME_SOURCES} ${LIMNER_SHADER_HEADER})
target_include_directories(limner_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                          PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(limner_runtime PUBLIC limner_format_read OpenGL::OpenGL OpenGL::EGL
                                     PRIVATE limner_warnings PNG::PNG OpenVDB::openvdb Threads::Threads)
target_compile_definitions(limner_runtime PRIVATE LIMNER_VERSION_STRING="${PROJECT_VERSION}")
# OpenVDB's headers warn under -Wpedantic; they are system headers for this adapter only.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/mask_vdb.cpp PROPERTIES COMPILE_OPTIONS "-Wno-pedantic")

file(GLOB LIMNER_PLAY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tool/*.cpp)
add_executable(limner-play ${LIMNER_PLAY_SOURCES})
target_link_libraries(limner-play PRIVATE limner_runtime limner_format limner_warnings CLI11::CLI11
                                          nlohmann_json::nlohmann_json glfw)
if(TARGET PkgConfig::IMGUI)
  target_link_libraries(limner-play PRIVATE PkgConfig::IMGUI)
  target_compile_definitions(limner-play PRIVATE LIMNER_HAVE_IMGUI=1)
endif()
target_compile_definitions(limner-play PRIVATE LIMNER_VERSION_STRING="${PROJECT_VERSION}")
