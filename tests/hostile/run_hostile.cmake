# Runs meshinfo --json on every file of a hostile-input manifest and checks
# the outcome the manifest gives (issue 7, section 5):
#   must-reject-with-error        exit status 1, exactly one line on stderr
#                                 naming the file, nothing on stdout
#   load-ok-with-fixups           exit 0, "input_faces" equal to the manifest
#   must-decompose-without-crash  exit 0; and, when DECOMP is given, that
#                                 program exits 0 on the file too
# Any sanitizer report on stderr fails the file, whatever it expects.
#
#   cmake -DMESHINFO=path -DDIR=dir [-DMANIFEST=file] [-DDECOMP=path]
#         [-DDECOMP_ARGS="arg;@FILE@;arg"] -P run_hostile.cmake
#
# DIR without a MANIFEST.tsv prints "skip" and passes, so that a checkout
# without ../shared still passes. DECOMP_ARGS defaults to "@FILE@".

if(NOT MESHINFO OR NOT DIR)
  message(FATAL_ERROR "run_hostile.cmake needs -DMESHINFO and -DDIR")
endif()
if(NOT MANIFEST)
  set(MANIFEST "${DIR}/MANIFEST.tsv")
endif()
if(NOT EXISTS "${MANIFEST}")
  message(STATUS "skip: ${MANIFEST} is missing")
  return()
endif()
if(NOT DECOMP_ARGS)
  set(DECOMP_ARGS "@FILE@")
endif()

set(_sanitizer_words "AddressSanitizer" "LeakSanitizer" "UndefinedBehaviorSanitizer"
    "runtime error:" "MemorySanitizer" "ThreadSanitizer")

function(_has_sanitizer_report text out)
  set(_found 0)
  foreach(_w IN LISTS _sanitizer_words)
    string(FIND "${text}" "${_w}" _at)
    if(NOT _at EQUAL -1)
      set(_found 1)
    endif()
  endforeach()
  set(${out} ${_found} PARENT_SCOPE)
endfunction()

file(STRINGS "${MANIFEST}" _rows)
set(_checked 0)
set(_failed 0)
set(_failures "")
foreach(_row IN LISTS _rows)
  if(NOT _row MATCHES "^([^\t]*)\t([^\t]*)\t([^\t]*)\t([^\t]*)\t([^\t]*)")
    continue()
  endif()
  set(_file "${CMAKE_MATCH_1}")
  set(_expected "${CMAKE_MATCH_4}")
  set(_faces "${CMAKE_MATCH_5}")
  if(_file STREQUAL "file")
    continue() # the header
  endif()
  set(_path "${DIR}/${_file}")
  math(EXPR _checked "${_checked} + 1")
  set(_why "")
  if(NOT EXISTS "${_path}")
    set(_why "the file is missing")
  else()
    execute_process(COMMAND "${MESHINFO}" --json "${_path}"
      RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _err TIMEOUT 120)
    _has_sanitizer_report("${_err}" _san)
    string(STRIP "${_err}" _err_stripped)
    if(_san)
      set(_why "sanitizer report: ${_err_stripped}")
    elseif(_expected STREQUAL "must-reject-with-error")
      string(FIND "${_err_stripped}" "\n" _nl)
      if(NOT _rc STREQUAL "1")
        set(_why "exit ${_rc}, want 1 (stdout: ${_out})")
      elseif(_err_stripped STREQUAL "" OR NOT _nl EQUAL -1)
        set(_why "want exactly one line on stderr, got: ${_err_stripped}")
      elseif(NOT _err_stripped MATCHES "^meshinfo: " OR NOT _err_stripped MATCHES "${_file}")
        set(_why "the error line does not name the file: ${_err_stripped}")
      elseif(NOT _out STREQUAL "")
        set(_why "printed a result for a file it rejected: ${_out}")
      endif()
    elseif(_expected STREQUAL "load-ok-with-fixups" OR _expected STREQUAL "must-decompose-without-crash")
      if(NOT _rc STREQUAL "0")
        set(_why "exit ${_rc}, want 0: ${_err_stripped}")
      elseif(NOT _err_stripped STREQUAL "")
        set(_why "unexpected stderr: ${_err_stripped}")
      elseif(NOT _out MATCHES "\"input_faces\":([0-9]+)")
        set(_why "no input_faces in: ${_out}")
      elseif(_expected STREQUAL "load-ok-with-fixups" AND NOT CMAKE_MATCH_1 STREQUAL _faces)
        set(_why "input_faces ${CMAKE_MATCH_1}, manifest says ${_faces}")
      elseif(_expected STREQUAL "must-decompose-without-crash" AND DECOMP)
        string(REPLACE "@FILE@" "${_path}" _args "${DECOMP_ARGS}")
        execute_process(COMMAND "${DECOMP}" ${_args}
          RESULT_VARIABLE _drc OUTPUT_VARIABLE _dout ERROR_VARIABLE _derr TIMEOUT 300)
        _has_sanitizer_report("${_derr}" _dsan)
        if(_dsan OR NOT _drc STREQUAL "0")
          string(STRIP "${_derr}" _derr)
          set(_why "${DECOMP} exit ${_drc}: ${_derr}")
        endif()
      endif()
    else()
      set(_why "unknown expectation '${_expected}'")
    endif()
  endif()
  if(NOT _why STREQUAL "")
    math(EXPR _failed "${_failed} + 1")
    string(SUBSTRING "${_why}" 0 400 _why)
    string(APPEND _failures "  ${_file} (${_expected}): ${_why}\n")
  endif()
endforeach()

if(_checked EQUAL 0)
  message(FATAL_ERROR "${MANIFEST} lists no files")
endif()
if(_failed GREATER 0)
  message(FATAL_ERROR "${_failed} of ${_checked} hostile files failed:\n${_failures}")
endif()
message(STATUS "${_checked} hostile files as the manifest says (${MANIFEST})")
