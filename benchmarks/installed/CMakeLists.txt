# A program of a user's own, built against the installed package (scripts/benchmarks.sh installs the
# build into a prefix and builds this project with -DCMAKE_PREFIX_PATH=<prefix>): the library as a
# research code meets it, with its own compiler flags and the allocator's default settings.
cmake_minimum_required(VERSION 3.20)
project(hyperarm_installed_benchmarks CXX)
find_package(hyperarm REQUIRED)
find_package(benchmark REQUIRED)
set(HYPERARM_EXAMPLES "" CACHE PATH "the shipped examples (for the command's first calls)")
add_executable(bench_installed bench_installed.cpp)
target_link_libraries(bench_installed PRIVATE hyperarm::hyperarm benchmark::benchmark)
target_include_directories(bench_installed PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/..")  # baseline.hpp
get_filename_component(hyperarm_prefix "${hyperarm_DIR}/../../.." ABSOLUTE)
target_compile_definitions(bench_installed PRIVATE HYPERARM_INSTALLED_CLI="${hyperarm_prefix}/bin/hyperarm"
                                                   HYPERARM_EXAMPLES="${HYPERARM_EXAMPLES}")
