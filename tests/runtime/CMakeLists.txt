# Runtime tests: EGL + llvmpipe, no GPU. Synthetic packs come from fixture.cpp (the MASK
# encoder, format/mask, in fixture_mask.cpp).
add_library(limner_runtime_fixture STATIC fixture.cpp fixture_mask.cpp)
target_include_directories(limner_runtime_fixture PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(limner_runtime_fixture PUBLIC limner_format PRIVATE limner_warnings limner_format_mask)

add_executable(make_runtime_fixture make_fixture_main.cpp)
target_link_libraries(make_runtime_fixture PRIVATE limner_runtime_fixture limner_warnings)

add_executable(limner_runtime_tests test_runtime.cpp test_slice_reference.cpp test_std140.cpp test_outline.cpp test_seamless.cpp
                                    test_object_table.cpp test_program_cache.cpp
                                    test_bricks.cpp test_gradient_pass.cpp test_voxel_stream.cpp)
target_link_libraries(limner_runtime_tests PRIVATE limner_runtime_core limner_renderer_flags limner_runtime_fixture limner_baker limner_warnings
                                                   GTest::gtest_main OpenGL::OpenGL OpenGL::EGL)
target_include_directories(limner_runtime_tests PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src
                                                        ${PROJECT_BINARY_DIR}/runtime/generated)
gtest_discover_tests(limner_runtime_tests PROPERTIES ENVIRONMENT "LIBGL_ALWAYS_SOFTWARE=1" DISCOVERY_TIMEOUT 60)

# The tool on good and bad packs: errors must be non-zero exits with a message, never crashes.
add_test(NAME runtime_cli_render_errors
         COMMAND ${CMAKE_COMMAND} -DPLAY=$<TARGET_FILE:limner-play> -DFIXTURE=$<TARGET_FILE:make_runtime_fixture>
                 -DBAKE=$<TARGET_FILE:limner-bake> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work -DGOLDEN=${PROJECT_SOURCE_DIR}/tests/golden -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_render_test.cmake)
set_tests_properties(runtime_cli_render_errors PROPERTIES ENVIRONMENT "LIBGL_ALWAYS_SOFTWARE=1")

# Named views: view = options byte for byte, safe saves, refusals; a save killed mid-write.
find_program(SETPRIV setpriv)
add_test(NAME runtime_cli_views
         COMMAND ${CMAKE_COMMAND} -DPLAY=$<TARGET_FILE:limner-play> -DFIXTURE=$<TARGET_FILE:make_runtime_fixture>
                 -DSETPRIV=${SETPRIV} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/views_work -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_views_test.cmake)
add_test(NAME runtime_views_kill_during_save
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/views_kill_test.sh $<TARGET_FILE:limner-play> $<TARGET_FILE:make_runtime_fixture>
                 ${CMAKE_CURRENT_BINARY_DIR}/views_kill_work)
set_tests_properties(runtime_cli_views runtime_views_kill_during_save PROPERTIES ENVIRONMENT "LIBGL_ALWAYS_SOFTWARE=1")

# The windowed viewer under a virtual X server (Xvfb, from scripts/setup), when one is installed.
find_program(XVFB_RUN xvfb-run)
if(XVFB_RUN)
  add_test(NAME runtime_cli_view_xvfb
           COMMAND ${CMAKE_COMMAND} -DPLAY=$<TARGET_FILE:limner-play> -DFIXTURE=$<TARGET_FILE:make_runtime_fixture>
                   -DXVFB_RUN=${XVFB_RUN} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/view_work -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_view_test.cmake)
  set_tests_properties(runtime_cli_view_xvfb PROPERTIES ENVIRONMENT "LIBGL_ALWAYS_SOFTWARE=1")
endif()

# The embedding sample (built from the top level) is run under Xvfb with the runtime tests.
if(XVFB_RUN)
  add_test(NAME runtime_embed_sample_xvfb
           COMMAND sh -c "\"$1\" \"$2\" && \"$3\" -a -s '-screen 0 800x600x24 -noreset' \"$4\" \"$2\" --frames 3" embed
                   $<TARGET_FILE:make_runtime_fixture> ${CMAKE_CURRENT_BINARY_DIR}/embed_fixture.limner ${XVFB_RUN}
                   $<TARGET_FILE:limner_embed_sample>)
  set_tests_properties(runtime_embed_sample_xvfb PROPERTIES ENVIRONMENT "LIBGL_ALWAYS_SOFTWARE=1")
endif()
