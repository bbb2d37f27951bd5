cmake_minimum_required(VERSION 3.25)
project(Limner VERSION 0.1.0 LANGUAGES C CXX)
include(GNUInstallDirs)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(LIMNER_WERROR "Treat warnings as errors" OFF)
option(LIMNER_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LIMNER_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(LIMNER_BUILD_RUNTIME "Build the runtime player (needs GL/EGL)" ON)
option(LIMNER_BUILD_BAKER "Build the baker (needs OpenImageIO, OpenVDB, ...)" ON)
option(LIMNER_BUILD_TESTS "Build the tests" ON)
option(LIMNER_BUILD_BENCH "Build the benchmarks" ON)

# Where the shared real data lives (../shared/data relative to the project root).
set(LIMNER_SHARED_DATA "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "Shared third-party data")

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

add_library(limner_warnings INTERFACE)
target_compile_options(limner_warnings INTERFACE -Wall -Wextra -Wpedantic $<$<BOOL:${LIMNER_WERROR}>:-Werror>)

if(LIMNER_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_SOURCE_DIR}/cmake" "/usr/lib/x86_64-linux-gnu/cmake/OpenVDB")

# All dependencies are found here, once, so their imported targets are visible everywhere.
find_package(PkgConfig REQUIRED)
find_package(zstd CONFIG REQUIRED)            # zstd::libzstd_shared
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)                  # gzip'd NIfTI in the baker and the benches
find_package(nlohmann_json REQUIRED)
find_package(CLI11 CONFIG REQUIRED)         # CLI11::CLI11
if(LIMNER_BUILD_BAKER)
  find_package(TBB REQUIRED)                  # the baker's parallel stages
  find_package(OpenVDB REQUIRED)              # OpenVDB::openvdb: MASK sections and .vdb masks
  # Debian's OpenImageIOConfig.cmake demands OpenCV headers and OIIO's tools; link the library directly.
  find_path(OIIO_INCLUDE_DIR OpenImageIO/imageio.h REQUIRED)
  find_library(OIIO_LIBRARY OpenImageIO REQUIRED)
  find_library(OIIO_UTIL_LIBRARY OpenImageIO_Util REQUIRED)
  add_library(limner_oiio INTERFACE)
  target_include_directories(limner_oiio SYSTEM INTERFACE ${OIIO_INCLUDE_DIR})
  target_link_libraries(limner_oiio INTERFACE ${OIIO_LIBRARY} ${OIIO_UTIL_LIBRARY})
  # Debian's NIFTIConfig.cmake points at /usr/lib instead of the multiarch dir: find the libraries directly.
  find_path(NIFTI_INCLUDE_DIR nifti1_io.h PATH_SUFFIXES nifti REQUIRED)
  find_library(NIFTI_IO_LIBRARY niftiio REQUIRED)
  find_library(NIFTI_ZNZ_LIBRARY znz REQUIRED)
  add_library(limner_nifti INTERFACE)
  target_include_directories(limner_nifti SYSTEM INTERFACE ${NIFTI_INCLUDE_DIR})
  target_link_libraries(limner_nifti INTERFACE ${NIFTI_IO_LIBRARY} ${NIFTI_ZNZ_LIBRARY} z m)
  # Debian's TeemConfig.cmake points at its build tree: link libteem directly.
  find_path(TEEM_INCLUDE_DIR teem/nrrd.h REQUIRED)
  find_library(TEEM_LIBRARY teem PATHS /usr/lib REQUIRED)
  add_library(limner_teem INTERFACE)
  target_link_libraries(limner_teem INTERFACE ${TEEM_LIBRARY})
  find_package(Boost 1.74 REQUIRED)            # Boost.Graph is header-only for max-flow
  find_package(Eigen3 3.3 CONFIG REQUIRED)     # solid synthesis: PCA of example neighbourhoods
  find_package(nanoflann CONFIG REQUIRED)      # solid synthesis: k-d tree nearest-neighbour search
endif()
if(LIMNER_BUILD_RUNTIME)
  set(OpenGL_GL_PREFERENCE GLVND)
  find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
  find_package(glfw3 CONFIG REQUIRED)
  find_package(glm CONFIG REQUIRED)            # glm::glm (header-only vector maths)
  find_package(PNG REQUIRED)
  pkg_check_modules(IMGUI IMPORTED_TARGET imgui)
endif()
if(LIMNER_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
endif()
if(LIMNER_BUILD_BENCH)
  find_package(benchmark QUIET)
endif()

add_subdirectory(common)
add_subdirectory(format)
if(LIMNER_FUZZ)
  add_subdirectory(format/fuzz)
endif()
if(LIMNER_BUILD_BAKER)
  add_subdirectory(baker)
  if(LIMNER_FUZZ)
    add_subdirectory(baker/fuzz)
  endif()
endif()
if(LIMNER_BUILD_RUNTIME)
  add_subdirectory(runtime)
  add_subdirectory(samples/embed)
endif()
if(LIMNER_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(LIMNER_BUILD_BENCH)
  add_subdirectory(bench)
endif()
# cmake --install, find_package(Limner CONFIG), limner.pc and the player's .deb (CPack).
include(LimnerInstall)
