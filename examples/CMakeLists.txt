# Example programs. Each links the shared library, as an application would.
function(mdc_add_example name)
  add_executable(${name} ${name}.c ${ARGN})
  target_compile_options(${name} PRIVATE ${MDC_WARNINGS})
  target_link_libraries(${name} PRIVATE meshdecomp)
  if(MDC_LIBM)
    target_link_libraries(${name} PRIVATE m)
  endif()
endfunction()

# Support code the examples share: SVG profile plots, PNG pictures of
# meshes, --view/--size parsing. Use with
# target_link_libraries(NAME PRIVATE mdc_examples_support).
# The page of meshdecomp --html: support/viewer.html is built into the
# program as a C array (support/embed.cmake), so the page's source stays an
# ordinary HTML file.
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/viewer_page.c
  COMMAND ${CMAKE_COMMAND} -DIN=${CMAKE_CURRENT_SOURCE_DIR}/support/viewer.html
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/viewer_page.c -DNAME=mdx_viewer_page
          -P ${CMAKE_CURRENT_SOURCE_DIR}/support/embed.cmake
  DEPENDS support/viewer.html support/embed.cmake
  COMMENT "Embedding the viewer page")
add_library(mdc_examples_support STATIC support/plot.c support/picture.c support/viewer.c
            ${CMAKE_CURRENT_BINARY_DIR}/viewer_page.c)
target_include_directories(mdc_examples_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_options(mdc_examples_support PRIVATE ${MDC_WARNINGS})
target_link_libraries(mdc_examples_support PUBLIC meshdecomp)
if(MDC_LIBM)
  target_link_libraries(mdc_examples_support PUBLIC m)
endif()

mdc_add_example(segcompare)
mdc_add_example(meshinfo)
mdc_add_example(mkshape)
# top-down against component-guided BVHs (collide.h)
mdc_add_example(bvhstats)

# meshinfo --render draws through the support library.
target_link_libraries(meshinfo PRIVATE mdc_examples_support)

# The decomposer program. Its target cannot be called meshdecomp, which is
# the library's; the program it builds is.
add_executable(meshdecomp_cli meshdecomp.c)
set_target_properties(meshdecomp_cli PROPERTIES OUTPUT_NAME meshdecomp)
target_compile_options(meshdecomp_cli PRIVATE ${MDC_WARNINGS})
target_link_libraries(meshdecomp_cli PRIVATE meshdecomp mdc_examples_support)
if(MDC_LIBM)
  target_link_libraries(meshdecomp_cli PRIVATE m)
endif()
