# A program that uses graspq as an outside project would: through the installed CMake package.
cmake_minimum_required(VERSION 3.22)
project(graspq_consumer LANGUAGES CXX)
find_package(graspq 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE graspq::graspq)
