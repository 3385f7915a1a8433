# Fuzz targets (issue 7, docs/robustness.md). Each fuzz_<name>.c defines
# LLVMFuzzerTestOneInput. Two ways to build them:
#  - MDC_BUILD_FUZZERS=ON (clang): libFuzzer executables with the
#    sanitizers of MDC_FUZZ_SANITIZE, linked against a copy of the library
#    built with coverage instrumentation. tests/fuzz/run_fuzzers.sh fuzzes
#    them.
#  - otherwise (from tests/CMakeLists.txt, any compiler): the same files
#    with replay.c's main(), which runs given files and directories once.
# Either way, a ctest entry per target replays its seed corpus
# (corpus/<name>/) and every past finding (regressions/<name>/).

set(MDC_FUZZ_TARGETS
  read_obj read_off read_ply read_stl read_seg read_auto read_all
  mesh_create decompose write metrics render collide)

if(MDC_BUILD_FUZZERS)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "MDC_BUILD_FUZZERS needs clang (libFuzzer); CC=clang")
  endif()
  set(MDC_FUZZ_SANITIZE "address,undefined" CACHE STRING
      "Sanitizers of the libFuzzer targets (with -fno-sanitize-recover=all)")
  set(_mdc_fuzz_flags -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  if(MDC_FUZZ_SANITIZE)
    list(APPEND _mdc_fuzz_flags -fsanitize=${MDC_FUZZ_SANITIZE})
  endif()
  # The library again, with the coverage libFuzzer steers by.
  list(TRANSFORM MDC_SOURCES PREPEND "${PROJECT_SOURCE_DIR}/" OUTPUT_VARIABLE _mdc_fuzz_sources)
  add_library(mdc_fuzz_lib STATIC ${_mdc_fuzz_sources})
  target_include_directories(mdc_fuzz_lib PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_compile_options(mdc_fuzz_lib PRIVATE ${MDC_WARNINGS} -fsanitize=fuzzer-no-link ${_mdc_fuzz_flags})
  if(MDC_LIBM)
    target_link_libraries(mdc_fuzz_lib PUBLIC m)
  endif()
  set(_mdc_fuzz_lib mdc_fuzz_lib)
else()
  set(_mdc_fuzz_lib meshdecomp_static)
endif()

foreach(_t IN LISTS MDC_FUZZ_TARGETS)
  if(MDC_BUILD_FUZZERS)
    add_executable(fuzz_${_t} fuzz_${_t}.c)
    target_compile_options(fuzz_${_t} PRIVATE -fsanitize=fuzzer ${_mdc_fuzz_flags})
    target_link_options(fuzz_${_t} PRIVATE -fsanitize=fuzzer ${_mdc_fuzz_flags})
  else()
    add_executable(fuzz_${_t} fuzz_${_t}.c replay.c)
  endif()
  target_compile_options(fuzz_${_t} PRIVATE ${MDC_WARNINGS})
  target_include_directories(fuzz_${_t} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(fuzz_${_t} PRIVATE ${_mdc_fuzz_lib})
  if(MDC_LIBM)
    target_link_libraries(fuzz_${_t} PRIVATE m)
  endif()
  if(MDC_BUILD_TESTS)
    set(_dirs "")
    # read_all reads what every reader target has (its own directories
    # would only repeat them)
    set(_of ${_t})
    if(_t STREQUAL "read_all")
      set(_of read_obj read_off read_ply read_stl read_auto read_all)
    endif()
    foreach(_o IN LISTS _of)
      foreach(_d corpus regressions)
        if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${_d}/${_o})
          list(APPEND _dirs ${CMAKE_CURRENT_SOURCE_DIR}/${_d}/${_o})
        endif()
      endforeach()
    endforeach()
    if(MDC_BUILD_FUZZERS)
      # libFuzzer runs every input of the directories once and stops
      add_test(NAME fuzz_${_t} COMMAND fuzz_${_t} -runs=0 ${_dirs})
    else()
      add_test(NAME fuzz_${_t} COMMAND fuzz_${_t} ${_dirs})
    endif()
    set_tests_properties(fuzz_${_t} PROPERTIES TIMEOUT 600 LABELS fuzz)
  endif()
endforeach()
