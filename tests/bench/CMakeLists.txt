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
mdc_add_bench(pages)
target_compile_options(bench_pages PRIVATE ${MDC_WARNINGS})

# ---- contraction and the whole pipeline (issues 4 and 6) ----
set(MDC_BENCH_SHARED "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "Shared data for the benchmarks")
mdc_add_bench(contract)
mdc_add_bench(decompose)
foreach(_b contract decompose)
  target_compile_definitions(bench_${_b} PRIVATE MDC_BENCH_SHARED="${MDC_BENCH_SHARED}")
  target_compile_options(bench_${_b} PRIVATE ${MDC_WARNINGS})
endforeach()

# ---- parameter sensitivity (issue 6's defaults) ----
mdc_add_bench(params)
target_compile_definitions(bench_params PRIVATE MDC_BENCH_SHARED="${MDC_BENCH_SHARED}")

# ---- against meshoptimizer's simplifier (issue 4's goal), when it is there
# (Debian: libmeshoptimizer-dev); a test-only tool, never linked into the
# library ----
find_path(MDC_MESHOPT_INCLUDE meshoptimizer.h)
find_library(MDC_MESHOPT_LIB meshoptimizer)
if(MDC_MESHOPT_INCLUDE AND MDC_MESHOPT_LIB)
  mdc_add_bench(meshopt)
  target_include_directories(bench_meshopt PRIVATE ${MDC_MESHOPT_INCLUDE})
  target_link_libraries(bench_meshopt PRIVATE ${MDC_MESHOPT_LIB})
  target_compile_definitions(bench_meshopt PRIVATE MDC_BENCH_SHARED="${MDC_BENCH_SHARED}")
  target_compile_options(bench_meshopt PRIVATE ${MDC_WARNINGS})
else()
  message(STATUS "meshoptimizer not found: bench_meshopt is not built")
endif()

# ---- the PNG writer against zlib (issue 18), zlib when it is there
# (Debian: zlib1g-dev); the benchmark alone links it, never the library ----
mdc_add_bench(png)
target_compile_definitions(bench_png PRIVATE MDC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(bench_png PRIVATE ${MDC_WARNINGS})
find_package(ZLIB QUIET)
if(ZLIB_FOUND)
  target_compile_definitions(bench_png PRIVATE MDC_BENCH_ZLIB=1)
  target_link_libraries(bench_png PRIVATE ZLIB::ZLIB)
else()
  message(STATUS "zlib not found: bench_png compares with no zlib rows")
endif()

# ---- collision scenarios (issue 17, docs/collision.md) ----
add_executable(collidebench collidebench.c)
target_link_libraries(collidebench PRIVATE meshdecomp_static)
target_compile_options(collidebench PRIVATE ${MDC_WARNINGS})
if(MDC_LIBM)
  target_link_libraries(collidebench PRIVATE m)
endif()
