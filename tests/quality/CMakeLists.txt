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
