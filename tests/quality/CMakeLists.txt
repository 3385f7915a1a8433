# Quality programs (public API only): psb_humans measures the PSB metrics of
# humans against humans, quality scores decomposers on every synthetic shape
# and PSB model. Their ctest entries use small sizes and baselines so that
# they stay well under a minute; run them by hand for the full sizes.
add_library(mdc_quality_common STATIC qcommon.c)
target_compile_options(mdc_quality_common PRIVATE ${MDC_WARNINGS})
target_link_libraries(mdc_quality_common PUBLIC meshdecomp_static)
if(MDC_LIBM)
  target_link_libraries(mdc_quality_common PUBLIC m)
endif()

foreach(_q quality psb_humans)
  add_executable(${_q} ${_q}.c)
  target_compile_options(${_q} PRIVATE ${MDC_WARNINGS})
  target_link_libraries(${_q} PRIVATE mdc_quality_common)
endforeach()

set(_mdc_psb_dir "${MDC_SHARED_DIR}/data/meshes")

# The baselines over every shape at ~2k faces and every PSB model present:
# one segment must score the known RI of ~0.683 on the PSB models (within
# 0.02), and every shape must appear in the table.
add_test(NAME quality_baselines
  COMMAND quality --decomposer one --decomposer parts --faces 2000
          --psb-dir "${_mdc_psb_dir}" --psb-ri-mean 0.6633:0.7033 --max-ri 0.95)
set_tests_properties(quality_baselines PROPERTIES TIMEOUT 120)

# Humans against humans and one segment against humans, checked against
# docs/metrics.md; exits 77 (skipped) without the shared data.
add_test(NAME quality_psb_humans COMMAND psb_humans --psb-dir "${_mdc_psb_dir}" --check)
set_tests_properties(quality_psb_humans PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)

# segcompare end to end: the value segeval gives for plier humans 0 vs 1
# (tests/test_metrics.c), and one line of error on a label file of the
# wrong length.
if(TARGET segcompare AND EXISTS "${_mdc_psb_dir}/psb_plier_201.obj")
  set(_seg "${_mdc_psb_dir}/seg/psb_plier_201")
  add_test(NAME segcompare_psb COMMAND segcompare --json "${_mdc_psb_dir}/psb_plier_201.obj"
           "${_seg}/201_0.seg" "${_seg}/201_1.seg")
  set_tests_properties(segcompare_psb PROPERTIES
    PASS_REGULAR_EXPRESSION "\"RI\": 0\\.0267165996, \"HD\": 0\\.0583452211")
  add_test(NAME segcompare_bad_input COMMAND segcompare "${_mdc_psb_dir}/psb_plier_201.obj"
           "${_mdc_psb_dir}/seg/psb_ant_81/81_0.seg" "${_seg}/201_1.seg")
  set_tests_properties(segcompare_bad_input PROPERTIES
    PASS_REGULAR_EXPRESSION "^segcompare: [^\n]*81_0\\.seg:8971: [^\n]*\n$")
  add_test(NAME segcompare_bad_input_status COMMAND segcompare "${_mdc_psb_dir}/psb_plier_201.obj"
           "${_mdc_psb_dir}/seg/psb_ant_81/81_0.seg" "${_seg}/201_1.seg")
  set_tests_properties(segcompare_bad_input_status PROPERTIES WILL_FAIL ON)
endif()

# The paper's decomposer through the harness, with issue 6's PSB goal: a
# mean RI error of at most 0.15 over the four models and none above 0.25,
# and every gated synthetic shape with its exact part count (the animal and
# the hand are scored by RI in tests/test_decompose.c instead). Without the
# shared data only the shapes run.
add_test(NAME quality_li2001_psb
  COMMAND quality --decomposer li2001 --no-shapes --psb-dir "${_mdc_psb_dir}"
          --psb-ri-mean 0:0.15 --max-ri 0.25)
add_test(NAME quality_li2001_shapes
  COMMAND quality --decomposer li2001 --no-psb --exact-parts
          --shapes capsule,step,neck,bent,dumbbell,y,jack4,jack6,table)
set_tests_properties(quality_li2001_psb quality_li2001_shapes PROPERTIES TIMEOUT 300)

# Issue 16's gate on the PSB training set (the four models above and the
# 57 of the benchmark's own folder, 19 categories): the mean RI error over
# the 61 models may rise at most 0.005 above the figure recorded in
# docs/algorithm.md ("Beyond the paper"), and no category's mean may pass
# the worst recorded there. Skipped without the shared data.
set(_mdc_psb_train "${MDC_SHARED_DIR}/data/psb")
add_test(NAME quality_psb_training
  COMMAND quality --decomposer li2001 --no-shapes --psb-dir "${_mdc_psb_dir}" --psb-dir "${_mdc_psb_train}"
          --skip-without-psb --psb-ri-mean 0:0.1384 --max-category-ri 0.30)
set_tests_properties(quality_psb_training PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
