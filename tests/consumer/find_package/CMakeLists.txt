# A consumer project that finds an installed libmeshdecomp with
# find_package(meshdecomp CONFIG) and links meshdecomp::meshdecomp (shared)
# and meshdecomp::meshdecomp_static.
cmake_minimum_required(VERSION 3.16)
project(mdc_consumer_find_package C)
find_package(meshdecomp 0.1 CONFIG REQUIRED)
add_executable(consumer_shared ../consumer.c)
target_link_libraries(consumer_shared PRIVATE meshdecomp::meshdecomp)
add_executable(consumer_static ../consumer.c)
target_link_libraries(consumer_static PRIVATE meshdecomp::meshdecomp_static)
