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
