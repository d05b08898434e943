# A downstream project built against an installed zmpc: find_package(zmpc) + zmpc::zmpc.
cmake_minimum_required(VERSION 3.25)
project(zmpc_consumer LANGUAGES CXX)
find_package(zmpc 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE zmpc::zmpc)
