cmake_minimum_required(VERSION 3.25)
# The version lives here and nowhere else: lib/include/soty/core/version.hpp.in is configured
# from it, and sotyConfigVersion.cmake carries it.
project(soty VERSION 0.1.0 DESCRIPTION "Soccer-robot intervention-module ML toolkit" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Tests, benchmarks, -Werror, ccache and the default build type only when soty is the top-level
# project; as a subproject (add_subdirectory, FetchContent) it builds the library and the apps.
if(PROJECT_IS_TOP_LEVEL)
  set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
  endif()
  # Asserts stay on in RelWithDebInfo (internal invariants assert; see docs/errors.md).
  set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g")
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

option(SOTY_WERROR "Treat warnings as errors" ${PROJECT_IS_TOP_LEVEL})
option(SOTY_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SOTY_BUILD_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(SOTY_BUILD_BENCH "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(SOTY_INSTALL "Install rules for the library, its headers, its CMake package and the apps"
       ON)

find_program(SOTY_CCACHE ccache)
if(SOTY_CCACHE AND PROJECT_IS_TOP_LEVEL)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${SOTY_CCACHE})
  set(CMAKE_C_COMPILER_LAUNCHER ${SOTY_CCACHE})
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(ZLIB REQUIRED)  # HDF5's deflate, run by soty for direct chunk writes (lib/src/io/chunk_encoder.hpp)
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
# Coverage for libFuzzer in every target; the harnesses in fuzz/ add the fuzzer's main.
option(SOTY_FUZZ "Build the libFuzzer harnesses in fuzz/ (clang only; see scripts/fuzz.sh)" OFF)
if(SOTY_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Determinism: no floating-point contraction (FMA) anywhere, so results do not depend on the
# -march a build adds; the golden game hashes (tests/game/golden_test.cpp) hold in every build
# type. The one exception, the nn kernels, is in lib/CMakeLists.txt (docs/development.md).
add_compile_options(-ffp-contract=off)

include(cmake/SotyHelpers.cmake)
add_subdirectory(lib)
add_subdirectory(apps)
add_subdirectory(python)  # the Python package soty (python/soty), build tree and install
if(SOTY_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SOTY_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(SOTY_BUILD_TESTS)
  add_subdirectory(research)  # the labs behind the README's figures, smoke-tested (label research)
endif()
if(SOTY_FUZZ)
  add_subdirectory(fuzz)
endif()

# cmake --install: headers, the static libraries, the apps and the CMake package, so that an
# outside project does find_package(soty CONFIG REQUIRED) and links soty::lib
# (tests/install/ is such a project; docs/development.md).
if(SOTY_INSTALL)
  set(SOTY_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/soty)
  install(TARGETS ${SOTY_MODULES} soty_net_proto soty_lib EXPORT sotyTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(DIRECTORY lib/include/soty ${PROJECT_BINARY_DIR}/lib/include/soty
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
  install(EXPORT sotyTargets NAMESPACE soty:: DESTINATION ${SOTY_CMAKE_DIR})
  configure_package_config_file(cmake/sotyConfig.cmake.in
    ${PROJECT_BINARY_DIR}/sotyConfig.cmake INSTALL_DESTINATION ${SOTY_CMAKE_DIR})
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/sotyConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/sotyConfig.cmake ${PROJECT_BINARY_DIR}/sotyConfigVersion.cmake
          DESTINATION ${SOTY_CMAKE_DIR})
endif()
