# Example programs. Each links the shared library, as an application would.
function(mdc_add_example name)
  add_executable(${name} ${name}.c ${ARGN})
  target_compile_options(${name} PRIVATE ${MDC_WARNINGS})
  target_link_libraries(${name} PRIVATE meshdecomp)
  if(MDC_LIBM)
    target_link_libraries(${name} PRIVATE m)
  endif()
endfunction()
