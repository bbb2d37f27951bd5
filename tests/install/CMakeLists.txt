# The runtime as others get it: its ELF contract (exports, SONAME, dependencies), its version,
# an install into a prefix that an out-of-tree app builds against, and the player's .deb.
if(NOT TARGET limner_runtime)
  return()
endif()

add_test(NAME install_runtime_exports_only_c_api
         COMMAND ${CMAKE_COMMAND} -DMODE=exports -DLIB=$<TARGET_FILE:limner_runtime> -DSOVERSION=${LIMNER_SOVERSION}
                 -DHEADER=${PROJECT_SOURCE_DIR}/runtime/include/limner/limner.h -P ${CMAKE_CURRENT_SOURCE_DIR}/check_elf.cmake)
add_test(NAME install_runtime_light_dependencies
         COMMAND ${CMAKE_COMMAND} -DMODE=dependencies -DLIB=$<TARGET_FILE:limner_runtime> -DPLAY=$<TARGET_FILE:limner-play>
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_elf.cmake)

add_executable(limner_version_test version_test.c)
target_link_libraries(limner_version_test PRIVATE limner_runtime)
target_compile_definitions(limner_version_test PRIVATE EXPECTED_VERSION="${PROJECT_VERSION}")
add_test(NAME install_version_matches_project COMMAND limner_version_test)

# Install, then build samples/embed out of tree against the prefix and run it headless. Needs
# every installed target built (as `cmake --build` does).
# Under LIMNER_SANITIZE the installed library needs the sanitizer runtimes: the apps built against
# it out of tree get the same flags.
set(LIMNER_APP_FLAGS "")
if(LIMNER_SANITIZE)
  set(LIMNER_APP_FLAGS "-fsanitize=address,undefined")
endif()
if(TARGET limner-bake)
  add_test(NAME install_embed_out_of_tree
           COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/embed_work
                   -DSAMPLE=${PROJECT_SOURCE_DIR}/samples/embed -DFIXTURE=$<TARGET_FILE:make_runtime_fixture>
                   -DCXX=${CMAKE_CXX_COMPILER} -DCC=${CMAKE_C_COMPILER} -DLIBDIR=${CMAKE_INSTALL_LIBDIR}
                   -DSOVERSION=${LIMNER_SOVERSION} -DVERSION=${PROJECT_VERSION}
                   -DVERSION_TEST_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/version_test.c
                   -DFORMAT_APP=${CMAKE_CURRENT_SOURCE_DIR}/format_app "-DAPP_FLAGS=${LIMNER_APP_FLAGS}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/install_embed_test.cmake)
  set_tests_properties(install_embed_out_of_tree PROPERTIES ENVIRONMENT "LIBGL_ALWAYS_SOFTWARE=1" TIMEOUT 300)
endif()

# The player's .deb (CPack, dpkg-shlibdeps from dpkg-dev): contents and Depends.
find_program(DPKG_SHLIBDEPS dpkg-shlibdeps)
if(DPKG_SHLIBDEPS AND TARGET limner-play)
  add_test(NAME install_player_deb
           COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/deb_work
                   -DCPACK=${CMAKE_CPACK_COMMAND} -DSOVERSION=${LIMNER_SOVERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/deb_test.cmake)
  set_tests_properties(install_player_deb PROPERTIES TIMEOUT 300)
endif()
