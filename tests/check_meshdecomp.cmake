# Runs the decomposer program (examples/meshdecomp.c) end to end on bundled
# meshes with every output option, and on bad input, and checks what it
# writes with nothing but CMake (CI has no python):
#   - exit 0 and a silent stderr (--quiet) for good runs;
#   - the JSON starts with '{', holds the documented keys, and parses
#     (string(JSON), CMake 3.19 and later);
#   - the .seg has one integer label per input face, each below the
#     component count;
#   - the skeleton OBJ has groups skeletal and virtual and every l index
#     names one of its v lines;
#   - the profile CSV header, the PNG signature, the SVG through xmllint
#     (when XMLLINT is given);
#   - every -o format reads back through meshinfo with the kept face count;
#   - bad input (a missing file, a malformed OBJ, an unknown option, a bad
#     number, ...): nonzero exit and exactly one line on stderr.
#
#   cmake -DMESHDECOMP=path -DMESHINFO=path -DDATA=dir -DWORK=dir
#         [-DXMLLINT=path] [-DMESHES="cow;hand"] -P check_meshdecomp.cmake

foreach(_v MESHDECOMP MESHINFO DATA WORK)
  if(NOT ${_v})
    message(FATAL_ERROR "check_meshdecomp.cmake needs -D${_v}")
  endif()
endforeach()
if(NOT MESHES)
  set(MESHES cow hand)
endif()
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
set(_failures "")

macro(_fail what)
  string(APPEND _failures "  ${what}\n")
endmacro()

# Runs the program; sets _rc, _out and _err (stripped).
macro(_run)
  execute_process(COMMAND "${MESHDECOMP}" ${ARGN}
    RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _err TIMEOUT 120)
  string(STRIP "${_err}" _err)
endmacro()

# The value of a numeric "key": N in the JSON text; empty when absent.
macro(_json_count key)
  string(REGEX MATCH "\"${key}\": ([0-9]+)" _m "${_json}")
  set(_n_${key} "${CMAKE_MATCH_1}")
endmacro()

# Keys the program documents, as "key": in the JSON text.
set(_keys program version input format counts components branches timings params mesh_params
    input_faces input_vertices kept_faces kept_vertices parts skeleton_vertices skeleton_edges
    skeletal_edges virtual_edges tree_edges
    id faces area centroid bbox part branch t_begin t_end
    load contract tree sweep decompose outputs total
    struct_size last_stage advance fixed_step measure smoothing smoothing_width max_turn_degrees
    critical_jump noise_threshold split_cut_triangles min_component_area cleanup weld_tolerance)

foreach(_mesh IN LISTS MESHES)
  set(_in "${DATA}/${_mesh}.obj")
  set(_w "${WORK}/${_mesh}")
  _run("${_in}" --quiet -o "${_w}.ply" --seg "${_w}.seg" --skeleton "${_w}_skeleton.obj"
       --json "${_w}.json" --profile "${_w}.csv" --plot "${_w}.svg" --render "${_w}.png"
       --size 320x240 --views 4 --skeleton-overlay)
  if(NOT _rc STREQUAL "0")
    _fail("${_mesh}: exit ${_rc}: ${_err}")
    continue()
  endif()
  # glTF and the page (issue 20; tests/test_gltf.c and test_viewer.c check their content)
  _run("${_in}" --quiet -o "${_w}.glb" --skeleton "${_w}_skeleton.gltf" --html "${_w}.html" --up z)
  if(NOT _rc STREQUAL "0")
    _fail("${_mesh}: -o .glb --skeleton .gltf --html: exit ${_rc}: ${_err}")
  else()
    file(READ "${_w}.glb" _head LIMIT 4)
    file(READ "${_w}_skeleton.gltf" _skel LIMIT 64)
    file(READ "${_w}.html" _page LIMIT 15)
    if(NOT _head MATCHES "^glTF" OR NOT _skel MATCHES "^{\"asset\"" OR NOT _page MATCHES "^<!DOCTYPE html>")
      _fail("${_mesh}: the .glb, the skeleton's .gltf or the page does not start as it should")
    endif()
  endif()
  if(NOT _err STREQUAL "")
    _fail("${_mesh}: stderr not empty with --quiet: ${_err}")
  endif()

  # JSON
  file(READ "${_w}.json" _json)
  if(NOT _json MATCHES "^{")
    _fail("${_mesh}.json does not start with {")
  endif()
  foreach(_k IN LISTS _keys)
    string(FIND "${_json}" "\"${_k}\":" _at)
    if(_at EQUAL -1)
      _fail("${_mesh}.json lacks \"${_k}\"")
    endif()
  endforeach()
  if(NOT CMAKE_VERSION VERSION_LESS 3.19)
    string(JSON _t ERROR_VARIABLE _jerr TYPE "${_json}")
    if(NOT _jerr STREQUAL "NOTFOUND")
      _fail("${_mesh}.json does not parse: ${_jerr}")
    endif()
  endif()
  if(_json MATCHES "[:,[] *-?(nan|inf)")
    _fail("${_mesh}.json holds a non-finite number")
  endif()
  foreach(_k components input_faces kept_faces skeleton_vertices)
    _json_count(${_k})
  endforeach()
  set(_ncomp "${_n_components}")
  if(NOT _ncomp GREATER 0)
    _fail("${_mesh}.json: components is '${_ncomp}'")
    continue()
  endif()
  string(REGEX MATCHALL "\"t_begin\":" _records "${_json}")
  list(LENGTH _records _nrec)
  if(NOT _nrec EQUAL _ncomp)
    _fail("${_mesh}.json: ${_nrec} component records for ${_ncomp} components")
  endif()

  # .seg: only digits and newlines, one label per input face, below the count
  file(READ "${_w}.seg" _seg)
  string(REGEX REPLACE "[0-9]+\n" "" _rest "${_seg}")
  if(NOT _rest STREQUAL "")
    _fail("${_mesh}.seg holds something other than one integer per line")
  endif()
  string(REGEX MATCHALL "[0-9]+" _labels "${_seg}")
  list(LENGTH _labels _nl)
  if(NOT _nl EQUAL _n_input_faces)
    _fail("${_mesh}.seg has ${_nl} labels for ${_n_input_faces} input faces")
  endif()
  list(REMOVE_DUPLICATES _labels)
  foreach(_l IN LISTS _labels)
    if(NOT _l LESS _ncomp)
      _fail("${_mesh}.seg: label ${_l} is not below the ${_ncomp} components")
    endif()
  endforeach()

  # skeleton OBJ
  file(READ "${_w}_skeleton.obj" _sk)
  foreach(_g skeletal virtual)
    string(FIND "${_sk}" "\ng ${_g}\n" _at)
    if(_at EQUAL -1)
      _fail("${_mesh}_skeleton.obj has no g ${_g}")
    endif()
  endforeach()
  string(REGEX MATCHALL "\nv [^\n]*" _vl "${_sk}")
  list(LENGTH _vl _nv)
  if(NOT _nv EQUAL _n_skeleton_vertices)
    _fail("${_mesh}_skeleton.obj: ${_nv} v lines, the JSON says ${_n_skeleton_vertices}")
  endif()
  string(REGEX MATCHALL "\nl [^\n]*" _ll "${_sk}")
  list(LENGTH _ll _nll)
  if(_nll EQUAL 0)
    _fail("${_mesh}_skeleton.obj has no l lines")
  endif()
  string(REGEX REPLACE "\nl [0-9]+ [0-9]+" "" _bad "${_ll}")
  string(REPLACE ";" "" _bad "${_bad}")
  if(NOT _bad STREQUAL "")
    _fail("${_mesh}_skeleton.obj: an l line is not two indices: ${_bad}")
  endif()
  string(REGEX MATCHALL "[0-9]+" _idx "${_ll}")
  list(REMOVE_DUPLICATES _idx)
  foreach(_i IN LISTS _idx)
    if(_i LESS 1 OR _i GREATER _nv)
      _fail("${_mesh}_skeleton.obj: l index ${_i} is outside 1..${_nv}")
    endif()
  endforeach()

  # profile CSV, PNG, SVG
  file(STRINGS "${_w}.csv" _head LIMIT_COUNT 1)
  if(NOT _head MATCHES "^branch,t,F,H,critical(,|$)")
    _fail("${_mesh}.csv header: ${_head}")
  endif()
  file(READ "${_w}.png" _sig LIMIT 8 HEX)
  if(NOT _sig STREQUAL "89504e470d0a1a0a")
    _fail("${_mesh}.png: no PNG signature (${_sig})")
  endif()
  if(XMLLINT)
    execute_process(COMMAND "${XMLLINT}" --noout "${_w}.svg" RESULT_VARIABLE _x ERROR_VARIABLE _xe)
    if(NOT _x STREQUAL "0")
      _fail("${_mesh}.svg fails xmllint: ${_xe}")
    endif()
  else()
    message(STATUS "skip: no xmllint for ${_mesh}.svg")
  endif()

  # the other -o formats, colour by branch, JSON on stdout
  _run("${_in}" --quiet -o "${_w}.obj" --render "${_w}_branch.png" --size 160x120 --color-by branch)
  if(NOT _rc STREQUAL "0")
    _fail("${_mesh}: -o .obj --color-by branch: exit ${_rc}: ${_err}")
  endif()
  file(STRINGS "${_w}.obj" _groups REGEX "^g component_[0-9]+$")
  list(LENGTH _groups _ng)
  if(NOT _ng EQUAL _ncomp)
    _fail("${_mesh}.obj: ${_ng} component groups for ${_ncomp} components")
  endif()
  _run("${_in}" --quiet -o "${_w}.off" --json -)
  if(NOT _rc STREQUAL "0" OR NOT _out MATCHES "^{")
    _fail("${_mesh}: -o .off --json -: exit ${_rc}: ${_err}")
  endif()
  _run("${_in}" --quiet -o "${_w}.stl")
  if(NOT _rc STREQUAL "0")
    _fail("${_mesh}: -o .stl: exit ${_rc}: ${_err}")
  endif()
  foreach(_ext ply obj off stl)
    execute_process(COMMAND "${MESHINFO}" --json "${_w}.${_ext}" RESULT_VARIABLE _irc
      OUTPUT_VARIABLE _iout ERROR_VARIABLE _ierr)
    string(REGEX MATCH "\"input_faces\":([0-9]+)" _m "${_iout}")
    if(NOT _irc STREQUAL "0" OR NOT CMAKE_MATCH_1 STREQUAL _n_kept_faces)
      _fail("${_mesh}.${_ext}: meshinfo exit ${_irc}, '${CMAKE_MATCH_1}' faces, want ${_n_kept_faces}: ${_ierr}")
    endif()
  endforeach()

  # --split-cut-triangles: -o writes the split mesh, with the kept mesh's
  # boundary and topology and, once there is a cut, more triangles
  _run("${_in}" --quiet --split-cut-triangles -o "${_w}_split.ply")
  if(NOT _rc STREQUAL "0")
    _fail("${_mesh}: --split-cut-triangles -o .ply: exit ${_rc}: ${_err}")
  endif()
  execute_process(COMMAND "${MESHINFO}" --json "${_in}" OUTPUT_VARIABLE _iin)
  execute_process(COMMAND "${MESHINFO}" --json "${_w}_split.ply" RESULT_VARIABLE _irc OUTPUT_VARIABLE _iout)
  foreach(_k boundary_edges nonmanifold_edges closed_parts)
    string(REGEX MATCH "\"${_k}\":([0-9]+)" _m "${_iin}")
    set(_want "${CMAKE_MATCH_1}")
    string(REGEX MATCH "\"${_k}\":([0-9]+)" _m "${_iout}")
    if(NOT _irc STREQUAL "0" OR NOT CMAKE_MATCH_1 STREQUAL _want)
      _fail("${_mesh}_split.ply: ${_k} '${CMAKE_MATCH_1}', want ${_want} (meshinfo exit ${_irc})")
    endif()
  endforeach()
  string(REGEX MATCH "\"faces\":([0-9]+)" _m "${_iout}")
  if(_ncomp GREATER 1 AND NOT CMAKE_MATCH_1 GREATER _n_kept_faces)
    _fail("${_mesh}_split.ply: ${CMAKE_MATCH_1} faces, not more than the ${_n_kept_faces} kept")
  endif()

  # no output option: a summary on stdout
  _run("${_in}" --quiet)
  if(NOT _rc STREQUAL "0" OR NOT _out MATCHES "components: ${_ncomp}\n")
    _fail("${_mesh}: summary (exit ${_rc}): ${_out}")
  endif()
endforeach()

# --help: on stdout, exit 0, with the library's defaults
_run(--help)
if(NOT _rc STREQUAL "0" OR NOT _out MATCHES "--critical-jump X" OR NOT _out MATCHES "[(]default ")
  _fail("--help: exit ${_rc}, stdout: ${_out}")
endif()

# bad input: nonzero exit, exactly one line on stderr
file(WRITE "${WORK}/malformed.obj" "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n")
set(_bad_runs
  "missing file|${WORK}/no_such_file.obj"
  "malformed OBJ|${WORK}/malformed.obj"
  "unknown option|--no-such-option|${DATA}/cow.obj"
  "bad number|--critical-jump|abc|${DATA}/cow.obj"
  "number out of range|--critical-jump|1000|${DATA}/cow.obj"
  "missing value|${DATA}/cow.obj|--seg"
  "bad stage|--last-stage|peel|${DATA}/cow.obj"
  "no input|--seg|${WORK}/x.seg")
foreach(_b IN LISTS _bad_runs)
  string(REPLACE "|" ";" _b "${_b}")
  list(GET _b 0 _what)
  list(REMOVE_AT _b 0)
  _run(${_b})
  string(FIND "${_err}" "\n" _nl)
  if(_rc STREQUAL "0")
    _fail("${_what}: exit 0")
  endif()
  if(_err STREQUAL "" OR NOT _nl EQUAL -1 OR NOT _err MATCHES "^meshdecomp: ")
    _fail("${_what}: want one line on stderr, got: ${_err}")
  endif()
endforeach()
_run("${WORK}/malformed.obj")
if(NOT _err MATCHES "malformed[.]obj:4: ")
  _fail("malformed OBJ: the error does not give the line: ${_err}")
endif()

if(NOT _failures STREQUAL "")
  message(FATAL_ERROR "meshdecomp program checks failed:\n${_failures}")
endif()
message(STATUS "meshdecomp program: every check passed on ${MESHES}")
