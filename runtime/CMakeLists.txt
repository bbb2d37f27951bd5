# The runtime in three targets:
#   limner_runtime_core  OBJECT: every runtime source, compiled once with hidden visibility; the
#                        tests and benches that reach inside (shaders, std140 layout) link it.
#   limner_runtime       SHARED liblimner_runtime.so.<SOVERSION>: those objects plus limner_format_read,
#                        limner_format (safe saves) and limner_format_view (the VIEW schema, on the
#                        header-only nlohmann-json), exporting only the C API (LIMNER_API in limner.h).
#   limner-play          the tool, on the shared library's C API (plus limner_format for `info`).
# The library depends only on format/ (its reader, writer and VIEW schema), GL/EGL (GLVND), zstd, xxHash, GLM and libpng; never on
# the baker, OpenImageIO, OpenVDB, oneTBB, Boost, blosc, GLFW or Dear ImGui (tests/install checks).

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

# limner/version.h: LIMNER_VERSION_MAJOR/MINOR/PATCH/STRING/NUMBER from project(VERSION).
set(LIMNER_GENERATED_INCLUDE ${CMAKE_CURRENT_BINARY_DIR}/include)
configure_file(include/limner/version.h.in ${LIMNER_GENERATED_INCLUDE}/limner/version.h @ONLY)

# The renderer's measurement and comparison switches (renderer_flags.h): for benches and tests,
# not installed.
add_library(limner_renderer_flags INTERFACE)
target_include_directories(limner_renderer_flags INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/measure)

file(GLOB LIMNER_RUNTIME_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(limner_runtime_core OBJECT ${LIMNER_RUNTIME_SOURCES} ${LIMNER_SHADER_HEADER})
set_target_properties(limner_runtime_core PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(limner_runtime_core
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${LIMNER_GENERATED_INCLUDE}
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(limner_runtime_core PUBLIC limner_format_read limner_format limner_format_view OpenGL::OpenGL OpenGL::EGL PNG::PNG glm::glm
                                                 Threads::Threads
                                          PRIVATE limner_warnings limner_renderer_flags)
# SONAME: before 1.0 a minor release may change the ABI, so the SONAME carries MAJOR.MINOR
# (liblimner_runtime.so.0.1); from 1.0 on only MAJOR (liblimner_runtime.so.1).
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(LIMNER_SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
else()
  set(LIMNER_SOVERSION ${PROJECT_VERSION_MAJOR})
endif()
set(LIMNER_SOVERSION ${LIMNER_SOVERSION} PARENT_SCOPE)
add_library(limner_runtime SHARED)
add_library(Limner::runtime ALIAS limner_runtime)
target_link_libraries(limner_runtime PRIVATE limner_runtime_core limner_format limner_format_view limner_format_read)
target_include_directories(limner_runtime PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${LIMNER_GENERATED_INCLUDE}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The version script exports limner_* only (also hiding limner_format_read's symbols and template
# instantiations of std::); --as-needed: no NEEDED entry for a library nothing calls.
set(LIMNER_RUNTIME_MAP ${PROJECT_SOURCE_DIR}/cmake/limner_runtime.map)
target_link_options(limner_runtime PRIVATE LINKER:--version-script=${LIMNER_RUNTIME_MAP} LINKER:--as-needed
                                           LINKER:--no-undefined)
set_property(TARGET limner_runtime APPEND PROPERTY LINK_DEPENDS ${LIMNER_RUNTIME_MAP})
set_target_properties(limner_runtime PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${LIMNER_SOVERSION}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  EXPORT_NAME runtime)

file(GLOB LIMNER_PLAY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tool/*.cpp)
add_executable(limner-play ${LIMNER_PLAY_SOURCES})
target_link_libraries(limner-play PRIVATE limner_runtime limner_format limner_warnings CLI11::CLI11
                                          nlohmann_json::nlohmann_json glfw OpenGL::OpenGL
                                          limner_format_view)
if(TARGET PkgConfig::IMGUI)
  target_link_libraries(limner-play PRIVATE PkgConfig::IMGUI)
  target_compile_definitions(limner-play PRIVATE LIMNER_HAVE_IMGUI=1)
endif()
# Installed tools find the library beside them: PREFIX/bin/../lib.
set_target_properties(limner-play PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
