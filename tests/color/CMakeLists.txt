add_executable(test_color test_color.cpp test_color_examples.cpp)
target_link_libraries(test_color PRIVATE limner_baker limner_warnings GTest::gtest_main TBB::tbb)
target_compile_definitions(test_color PRIVATE LIMNER_SHARED_DATA="${LIMNER_SHARED_DATA}")
gtest_discover_tests(test_color DISCOVERY_TIMEOUT 60)

# CLI: every bad input gives one clear line, a non-zero exit and no output file.
set(CLI_DIR ${CMAKE_CURRENT_BINARY_DIR}/cli_fixtures)
set(D ${LIMNER_SHARED_DATA})
add_test(NAME transfer_cli_fixtures
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/make_fixtures.sh ${CLI_DIR})
set_tests_properties(transfer_cli_fixtures PROPERTIES FIXTURES_SETUP transfer_cli)
set(CT ${D}/segmented/totalseg_abdomen_ct_122x101x30_i16.nii.gz)
set(CT_SEG ${D}/segmented/totalseg_abdomen_ct_seg_122x101x30_u8.nii.gz)
set(MR_SEG ${D}/segmented/totalseg_abdomen_mr_seg_117x91x20_u8.nii.gz)
set(EXAMPLE ${D}/textures/embark_unsplash_1.jpg)
set(EXPECT ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.sh)
function(transfer_bad_input name expected)
  add_test(NAME transfer_cli_${name}
           COMMAND bash ${EXPECT} ${CLI_DIR}/out_${name}.nii.gz "${expected}" $<TARGET_FILE:limner-bake> transfer ${ARGN}
                   --out ${CLI_DIR}/out_${name}.nii.gz)
  set_tests_properties(transfer_cli_${name} PROPERTIES FIXTURES_REQUIRED transfer_cli)
endfunction()
transfer_bad_input(missing_source "missing.nii.gz: no such file" --source ${CLI_DIR}/missing.nii.gz --example ${EXAMPLE})
transfer_bad_input(unreadable_source "junk.nii.gz: not a readable NIfTI" --source ${CLI_DIR}/junk.nii.gz --example ${EXAMPLE})
transfer_bad_input(missing_example "nothere.png: no such file" --source ${CT} --example ${CLI_DIR}/nothere.png)
transfer_bad_input(unreadable_example "junk.png: cannot read image" --source ${CT} --example ${CLI_DIR}/junk.png)
transfer_bad_input(label_dims_mismatch "122x101x30 voxels but totalseg_abdomen_mr_seg_117x91x20_u8.nii.gz is 117x91x20"
                   --source ${CT} --labels ${MR_SEG} --label 1 --example ${EXAMPLE})
transfer_bad_input(label_absent "label 999 does not occur" --source ${CT} --labels ${CT_SEG} --label 999 --example ${EXAMPLE})
transfer_bad_input(empty_box "does not lie inside" --source ${CT} --box 0,0,0,0,10,10 --example ${EXAMPLE})
transfer_bad_input(box_outside "does not lie inside" --source ${CT} --box 100,0,0,50,10,10 --example ${EXAMPLE})
transfer_bad_input(empty_example_region "example region is empty" --source ${CT} --example ${CLI_DIR}/grey.pgm
                   --example-mask ${CLI_DIR}/black.pgm)
transfer_bad_input(flat_example "no colour variance" --source ${CT} --example ${CLI_DIR}/flat.pgm)
transfer_bad_input(nan_voxel "nan.raw: source has a NaN voxel at (1,0,0)" --source ${CLI_DIR}/nan.raw --example ${EXAMPLE})
transfer_bad_input(inf_voxel "inf.raw: source has a infinite voxel" --source ${CLI_DIR}/inf.raw --example ${EXAMPLE})
transfer_bad_input(threshold_zero "--threshold must lie strictly between 0 and 1" --source ${CT} --example ${EXAMPLE} --threshold 0)
transfer_bad_input(threshold_one "--threshold must lie strictly between 0 and 1" --source ${CT} --example ${EXAMPLE} --threshold 1.5)
transfer_bad_input(labels_without_label "--labels and --label go together" --source ${CT} --labels ${CT_SEG} --example ${EXAMPLE})
transfer_bad_input(float_labels "float.raw: labels must be integers" --source ${CLI_DIR}/float.raw --labels ${CLI_DIR}/float.raw
                   --label 1 --example ${EXAMPLE})
transfer_bad_input(no_alpha "has no alpha channel" --source ${CT} --example ${EXAMPLE} --example-alpha)
add_test(NAME transfer_cli_unwritable_out
         COMMAND bash ${EXPECT} /nonexistent-limner/out.nii.gz "out.nii.gz: cannot write" $<TARGET_FILE:limner-bake> transfer
                 --source ${CT} --box 0,0,0,20,20,10 --example ${EXAMPLE} --out /nonexistent-limner/out.nii.gz)

# And one good run through the CLI on real data: liver (label 5) of the TotalSegmentator CT.
add_test(NAME transfer_cli_liver
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/expect_success.sh ${CLI_DIR}/liver $<TARGET_FILE:limner-bake> transfer
                 --source ${CT} --labels ${CT_SEG} --label 5 --example ${D}/colour/cptac_brca_he_wsi_1680x1547.png
                 --out ${CLI_DIR}/liver.nii.gz --report ${CLI_DIR}/liver.json --plot ${CLI_DIR}/liver.svg)
set_tests_properties(transfer_cli_liver PROPERTIES FIXTURES_REQUIRED transfer_cli)
