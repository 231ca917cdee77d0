# A project outside soty that uses an installed soty the documented way
# (docs/development.md "Using soty from another CMake project"). Built and run by the CTest
# test install_package (tests/install/run.cmake) against an install into a temporary prefix.
cmake_minimum_required(VERSION 3.25)
project(soty_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(soty 0.1 CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE soty::lib)
