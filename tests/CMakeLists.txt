find_package(GTest REQUIRED)

# The Python the tests run (SOTY_PYTHON): one with h5py and numpy. Debian's /usr/bin/python3 is
# looked at first (Python3_ROOT_DIR), ahead of any other python3 on PATH (pyenv, conda), which
# often lacks them; -DPython3_EXECUTABLE=... picks another.
if(NOT DEFINED Python3_ROOT_DIR AND EXISTS /usr/bin/python3)
  set(Python3_ROOT_DIR /usr)
endif()
set(Python3_FIND_VIRTUALENV STANDARD)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import h5py, numpy"
                RESULT_VARIABLE soty_h5py_missing OUTPUT_QUIET ERROR_QUIET)
if(soty_h5py_missing)
  message(FATAL_ERROR "${Python3_EXECUTABLE} cannot import h5py and numpy, which the tests need: "
          "install python3-h5py python3-numpy (scripts/install-deps.sh) or pass "
          "-DPython3_EXECUTABLE=<a python with them>")
endif()
set(SOTY_PYTHON ${Python3_EXECUTABLE})
# tests/<module>/*_test.cpp link soty_<module>; tests/integration/* link everything and may run
# the apps (bin dir in SOTY_BIN_DIR). A file named *_slow_test.cpp is labelled slow.
# tests/common/ holds header-only helpers (no tests of its own): every test links
# soty_test_common and includes "common/test_util.hpp".
add_library(soty_test_common INTERFACE)
target_include_directories(soty_test_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
file(GLOB module_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${module_dirs})
  get_filename_component(module ${dir} NAME)
  if(NOT IS_DIRECTORY ${dir} OR module STREQUAL "common")
    continue()
  endif()
  file(GLOB files CONFIGURE_DEPENDS ${dir}/*_test.cpp)
  foreach(f ${files})
    set(labels unit)
    set(lib soty_${module})
    if(module STREQUAL "integration")
      set(labels integration)
      set(lib soty_lib)
    endif()
    if(f MATCHES "_slow_test\\.cpp$")
      list(APPEND labels slow)
    endif()
    soty_test(${f} ${lib} ${labels})
    get_filename_component(stem ${f} NAME_WE)
    target_link_libraries(test_${stem} PRIVATE soty_test_common)
    if(module STREQUAL "integration")
      get_property(apps GLOBAL PROPERTY SOTY_APPS)
      add_dependencies(test_${stem} ${apps})
    endif()
  endforeach()
endforeach()

# The module walls (cmake/CheckWalls.cmake, docs/development.md): every include of
# lib/src/<m>, lib/include/soty/<m> and apps/ against the graph declared in lib/CMakeLists.txt,
# read back from the targets; walls_selftest checks that it fails on an undeclared edge.
soty_write_module_deps(${PROJECT_BINARY_DIR}/soty_module_deps.cmake)
add_test(NAME walls COMMAND ${CMAKE_COMMAND} -DSOTY_ROOT=${PROJECT_SOURCE_DIR}
         -DSOTY_DEPS_FILE=${PROJECT_BINARY_DIR}/soty_module_deps.cmake
         -P ${PROJECT_SOURCE_DIR}/cmake/CheckWalls.cmake)
add_test(NAME walls_selftest COMMAND ${CMAKE_COMMAND} -DSOTY_ROOT=${PROJECT_SOURCE_DIR}
         -DSOTY_DEPS_FILE=${PROJECT_BINARY_DIR}/soty_module_deps.cmake
         -DSOTY_WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/walls_selftest
         -P ${CMAKE_CURRENT_SOURCE_DIR}/walls/selftest.cmake)
add_test(NAME no_physics COMMAND ${CMAKE_COMMAND}
         -DSOTY_DEPS_FILE=${PROJECT_BINARY_DIR}/soty_module_deps.cmake
         -P ${CMAKE_CURRENT_SOURCE_DIR}/walls/no_physics.cmake)
set_tests_properties(walls walls_selftest no_physics PROPERTIES LABELS unit TIMEOUT 120)

# An outside CMake project (tests/install/) finds an install of this build in a temporary
# prefix with find_package(soty CONFIG REQUIRED), links soty::lib and runs.
add_test(NAME install_package COMMAND ${CMAKE_COMMAND}
         -DSOTY_BUILD_DIR=${PROJECT_BINARY_DIR} -DSOTY_SOURCE_DIR=${PROJECT_SOURCE_DIR}
         -DSOTY_WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_package
         -DSOTY_GENERATOR=${CMAKE_GENERATOR}
         -DSOTY_CXX_COMPILER=${CMAKE_CXX_COMPILER}
         -DSOTY_C_COMPILER=${CMAKE_C_COMPILER}
         -DSOTY_LAUNCHER=${SOTY_CCACHE}
         -DSOTY_CONFIG=$<CONFIG>
         -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run.cmake)
set_tests_properties(install_package PROPERTIES LABELS integration TIMEOUT 300)

# The Python FIRASim peers' one codec (scripts/firasim_wire.py, shared by the probe and the
# tests' team client) against FIRASim's own datagrams in tests/net/data/.
add_test(NAME firasim_wire COMMAND ${SOTY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/firasim_wire_test.py)
set_tests_properties(firasim_wire PROPERTIES LABELS unit TIMEOUT 60)
