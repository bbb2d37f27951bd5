# Installs the build tree into a fresh prefix and uses it as an outside app would:
#   1. cmake --install BUILD --prefix WORK/prefix; the installed limner-play and limner-bake run
#      (RPATH $ORIGIN/../lib finds the library)
#   2. samples/embed, configured and built out of tree with find_package(Limner CONFIG)
#      (CMAKE_PREFIX_PATH=prefix), renders FIXTURE headless: exit 0, lit pixels, a PNG
#   3. a view added with the installed limner-play opens the sample at that view; an unknown view
#      and a missing pack make it exit non-zero
#   4. an app on Limner::format (tests/install/format_app) builds and reads the pack
#   5. a C program builds with `pkg-config --cflags --libs limner` against the prefix
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(prefix ${WORK}/prefix)

function(step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${ARGN}\n${out}\n${err}")
  endif()
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

step("install" ${CMAKE_COMMAND} --install ${BUILD} --prefix ${prefix})
foreach(f bin/limner-play bin/limner-bake include/limner/limner.h include/limner/version.h include/limner/pack.h
          ${LIBDIR}/liblimner_runtime.so ${LIBDIR}/liblimner_runtime.so.${SOVERSION} ${LIBDIR}/liblimner_format.a
          ${LIBDIR}/cmake/Limner/LimnerConfig.cmake ${LIBDIR}/pkgconfig/limner.pc)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "install: ${prefix}/${f} is missing")
  endif()
endforeach()
step("installed limner-play --version" ${prefix}/bin/limner-play --version)
if(NOT step_output MATCHES "limner-play ${VERSION}")
  message(FATAL_ERROR "installed limner-play --version printed '${step_output}', not limner-play ${VERSION}")
endif()
step("installed limner-bake --version" ${prefix}/bin/limner-bake --version)

step("configure samples/embed against the prefix"
     ${CMAKE_COMMAND} -S ${SAMPLE} -B ${WORK}/embed -G Ninja -DCMAKE_BUILD_TYPE=Release
     -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_PREFIX_PATH=${prefix}
     "-DCMAKE_CXX_FLAGS=${APP_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${APP_FLAGS}")
file(READ ${WORK}/embed/CMakeCache.txt cache)
if(NOT cache MATCHES "Limner_DIR:PATH=${prefix}/")
  message(FATAL_ERROR "samples/embed did not find Limner in ${prefix}")
endif()
step("build samples/embed" ${CMAKE_COMMAND} --build ${WORK}/embed)
step("make the fixture pack" ${FIXTURE} ${WORK}/fixture.limner)
step("run samples/embed headless" ${WORK}/embed/limner_embed_sample ${WORK}/fixture.limner --headless --frames 3
     --out ${WORK}/frame.png)
message(STATUS "${step_output}")
if(NOT step_output MATCHES "last frame: ([0-9]+) lit pixels, fnv1a64 [0-9a-f]+" OR CMAKE_MATCH_1 LESS 100)
  message(FATAL_ERROR "samples/embed: too few lit pixels in '${step_output}'")
endif()
if(NOT EXISTS ${WORK}/frame.png)
  message(FATAL_ERROR "samples/embed wrote no ${WORK}/frame.png")
endif()
step("run samples/embed for one frame" ${WORK}/embed/limner_embed_sample ${WORK}/fixture.limner --headless --frames 1)
string(REGEX MATCH "fnv1a64 [0-9a-f]+" turning_hash "${step_output}")
# A named view, saved with the installed tool, opens the sample at that view (limner_apply_view).
step("add a view with the installed limner-play"
     ${prefix}/bin/limner-play views ${WORK}/fixture.limner add lesson --camera 200,-35,1.4 --cut x>0.6)
step("run samples/embed at the view" ${WORK}/embed/limner_embed_sample ${WORK}/fixture.limner --view lesson --headless
     --frames 1)
string(REGEX MATCH "fnv1a64 [0-9a-f]+" view_hash "${step_output}")
if(view_hash STREQUAL "" OR view_hash STREQUAL turning_hash)
  message(FATAL_ERROR "samples/embed --view lesson drew the frame it draws without it ('${step_output}')")
endif()
execute_process(COMMAND ${WORK}/embed/limner_embed_sample ${WORK}/fixture.limner --view nope --headless
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "no view named 'nope' \\(the pack has 'lesson'\\)")
  message(FATAL_ERROR "samples/embed --view nope: exit ${rc}, '${err}' (expected non-zero naming the views)")
endif()
execute_process(COMMAND ${WORK}/embed/limner_embed_sample ${WORK}/missing.limner --headless RESULT_VARIABLE rc
                ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "missing.limner")
  message(FATAL_ERROR "samples/embed on a missing pack: exit ${rc}, '${err}' (expected non-zero naming the file)")
endif()

step("configure format_app against the prefix"
     ${CMAKE_COMMAND} -S ${FORMAT_APP} -B ${WORK}/format_app -G Ninja -DCMAKE_BUILD_TYPE=Release
     -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_PREFIX_PATH=${prefix}
     "-DCMAKE_CXX_FLAGS=${APP_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${APP_FLAGS}")
step("build format_app" ${CMAKE_COMMAND} --build ${WORK}/format_app)
step("run format_app" ${WORK}/format_app/format_app ${WORK}/fixture.limner)
if(NOT step_output MATCHES "^[1-9][0-9]* sections")
  message(FATAL_ERROR "format_app printed '${step_output}'")
endif()

set(ENV{PKG_CONFIG_PATH} ${prefix}/${LIBDIR}/pkgconfig)
step("pkg-config limner" pkg-config --cflags --libs limner)
string(STRIP "${step_output}" flags)
separate_arguments(flags UNIX_COMMAND "${flags} ${APP_FLAGS}")
step("cc against limner.pc" ${CC} ${VERSION_TEST_SOURCE} -DEXPECTED_VERSION="${VERSION}" ${flags} -o ${WORK}/version_test)
set(ENV{LD_LIBRARY_PATH} ${prefix}/${LIBDIR})
step("run the pkg-config build" ${WORK}/version_test)
message(STATUS "pkg-config build: ${step_output}")
