# An outside project using the installed shotdyn package.
cmake_minimum_required(VERSION 3.25)
project(shotdyn_consumer CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(shotdyn REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE shotdyn::shotdyn)
