# limner-play view for a few frames under xvfb-run, with its panel, writing a screenshot.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
execute_process(COMMAND ${FIXTURE} ${WORK}/fixture.limner RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fixture failed")
endif()
foreach(mode volume slice)
  execute_process(COMMAND ${XVFB_RUN} -a -s "-screen 0 800x600x24 -noreset" ${PLAY} view ${WORK}/fixture.limner
                          --mode ${mode} --size 320x240 --exit-after 3 --screenshot ${WORK}/${mode}.png
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "view --mode ${mode} failed (${rc}): ${err}")
  endif()
  file(READ ${WORK}/${mode}.png magic LIMIT 4 HEX)
  if(NOT magic STREQUAL "89504e47")
    message(FATAL_ERROR "view wrote no PNG screenshot")
  endif()
endforeach()
# Progressive refinement: after a scripted orbit of previews, the settled frame is the full
# frame, byte for byte what `render` writes for the same view (8 frames: yaw 60 + 7 * 45).
execute_process(COMMAND ${XVFB_RUN} -a -s "-screen 0 800x600x24 -noreset" ${PLAY} view ${WORK}/fixture.limner
                        --mode volume --size 320x240 --benchmark 8 --screenshot ${WORK}/settled.png
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
if(NOT rc EQUAL 0 OR NOT out MATCHES "view benchmark: 320x240 volume, moving: [0-9.]+ window frames/s")
  message(FATAL_ERROR "view --benchmark failed (${rc}): ${out} ${err}")
endif()
execute_process(COMMAND ${PLAY} render ${WORK}/fixture.limner --quiet --mode volume --size 320x240 --camera 375,25
                        --out ${WORK}/rendered.png RESULT_VARIABLE rc ERROR_VARIABLE err TIMEOUT 120)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "render failed (${rc}): ${err}")
endif()
file(SHA256 ${WORK}/settled.png settled)
file(SHA256 ${WORK}/rendered.png rendered)
if(NOT settled STREQUAL rendered)
  message(FATAL_ERROR "the settled view frame differs from render's")
endif()
