# Benchmarks: run by hand, never by ctest. They print medians.
function(mdc_add_bench name)
  add_executable(bench_${name} bench_${name}.c ${ARGN})
  target_include_directories(bench_${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(bench_${name} PRIVATE meshdecomp_static)
  if(MDC_LIBM)
    target_link_libraries(bench_${name} PRIVATE m)
  endif()
endfunction()

mdc_add_bench(render)
mdc_add_bench(load)
