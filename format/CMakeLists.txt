# The pack format. Depends on zstd and xxHash only (and common/).
#   limner_format_read: reading, the section views and validation (what a player links);
#   limner_format:      the writers (PackWriter, PackStreamWriter), on top of it.
set(LIMNER_FORMAT_WRITE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/pack_writer.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/pack_write_common.cpp
                                 ${CMAKE_CURRENT_SOURCE_DIR}/src/pack_gpu_write.cpp
                                 ${CMAKE_CURRENT_SOURCE_DIR}/src/pack_rewrite.cpp)
file(GLOB LIMNER_FORMAT_READ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM LIMNER_FORMAT_READ_SOURCES ${LIMNER_FORMAT_WRITE_SOURCES})

# limner_warnings only while building: the installed package (cmake/LimnerInstall.cmake) has no such target.
add_library(limner_format_read STATIC ${LIMNER_FORMAT_READ_SOURCES})
target_include_directories(limner_format_read PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                     $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(limner_format_read PUBLIC limner_common
                                         PRIVATE $<BUILD_INTERFACE:limner_warnings> zstd::libzstd_shared PkgConfig::XXHASH
                                                 Threads::Threads)

add_library(limner_format STATIC ${LIMNER_FORMAT_WRITE_SOURCES})
target_link_libraries(limner_format PUBLIC limner_format_read
                                    PRIVATE $<BUILD_INTERFACE:limner_warnings> zstd::libzstd_shared PkgConfig::XXHASH)

# Sub-targets, each with its one heavy dependency.
add_subdirectory(view)      # VIEW: nlohmann-json
if(LIMNER_BUILD_BAKER)      # OpenVDB is found only for the baker
  add_subdirectory(mask)    # MASK: OpenVDB
endif()
