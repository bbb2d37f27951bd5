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
# frame, byte for byte what `render` writes for the same view (8 frames: yaw 60 + 7 * 45). The
# image is framed beside the panel (340 window pixels at the left): 800 - 340 = 460 wide.
execute_process(COMMAND ${XVFB_RUN} -a -s "-screen 0 800x600x24 -noreset" ${PLAY} view ${WORK}/fixture.limner
                        --mode volume --size 800x400 --benchmark 8 --screenshot ${WORK}/settled.png
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
if(NOT rc EQUAL 0 OR NOT out MATCHES "view benchmark: 460x400 volume, moving: [0-9.]+ window frames/s")
  message(FATAL_ERROR "view --benchmark failed (${rc}): ${out} ${err}")
endif()
execute_process(COMMAND ${PLAY} render ${WORK}/fixture.limner --quiet --mode volume --size 460x400 --camera 375,25
                        --out ${WORK}/rendered.png RESULT_VARIABLE rc ERROR_VARIABLE err TIMEOUT 120)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "render failed (${rc}): ${err}")
endif()
file(SHA256 ${WORK}/settled.png settled)
file(SHA256 ${WORK}/rendered.png rendered)
if(NOT settled STREQUAL rendered)
  message(FATAL_ERROR "the settled view frame differs from render's")
endif()

# The windowed save path: a --script tunes the look, saves a view and the look; the
# saved view renders headless exactly as the same options do, and the look is in OBJS.
execute_process(COMMAND ${PLAY} info ${WORK}/fixture.limner --json OUTPUT_VARIABLE before_json)
file(WRITE ${WORK}/tune.script "hide green\nopacity red 0.4\norbit 120 30 1.1\nsave-view tuned\nsave-look\n")
execute_process(COMMAND ${XVFB_RUN} -a -s "-screen 0 800x600x24 -noreset" ${PLAY} view ${WORK}/fixture.limner
                        --size 320x240 --script ${WORK}/tune.script
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
if(NOT rc EQUAL 0 OR NOT out MATCHES "saved view 'tuned'" OR NOT out MATCHES "saved the look")
  message(FATAL_ERROR "view --script failed (${rc}): ${out} ${err}")
endif()
foreach(args "--view;tuned" "--hide;green;--opacity;red=0.4;--camera;120,30,1.1" "--camera;120,30,1.1")
  string(MD5 tag "${args}")
  execute_process(COMMAND ${PLAY} render ${WORK}/fixture.limner ${args} --size 96x80 --quiet --out ${WORK}/${tag}.png
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "render ${args}: ${err}")
  endif()
  file(SHA256 ${WORK}/${tag}.png sum)
  list(APPEND sums ${sum})
endforeach()
list(GET sums 0 view_sum)
list(GET sums 1 options_sum)
list(GET sums 2 look_sum)
if(NOT view_sum STREQUAL options_sum)
  message(FATAL_ERROR "the view saved from the window renders differently from its options")
endif()
if(NOT look_sum STREQUAL options_sum)
  message(FATAL_ERROR "the saved look (OBJS) does not render as the tuned objects")
endif()
execute_process(COMMAND ${PLAY} validate ${WORK}/fixture.limner RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "validate after the window's saves: ${err}")
endif()
# Every section but VIEW, OBJS and OTFN kept its checksum.
execute_process(COMMAND ${PLAY} info ${WORK}/fixture.limner --json OUTPUT_VARIABLE after_json)
foreach(which before after)
  string(JSON n LENGTH "${${which}_json}" sections)
  math(EXPR last "${n} - 1")
  set(${which}_sums)
  foreach(i RANGE ${last})
    string(JSON kind GET "${${which}_json}" sections ${i} kind)
    string(JSON sum GET "${${which}_json}" sections ${i} checksum)
    if(NOT kind MATCHES "^(VIEW|OBJS|OTFN)$")
      list(APPEND ${which}_sums "${kind}:${sum}")
    endif()
  endforeach()
endforeach()
if(NOT before_sums STREQUAL after_sums)
  message(FATAL_ERROR "the window's saves changed other sections:\n${before_sums}\n${after_sums}")
endif()
# A scripted save under a taken name fails: non-zero exit, the pack byte-identical.
file(SHA256 ${WORK}/fixture.limner before)
file(WRITE ${WORK}/again.script "save-view tuned\n")
execute_process(COMMAND ${XVFB_RUN} -a -s "-screen 0 800x600x24 -noreset" ${PLAY} view ${WORK}/fixture.limner
                        --size 320x240 --script ${WORK}/again.script
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
file(SHA256 ${WORK}/fixture.limner after)
if(rc EQUAL 0 OR NOT err MATCHES "already has a view named 'tuned'" OR NOT before STREQUAL after)
  message(FATAL_ERROR "a duplicate save from the window: exit ${rc}, ${err}")
endif()
