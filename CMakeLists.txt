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
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs highgui videoio calib3d)
find_package(CLI11 REQUIRED)
find_package(box2d REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

add_library(soty_warnings INTERFACE)
target_compile_options(soty_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion $<$<BOOL:${SOTY_WERROR}>:-Werror>)
# g++ 12 false positives inside libstdc++, off for g++ before 13: at -O3 (Release) it warns
# that std::string's memcpy "may overlap" in plain appends (GCC bug 105329) and that a
# std::string member "may be used uninitialized" in its destructor; with ASan the same for
# std::function moves inside <regex> (GCC bug 105616).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(soty_warnings INTERFACE -Wno-restrict -Wno-maybe-uninitialized)
endif()
if(SOTY_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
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
