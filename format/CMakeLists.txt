# limner_format: the pack format. Depends on zstd and xxHash only.
file(GLOB LIMNER_FORMAT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(limner_format STATIC ${LIMNER_FORMAT_SOURCES})
target_include_directories(limner_format PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# limner_warnings only while building: the installed package (cmake/LimnerInstall.cmake) has no such target.
target_link_libraries(limner_format PRIVATE $<BUILD_INTERFACE:limner_warnings> zstd::libzstd_shared PkgConfig::XXHASH Threads::Threads)
