# The cross-language contract: web/src/pack/contract.ts and shaders/contract.glsl are generated
# from the C++ headers that own the numbers (format/contract/gen_contract.py); this test fails,
# naming the file, when either is stale. The tamper test shows the check can fail.
find_program(LIMNER_PYTHON3 NAMES python3 REQUIRED)
add_test(NAME contract_is_fresh
         COMMAND ${LIMNER_PYTHON3} ${PROJECT_SOURCE_DIR}/format/contract/gen_contract.py --check)
add_test(NAME contract_check_sees_a_stale_file
         COMMAND ${CMAKE_COMMAND} -DPYTHON=${LIMNER_PYTHON3} -DSOURCE=${PROJECT_SOURCE_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/stale -P ${CMAKE_CURRENT_SOURCE_DIR}/stale_contract_test.cmake)
