add_executable(test_pipeline test_max_box.cpp test_sample_select.cpp test_recipe.cpp test_bake.cpp
                             test_real_samples.cpp)
target_link_libraries(test_pipeline PRIVATE limner_baker limner_format limner_warnings GTest::gtest_main
                      nlohmann_json::nlohmann_json)
target_compile_definitions(test_pipeline PRIVATE LIMNER_SHARED_DATA="${LIMNER_SHARED_DATA}"
                                                 LIMNER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(test_pipeline DISCOVERY_TIMEOUT 60)
# limner-bake bake on bad sample input, run as a user would (exit code, stderr, no output).
add_executable(test_bake_cli test_bake_cli.cpp)
target_link_libraries(test_bake_cli PRIVATE limner_baker limner_warnings GTest::gtest_main)
target_compile_definitions(test_bake_cli PRIVATE LIMNER_BAKE="$<TARGET_FILE:limner-bake>")
add_dependencies(test_bake_cli limner-bake)
gtest_discover_tests(test_bake_cli)
# The CLI answers --help (usage, exit 0) and --version (the version, exit 0), and refuses a missing
# recipe as bad input: exit 1, one line naming the file.
set(LIMNER_CLI_EXPECT ${CMAKE_CURRENT_SOURCE_DIR}/cli_expect.sh)
add_test(NAME pipeline_cli_help COMMAND ${LIMNER_CLI_EXPECT} 0 "Bake a recipe (JSON) into one illustration pack"
                                         $<TARGET_FILE:limner-bake> bake --help)
add_test(NAME pipeline_cli_version COMMAND ${LIMNER_CLI_EXPECT} 0 "limner-bake ${PROJECT_VERSION}" $<TARGET_FILE:limner-bake> --version)
add_test(NAME pipeline_cli_missing_recipe
         COMMAND ${LIMNER_CLI_EXPECT} 1 "no_such_recipe.json: no such recipe file" $<TARGET_FILE:limner-bake> bake no_such_recipe.json --out x.limner)
# Bake a tiny recipe, render the pack through the runtime's C API (headless EGL on llvmpipe).
if(LIMNER_BUILD_RUNTIME)
  add_executable(test_bake_render test_bake_render.cpp)
  target_link_libraries(test_bake_render PRIVATE limner_baker limner_runtime limner_warnings GTest::gtest_main)
  gtest_discover_tests(test_bake_render PROPERTIES ENVIRONMENT "LIBGL_ALWAYS_SOFTWARE=1" DISCOVERY_TIMEOUT 60)
endif()
