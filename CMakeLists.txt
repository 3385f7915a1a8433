cmake_minimum_required(VERSION 3.16)

# The version lives in the public header only; read it from there.
file(STRINGS include/meshdecomp/meshdecomp.h _mdc_ver REGEX "^#define MDC_VERSION_(MAJOR|MINOR|PATCH) [0-9]+")
foreach(_part MAJOR MINOR PATCH)
  string(REGEX REPLACE ".*#define MDC_VERSION_${_part} ([0-9]+).*" "\\1" MDC_VERSION_${_part} "${_mdc_ver}")
endforeach()

project(meshdecomp
  VERSION ${MDC_VERSION_MAJOR}.${MDC_VERSION_MINOR}.${MDC_VERSION_PATCH}
  DESCRIPTION "Decompose triangle meshes into components (Li et al., I3D 2001)"
  LANGUAGES C)

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(MDC_TOP_LEVEL ON)
else()
  set(MDC_TOP_LEVEL OFF)
endif()

option(MDC_BUILD_TESTS "Build the tests" ${MDC_TOP_LEVEL})
option(MDC_BUILD_EXAMPLES "Build the example programs" ${MDC_TOP_LEVEL})
option(MDC_BUILD_BENCH "Build the benchmarks in tests/bench" ${MDC_TOP_LEVEL})
option(MDC_BUILD_FUZZERS "Build libFuzzer targets (clang only)" OFF)
option(MDC_WERROR "Treat warnings as errors" OFF)
option(MDC_INSTALL "Generate the install target" ${MDC_TOP_LEVEL})
set(MDC_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined")

include(GNUInstallDirs)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(MDC_WARNINGS)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  set(MDC_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes
      -Wmissing-prototypes -Wformat=2 -Wundef -Wvla)
  if(MDC_WERROR)
    list(APPEND MDC_WARNINGS -Werror)
  endif()
elseif(MSVC)
  set(MDC_WARNINGS /W4)
  if(MDC_WERROR)
    list(APPEND MDC_WARNINGS /WX)
  endif()
endif()

if(MDC_SANITIZE)
  add_compile_options(-fsanitize=${MDC_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=${MDC_SANITIZE})
endif()

# Library sources, one file per stage of the paper, in the order data flows.
set(MDC_SOURCES
  src/common.c
  src/mesh.c
  src/io.c
  src/io_obj.c
  src/io_off.c
  src/io_ply.c
  src/io_stl.c
  src/io_gltf.c
  src/io_seg.c
  src/shapes.c
  src/shapes_rev.c
  src/shapes_field.c
  src/shapes_mt.c
  src/shapes_remesh.c
  src/metrics.c
  src/heap.c
  src/contract.c
  src/skeleton.c
  src/branches.c
  src/sweep.c
  src/components.c
  src/crease.c
  src/split.c
  src/decompose.c
  src/render.c
  src/png.c
  # collision (paper sec. 7): volumes, builders, traversal, triangle test
  src/collide/volumes.c
  src/collide/build.c
  src/collide/traverse.c
  src/collide/tritri.c
)

add_library(meshdecomp_objects OBJECT ${MDC_SOURCES})
target_include_directories(meshdecomp_objects PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_compile_options(meshdecomp_objects PRIVATE ${MDC_WARNINGS})
set_target_properties(meshdecomp_objects PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  C_VISIBILITY_PRESET hidden)
target_compile_definitions(meshdecomp_objects PRIVATE MDC_SHARED_BUILD)

find_library(MDC_LIBM m)

add_library(meshdecomp SHARED $<TARGET_OBJECTS:meshdecomp_objects>)
add_library(meshdecomp_static STATIC $<TARGET_OBJECTS:meshdecomp_objects>)
foreach(_t meshdecomp meshdecomp_static)
  target_include_directories(${_t} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  if(MDC_LIBM)
    target_link_libraries(${_t} PRIVATE m)
  endif()
endforeach()
set_target_properties(meshdecomp PROPERTIES
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  C_VISIBILITY_PRESET hidden
  EXPORT_NAME meshdecomp)
set_target_properties(meshdecomp_static PROPERTIES
  OUTPUT_NAME meshdecomp
  EXPORT_NAME meshdecomp_static)
if(MDC_LIBM)
  # the static library's users need libm too
  target_link_libraries(meshdecomp_static INTERFACE $<INSTALL_INTERFACE:m>)
endif()
add_library(meshdecomp::meshdecomp ALIAS meshdecomp)
add_library(meshdecomp::meshdecomp_static ALIAS meshdecomp_static)

if(MDC_INSTALL)
  include(CMakePackageConfigHelpers)
  install(DIRECTORY include/meshdecomp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(TARGETS meshdecomp meshdecomp_static EXPORT meshdecompTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT meshdecompTargets NAMESPACE meshdecomp::
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/meshdecomp)
  configure_package_config_file(src/meshdecompConfig.cmake.in
    ${PROJECT_BINARY_DIR}/meshdecompConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/meshdecomp)
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/meshdecompConfigVersion.cmake
    COMPATIBILITY SameMajorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/meshdecompConfig.cmake
    ${PROJECT_BINARY_DIR}/meshdecompConfigVersion.cmake
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/meshdecomp)
  # The .pc file is relocatable: prefix is found from where the file lies,
  # so a staged or moved install (cmake --install --prefix) still works.
  file(RELATIVE_PATH MDC_PC_REL "${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig" "${CMAKE_INSTALL_PREFIX}")
  string(REGEX REPLACE "/$" "" MDC_PC_REL "${MDC_PC_REL}")
  if(MDC_PC_REL STREQUAL "")
    set(MDC_PC_PREFIX "\${pcfiledir}")
  else()
    set(MDC_PC_PREFIX "\${pcfiledir}/${MDC_PC_REL}")
  endif()
  if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
    set(MDC_PC_LIBDIR "${CMAKE_INSTALL_LIBDIR}")
  else()
    set(MDC_PC_LIBDIR "\${prefix}/${CMAKE_INSTALL_LIBDIR}")
  endif()
  if(IS_ABSOLUTE "${CMAKE_INSTALL_INCLUDEDIR}")
    set(MDC_PC_INCLUDEDIR "${CMAKE_INSTALL_INCLUDEDIR}")
  else()
    set(MDC_PC_INCLUDEDIR "\${prefix}/${CMAKE_INSTALL_INCLUDEDIR}")
  endif()
  configure_file(src/meshdecomp.pc.in ${PROJECT_BINARY_DIR}/meshdecomp.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/meshdecomp.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endif()

if(MDC_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(MDC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MDC_BUILD_BENCH)
  add_subdirectory(tests/bench)
endif()
if(MDC_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
