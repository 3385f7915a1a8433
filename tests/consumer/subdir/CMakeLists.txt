# A consumer project that vendors libmeshdecomp with add_subdirectory.
cmake_minimum_required(VERSION 3.16)
project(mdc_consumer_subdir C)
add_subdirectory(${MDC_SOURCE_DIR} meshdecomp)
add_executable(consumer ../consumer.c)
target_link_libraries(consumer PRIVATE meshdecomp::meshdecomp)
