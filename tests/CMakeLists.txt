# Every test is tests/test_<name>.c, linked against the static library
# (so it may drive internal stages) unless stated otherwise.
set(MDC_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH
    "The shared data folder (meshes, hostile files); tests skip what is missing")

function(mdc_add_test name)
  cmake_parse_arguments(T "SHARED" "TIMEOUT" "SOURCES;ARGS" ${ARGN})
  add_executable(test_${name} test_${name}.c ${T_SOURCES})
  target_compile_options(test_${name} PRIVATE ${MDC_WARNINGS})
  target_include_directories(test_${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(test_${name} PRIVATE
    MDC_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    MDC_TEST_SHARED_DIR="${MDC_SHARED_DIR}"
    MDC_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MDC_TEST_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(T_SHARED)
    target_link_libraries(test_${name} PRIVATE meshdecomp)
  else()
    target_link_libraries(test_${name} PRIVATE meshdecomp_static)
  endif()
  if(MDC_LIBM)
    target_link_libraries(test_${name} PRIVATE m)
  endif()
  add_test(NAME ${name} COMMAND test_${name} ${T_ARGS})
  if(T_TIMEOUT)
    set_tests_properties(${name} PROPERTIES TIMEOUT ${T_TIMEOUT})
  else()
    set_tests_properties(${name} PROPERTIES TIMEOUT 300)
  endif()
endfunction()

# ---- foundation (mesh model, API, packaging) ----
mdc_add_test(mesh)

# The public headers as C++, linked against the shared library.
include(CheckLanguage)
check_language(CXX)
if(CMAKE_CXX_COMPILER)
  enable_language(CXX)
  add_executable(test_cpp test_cpp.cpp)
  set_target_properties(test_cpp PROPERTIES CXX_STANDARD 11 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
  target_link_libraries(test_cpp PRIVATE meshdecomp)
  add_test(NAME cpp_consumer COMMAND test_cpp)
endif()

# The shared library exports exactly the listed mdc_ symbols.
find_program(MDC_NM NAMES nm llvm-nm)
if(MDC_NM AND CMAKE_SYSTEM_NAME STREQUAL "Linux")
  add_test(NAME exported_symbols COMMAND ${CMAKE_COMMAND}
    -DLIB=$<TARGET_FILE:meshdecomp> -DLIST=${CMAKE_CURRENT_SOURCE_DIR}/exported_symbols.txt
    -DNM=${MDC_NM} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.cmake)
endif()

# Consumers built against a staged install (find_package, pkg-config) and
# through add_subdirectory. Sanitizer builds would need the consumers to be
# sanitized too, so they skip this.
if(MDC_INSTALL AND NOT MDC_SANITIZE AND CMAKE_SYSTEM_NAME STREQUAL "Linux")
  add_test(NAME consumers COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumers -DC_COMPILER=${CMAKE_C_COMPILER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumers.cmake)
  set_tests_properties(consumers PROPERTIES TIMEOUT 600)
endif()

# ---- files in and out ----
mdc_add_test(io)
# glTF (issue 20): the round trip through the test's own small reader, and
# the Khronos validator on every file written (tests/gltf/validate.mjs;
# exit 77, a skip, without node or the npm package). The dragon, from the
# shared data, only in Release builds: it costs a decomposition.
mdc_add_test(gltf)
find_program(MDC_NODE node)
if(MDC_NODE)
  set(_mdc_dragon "")
  if(CMAKE_BUILD_TYPE STREQUAL "Release")
    set(_mdc_dragon "${MDC_SHARED_DIR}/data/meshes/dragon_vrip.obj.gz")
  endif()
  add_test(NAME gltf_validator COMMAND ${MDC_NODE} ${PROJECT_SOURCE_DIR}/tests/gltf/validate.mjs
    --emit $<TARGET_FILE:test_gltf> ${CMAKE_CURRENT_BINARY_DIR}/gltf_files ${_mdc_dragon})
else()
  add_test(NAME gltf_validator COMMAND test_gltf --no-node)
endif()
set_tests_properties(gltf_validator PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
# Hostile inputs (issue 7): meshinfo --json on every file of our manifest
# and of the shared one, each checked against its expected outcome. Once
# the decomposer's command-line program exists (target meshdecomp_cli), it
# also runs on every mesh file, with MDC_HOSTILE_DECOMP_ARGS (@FILE@ stands
# for the file, @SEG@ for a .seg whose labels are then counted).
set(MDC_HOSTILE_DECOMP_ARGS "--quiet;--seg;@SEG@;@FILE@" CACHE STRING "Arguments of meshdecomp_cli in the hostile tests")
if(TARGET meshinfo)
  # a file read with a warning (an ASCII STL without endsolid): one line
  # naming the file and its line, exit 0, and the stats on stdout
  add_test(NAME meshinfo_warning COMMAND meshinfo --json ${CMAKE_CURRENT_SOURCE_DIR}/data/io/good/stl_ascii_missing_endsolid.stl)
  set_tests_properties(meshinfo_warning PROPERTIES
    PASS_REGULAR_EXPRESSION "meshinfo: [^\n]*stl_ascii_missing_endsolid\\.stl:8: warning: [^\n]*endsolid")
  set(_mdc_decomp "")
  if(TARGET meshdecomp_cli)
    # $<SEMICOLON> keeps the list one argument of the command line
    string(REPLACE ";" "$<SEMICOLON>" _mdc_decomp_args "${MDC_HOSTILE_DECOMP_ARGS}")
    set(_mdc_decomp "-DDECOMP=$<TARGET_FILE:meshdecomp_cli>" "-DDECOMP_ARGS=${_mdc_decomp_args}")
  endif()
  add_test(NAME hostile COMMAND ${CMAKE_COMMAND} -DMESHINFO=$<TARGET_FILE:meshinfo>
    -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/hostile ${_mdc_decomp}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/hostile/run_hostile.cmake)
  add_test(NAME hostile_shared COMMAND ${CMAKE_COMMAND} -DMESHINFO=$<TARGET_FILE:meshinfo>
    -DDIR=${MDC_SHARED_DIR}/data/hostile ${_mdc_decomp}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/hostile/run_hostile.cmake)
  set_tests_properties(hostile hostile_shared PROPERTIES TIMEOUT 900)
endif()

# ---- synthetic shapes ----
mdc_add_test(shapes)

# ---- skeleton: contraction, tree, branches ----
mdc_add_test(skeleton)
mdc_add_test(contract_queue)

# ---- decomposition: sweep, components, quality gates ----
mdc_add_test(decompose TIMEOUT 900)

# ---- segmentation metrics ----
mdc_add_test(metrics)
add_subdirectory(quality)

# ---- collision (paper sec. 7) ----
mdc_add_test(collide)

# ---- pictures ----
mdc_add_test(png)
mdc_add_test(render)
find_program(MDC_PNGCHECK pngcheck)
# exits 77 (skipped) when pngcheck is not installed
add_test(NAME png_pngcheck COMMAND test_png --pngcheck "${MDC_PNGCHECK}")
set_tests_properties(png_pngcheck PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
if(TARGET mdc_examples_support)
  # the support library links the shared library, so this test does too
  mdc_add_test(plot SHARED)
  target_link_libraries(test_plot PRIVATE mdc_examples_support)
  find_program(MDC_XMLLINT xmllint)
  # exits 77 (skipped) when xmllint is not installed
  add_test(NAME plot_xmllint COMMAND test_plot --xmllint "${MDC_XMLLINT}")
  set_tests_properties(plot_xmllint PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
  # the page of meshdecomp --html (issue 20); viewer_screenshot opens it in
  # headless Chromium and exits 77 (skipped) when Chromium is not installed
  mdc_add_test(viewer SHARED)
  target_link_libraries(test_viewer PRIVATE mdc_examples_support)
  target_include_directories(test_viewer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/fuzz)
  find_program(MDC_CHROMIUM NAMES chromium chromium-browser)
  add_test(NAME viewer_screenshot COMMAND test_viewer --chromium "${MDC_CHROMIUM}")
  set_tests_properties(viewer_screenshot PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()

# ---- the decomposer program ----
# meshdecomp on bundled meshes with every output option, and on bad input;
# each output is checked by CMake alone (check_meshdecomp.cmake says what).
if(TARGET meshdecomp_cli AND TARGET meshinfo)
  find_program(MDC_XMLLINT xmllint)
  add_test(NAME meshdecomp_program COMMAND ${CMAKE_COMMAND}
    -DMESHDECOMP=$<TARGET_FILE:meshdecomp_cli> -DMESHINFO=$<TARGET_FILE:meshinfo>
    -DDATA=${PROJECT_SOURCE_DIR}/data -DWORK=${CMAKE_CURRENT_BINARY_DIR}/meshdecomp_program
    -DXMLLINT=${MDC_XMLLINT}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_meshdecomp.cmake)
  set_tests_properties(meshdecomp_program PROPERTIES TIMEOUT 120)
endif()

# ---- robustness (issue 7, docs/robustness.md) ----
# The fuzz targets with a replay main(), each replaying its seed corpus and
# past findings; with MDC_BUILD_FUZZERS the top level builds them as
# libFuzzer targets instead (and registers the same tests).
if(NOT MDC_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
# Limits, overflow, geometry and topology trouble; the pathological meshes
# each in their own entry, timed only by its TIMEOUT (the issue asks for
# 10 s; the timeout leaves room for slow machines and sanitizers).
mdc_add_test(robust)
foreach(_case fan_closed_100k fan_open_100k copies_1e6_cleanup copies_1e6_no_cleanup coincident_vertices sliver_cleanup
              sliver_no_weld)
  add_test(NAME robust_${_case} COMMAND test_robust ${_case})
  set_tests_properties(robust_${_case} PROPERTIES TIMEOUT 120)
endforeach()
# Allocation failure at every N and cancellation at every progress call,
# over the whole pipeline.
mdc_add_test(failure TIMEOUT 900)
# Threads: concurrent decompositions and readers of one handle; .ci/run also
# builds it alone with -DMDC_SANITIZE=thread (clang) for ThreadSanitizer.
find_package(Threads)
mdc_add_test(threads TIMEOUT 600)
if(Threads_FOUND)
  target_link_libraries(test_threads PRIVATE Threads::Threads)
endif()
set_tests_properties(threads PROPERTIES SKIP_RETURN_CODE 77)
# valgrind memcheck on every example program: 0 errors, 0 bytes in use at
# exit. Skipped (77) without valgrind; not in sanitizer builds, whose
# programs valgrind cannot run.
if(NOT MDC_SANITIZE AND TARGET meshinfo AND TARGET meshdecomp_cli AND TARGET mkshape AND TARGET segcompare)
  find_program(MDC_VALGRIND valgrind)
  add_executable(valgrind_examples valgrind_examples.c)
  target_compile_options(valgrind_examples PRIVATE ${MDC_WARNINGS})
  add_test(NAME valgrind_examples COMMAND valgrind_examples "${MDC_VALGRIND}"
    ${CMAKE_CURRENT_BINARY_DIR}/valgrind_examples.work ${PROJECT_SOURCE_DIR}/data/hand.obj
    $<TARGET_FILE:meshinfo> $<TARGET_FILE:meshdecomp_cli> $<TARGET_FILE:mkshape> $<TARGET_FILE:segcompare>)
  set_tests_properties(valgrind_examples PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
endif()
