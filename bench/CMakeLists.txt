# bench/CMakeLists.txt: the benchmark harness, a project of its own (not part
# of the test suite).  It builds wisp itself from the parent folder with the
# flags given here, so `bench/run.sh` can compare -O2 with -O2 -march=native.
#   cmake -S bench -B build-bench/o2 -DCMAKE_BUILD_TYPE=Release \
#         -DCMAKE_C_FLAGS_RELEASE="-O2 -DNDEBUG" -DCMAKE_CXX_FLAGS_RELEASE="-O2 -DNDEBUG"
cmake_minimum_required(VERSION 3.18)
project(wisp_bench C CXX)

set(WISP_BUILD_TESTS OFF CACHE BOOL "the bench needs no tests" FORCE)
set(WISP_BUILD_CLI ON CACHE BOOL "the bench times the wisp command" FORCE)
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/.. wisp)

# Peers from Debian: stb_perlin (libstb-dev, header only) and libnoise
# (libnoise-dev, a static C++ library with its headers in include/libnoise).
find_path(STB_INCLUDE_DIR stb/stb_perlin.h REQUIRED)
find_path(LIBNOISE_INCLUDE_DIR noise.h PATH_SUFFIXES libnoise REQUIRED)
find_library(LIBNOISE_LIBRARY noise REQUIRED)

add_executable(bench_noise bench_noise.c libnoise_peer.cpp)
target_include_directories(bench_noise PRIVATE ${STB_INCLUDE_DIR} ${LIBNOISE_INCLUDE_DIR})
target_compile_options(bench_noise PRIVATE $<$<COMPILE_LANGUAGE:C>:-Wall -Wextra>)
target_link_libraries(bench_noise PRIVATE wisp_static ${LIBNOISE_LIBRARY})
set_target_properties(bench_noise PROPERTIES LINKER_LANGUAGE CXX)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_bake.c)
  add_executable(bench_bake bench_bake.c)
  target_compile_options(bench_bake PRIVATE -Wall -Wextra)
  target_link_libraries(bench_bake PRIVATE wisp_static)
  set_target_properties(bench_bake PROPERTIES LINKER_LANGUAGE CXX)
endif()

add_executable(bench_layer bench_layer.c)
target_compile_options(bench_layer PRIVATE -Wall -Wextra)
target_link_libraries(bench_layer PRIVATE wisp_static)
set_target_properties(bench_layer PROPERTIES LINKER_LANGUAGE CXX)
