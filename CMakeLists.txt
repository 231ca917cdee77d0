cmake_minimum_required(VERSION 3.25)
project(soty VERSION 0.1.0 DESCRIPTION "Soccer-robot intervention-module ML toolkit" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
# Asserts stay on in RelWithDebInfo (programmer errors assert; see docs/errors.md).
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g")
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(SOTY_WERROR "Treat warnings as errors" ON)
option(SOTY_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SOTY_BUILD_TESTS "Build the tests" ON)
option(SOTY_BUILD_BENCH "Build the benchmarks" ON)

find_program(SOTY_CCACHE ccache)
if(SOTY_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${SOTY_CCACHE})
  set(CMAKE_C_COMPILER_LAUNCHER ${SOTY_CCACHE})
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs highgui)
find_package(CLI11 REQUIRED)
find_package(box2d REQUIRED)
find_package(Threads REQUIRED)

add_library(soty_warnings INTERFACE)
target_compile_options(soty_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion $<$<BOOL:${SOTY_WERROR}>:-Werror>)
if(SOTY_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  # g++ 12 with ASan inlines deeper and warns "may be used uninitialized" inside libstdc++'s
  # <regex> (std::function moves in regex_automaton.h; GCC bug 105616): not our code.
  add_compile_options(-Wno-maybe-uninitialized)
  add_link_options(-fsanitize=address,undefined)
endif()

include(cmake/SotyHelpers.cmake)
add_subdirectory(lib)
add_subdirectory(apps)
if(SOTY_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SOTY_BUILD_BENCH)
  add_subdirectory(bench)
endif()
