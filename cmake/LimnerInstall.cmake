# Install rules, the exported CMake package, limner.pc and the player's Debian package.
#   component player: bin/limner-play and the runtime's liblimner_runtime.so.<SOVERSION> (the .deb)
#   component dev:    headers, the liblimner_runtime.so link, liblimner_format.a, liblimner_format_read.a and
#                     liblimner_common.a, the CMake package, limner.pc
#   component baker:  bin/limner-bake
# `cmake --install build --prefix P` installs all three.
include(CMakePackageConfigHelpers)
set(LIMNER_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/Limner)

if(TARGET limner_runtime)
  install(TARGETS limner_runtime EXPORT LimnerTargets
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT player NAMELINK_COMPONENT dev)
  install(FILES ${PROJECT_SOURCE_DIR}/runtime/include/limner/limner.h ${PROJECT_SOURCE_DIR}/runtime/include/limner/limner.hpp
                ${PROJECT_BINARY_DIR}/runtime/include/limner/version.h
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/limner COMPONENT dev)
endif()
if(TARGET limner-play)
  install(TARGETS limner-play RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT player)
endif()
if(TARGET limner-bake)
  install(TARGETS limner-bake RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT baker)
endif()

# Limner::format: the static pack reader/writer, for apps that read packs themselves (limner-play's
# `info` does). Its users also link zstd and xxHash, found again by LimnerConfig.cmake.
add_library(Limner::format ALIAS limner_format)
set_target_properties(limner_format PROPERTIES EXPORT_NAME format)
set_target_properties(limner_format_read PROPERTIES EXPORT_NAME format_read)
set_target_properties(limner_common PROPERTIES EXPORT_NAME common)
install(TARGETS limner_format limner_format_read limner_common EXPORT LimnerTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/format/include/limner ${PROJECT_SOURCE_DIR}/common/include/limner
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev FILES_MATCHING PATTERN "*.h")

install(EXPORT LimnerTargets NAMESPACE Limner:: DESTINATION ${LIMNER_CMAKE_DIR} COMPONENT dev)
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/LimnerConfig.cmake.in ${PROJECT_BINARY_DIR}/LimnerConfig.cmake
                              INSTALL_DESTINATION ${LIMNER_CMAKE_DIR})
# Before 1.0 only the same MAJOR.MINOR is compatible (as the SONAME says).
write_basic_package_version_file(${PROJECT_BINARY_DIR}/LimnerConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/LimnerConfig.cmake ${PROJECT_BINARY_DIR}/LimnerConfigVersion.cmake
        DESTINATION ${LIMNER_CMAKE_DIR} COMPONENT dev)

# limner.pc, relocatable: prefix is found from the .pc file's own directory.
file(RELATIVE_PATH LIMNER_PC_TO_PREFIX /root/${CMAKE_INSTALL_LIBDIR}/pkgconfig /root)
string(REGEX REPLACE "/$" "" LIMNER_PC_TO_PREFIX "${LIMNER_PC_TO_PREFIX}")
configure_file(${CMAKE_CURRENT_LIST_DIR}/limner.pc.in ${PROJECT_BINARY_DIR}/limner.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/limner.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT dev)

# The player's .deb: `cmake --build build/release --target package` writes limner-play_VERSION_ARCH.deb.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME limner-play)
set(CPACK_PACKAGE_VENDOR "Limner")
set(CPACK_PACKAGE_CONTACT "Limner developers <limner@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Limner player: illustrative volume rendering of Limner packs")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL player)
set(CPACK_DEBIAN_PLAYER_PACKAGE_NAME limner-play)
set(CPACK_DEBIAN_PLAYER_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
# Depends from the ELF files (dpkg-shlibdeps, from dpkg-dev): only the runtime libraries they load.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS_PRIVATE_DIRS ${PROJECT_BINARY_DIR}/runtime)
include(CPack)
