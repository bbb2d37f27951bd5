# limner_baker: colour transfer, Wang cubes, the bake pipeline. Never includes GL.
# Heavy libraries (OpenImageIO, OpenVDB) are each behind one adapter .cpp.
file(GLOB_RECURSE LIMNER_BAKER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(limner_baker STATIC ${LIMNER_BAKER_SOURCES})
target_include_directories(limner_baker PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                        PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(limner_baker
  PUBLIC limner_format limner_format_view limner_format_mask
  PRIVATE limner_warnings limner_oiio OpenVDB::openvdb TBB::tbb Boost::headers Eigen3::Eigen nanoflann::nanoflann limner_nifti
          limner_teem ZLIB::ZLIB nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(limner_baker PRIVATE LIMNER_VERSION_STRING="${PROJECT_VERSION}")

file(GLOB LIMNER_BAKE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(limner-bake ${LIMNER_BAKE_CLI_SOURCES})
target_include_directories(limner-bake PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)  # small_helpers.h
target_link_libraries(limner-bake PRIVATE limner_baker limner_warnings CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb)
target_compile_definitions(limner-bake PRIVATE LIMNER_VERSION_STRING="${PROJECT_VERSION}")
