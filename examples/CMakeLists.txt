# A research project that uses an installed hyperarm:
#   cmake -S examples -B build-ex -DCMAKE_PREFIX_PATH=<prefix> && cmake --build build-ex
cmake_minimum_required(VERSION 3.20)
project(hyperarm_examples LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(hyperarm 0.1 REQUIRED)
add_executable(quickstart quickstart.cpp)
target_link_libraries(quickstart PRIVATE hyperarm::hyperarm)
add_executable(scenario scenario.cpp)
target_link_libraries(scenario PRIVATE hyperarm::config)
