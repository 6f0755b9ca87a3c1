# A mission planner's project: finds the installed tetherplan package and nothing else.
cmake_minimum_required(VERSION 3.22)
project(tetherplan_consumer CXX)
find_package(tetherplan CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE tetherplan::tetherplan)
