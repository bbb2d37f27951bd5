add_executable(test_pipeline test_max_box.cpp test_sample_select.cpp test_recipe.cpp test_bake.cpp
                             test_real_samples.cpp test_bake_views.cpp)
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
# samples/abdomen and samples/brain: their examples are what their scripts make, their recipes valid.
add_executable(test_samples test_samples.cpp)
target_link_libraries(test_samples PRIVATE limner_warnings GTest::gtest_main)
target_compile_definitions(test_samples PRIVATE LIMNER_BAKE="$<TARGET_FILE:limner-bake>"
                                                LIMNER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(test_samples limner-bake)
gtest_discover_tests(test_samples)
# limner-bake upgrade: byte identity of the kept sections, and its refusals as a user sees them.
add_executable(test_upgrade test_upgrade.cpp)
target_link_libraries(test_upgrade PRIVATE limner_baker limner_format limner_warnings GTest::gtest_main)
target_compile_definitions(test_upgrade PRIVATE LIMNER_BAKE="$<TARGET_FILE:limner-bake>" LIMNER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(test_upgrade limner-bake)
gtest_discover_tests(test_upgrade)
# The MASK section's per-object level sets (encode/decode, refusals), with OpenVDB to look inside.
add_executable(test_mask_vdb test_mask_vdb.cpp)
target_link_libraries(test_mask_vdb PRIVATE limner_baker limner_warnings OpenVDB::openvdb TBB::tbb GTest::gtest_main)
gtest_discover_tests(test_mask_vdb)
# An ordinary VDB client reads the MASK section: pyopenvdb (Debian python3-openvdb, scripts/setup)
# checks every object's grid against the label volume, on synthetic labels and the brain sample.
add_executable(mask_vdb_export mask_vdb_export.cpp)
target_include_directories(mask_vdb_export PRIVATE ${CMAKE_SOURCE_DIR}/baker/src)
target_link_libraries(mask_vdb_export PRIVATE limner_baker limner_format limner_warnings TBB::tbb
                      nlohmann_json::nlohmann_json)
# Debian's module is built for /usr/bin/python3, which may not be the first python3 on PATH.
set(LIMNER_PYOPENVDB_PYTHON "")
foreach(py /usr/bin/python3 python3)
  execute_process(COMMAND ${py} -c "import pyopenvdb, numpy" RESULT_VARIABLE py_rc OUTPUT_QUIET ERROR_QUIET)
  if(py_rc EQUAL 0)
    set(LIMNER_PYOPENVDB_PYTHON ${py})
    break()
  endif()
endforeach()
set(check_masks ${CMAKE_CURRENT_SOURCE_DIR}/check_vdb_masks.py)
set(mask_out ${CMAKE_CURRENT_BINARY_DIR}/mask_vdb)
file(MAKE_DIRECTORY ${mask_out}/synthetic ${mask_out}/perturbed ${mask_out}/brain)
if(LIMNER_PYOPENVDB_PYTHON)
  add_test(NAME mask_vdb_pyopenvdb_synthetic
           COMMAND ${LIMNER_PYOPENVDB_PYTHON} ${check_masks} --bake $<TARGET_FILE:limner-bake>
                   $<TARGET_FILE:mask_vdb_export> ${mask_out}/synthetic)
  add_test(NAME mask_vdb_pyopenvdb_catches_a_wrong_count
           COMMAND ${LIMNER_PYOPENVDB_PYTHON} ${check_masks} --perturb $<TARGET_FILE:mask_vdb_export> ${mask_out}/perturbed)
  # Real labels: the brain sample's AAL atlas (Debian mricron-data) grouped into its 7 objects.
  add_test(NAME mask_vdb_pyopenvdb_brain
           COMMAND ${LIMNER_PYOPENVDB_PYTHON} ${check_masks} --bake $<TARGET_FILE:limner-bake>
                   $<TARGET_FILE:mask_vdb_export> ${mask_out}/brain
                   ${CMAKE_SOURCE_DIR}/samples/brain/brain.json)
  set_tests_properties(mask_vdb_pyopenvdb_brain PROPERTIES TIMEOUT 300)
else()
  add_test(NAME mask_vdb_pyopenvdb_synthetic
           COMMAND sh -c "echo 'no python3 imports pyopenvdb and numpy: run scripts/setup (python3-openvdb)' >&2; exit 1")
endif()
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
  target_link_libraries(test_bake_render PRIVATE limner_baker limner_runtime limner_renderer_flags limner_warnings GTest::gtest_main)
  gtest_discover_tests(test_bake_render PROPERTIES ENVIRONMENT "LIBGL_ALWAYS_SOFTWARE=1" DISCOVERY_TIMEOUT 60)
endif()
