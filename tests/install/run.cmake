# CTest test install_package: installs the build in SOTY_BUILD_DIR into a temporary prefix,
# configures and builds the outside project tests/install/ against it
# (find_package(soty CONFIG REQUIRED), soty::lib), and runs it; imports the installed Python
# package soty from the prefix.
cmake_minimum_required(VERSION 3.25)
set(prefix ${SOTY_WORK_DIR}/prefix)
set(build ${SOTY_WORK_DIR}/consumer-build)
file(REMOVE_RECURSE ${SOTY_WORK_DIR})
file(MAKE_DIRECTORY ${SOTY_WORK_DIR})

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  message("== ${what}\n${out}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "install_package: ${what} failed (exit ${rc})")
  endif()
endfunction()

set(config_args "")
if(SOTY_CONFIG)
  set(config_args --config ${SOTY_CONFIG})
endif()
run("install into ${prefix}" ${CMAKE_COMMAND} --install ${SOTY_BUILD_DIR} --prefix ${prefix}
    ${config_args})

# What an outside project needs, and nothing of soty's build tree.
foreach(f lib/cmake/soty/sotyConfig.cmake lib/cmake/soty/sotyConfigVersion.cmake
          lib/cmake/soty/sotyTargets.cmake include/soty/core/version.hpp
          include/soty/game/match.hpp lib/libsoty_core.a bin/soty-record)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "install_package: ${prefix}/${f} was not installed")
  endif()
endforeach()
foreach(f include/soty/io/hdf5.hpp include/soty/nn/mlp_impl.hpp)
  if(EXISTS ${prefix}/${f})
    message(FATAL_ERROR "install_package: private header ${f} was installed")
  endif()
endforeach()
# The Python package soty: in the prefix's Python site folder (python/CMakeLists.txt computes
# it from the found Python's sysconfig), importable from there alone with the build tree's
# copy out of the way, and reading a file.
load_cache(${SOTY_BUILD_DIR} READ_WITH_PREFIX soty_ SOTY_PYTHON_INSTALL_DIR _Python3_EXECUTABLE)
set(site ${prefix}/${soty_SOTY_PYTHON_INSTALL_DIR})
if(NOT soty_SOTY_PYTHON_INSTALL_DIR OR NOT EXISTS ${site}/soty/__init__.py
   OR NOT EXISTS ${site}/soty/_schema.py)
  message(FATAL_ERROR "install_package: the Python package soty is not in '${site}'")
endif()
set(ENV{PYTHONPATH} ${site})
run("import soty from ${site}" ${soty__Python3_EXECUTABLE} -c
    "import soty, sys; assert soty.__file__.startswith(sys.argv[1]), soty.__file__; m = soty.open_model(sys.argv[2]); print(soty.__file__, m.layer_sizes, len(soty.open_dataset(sys.argv[3])))"
    ${site} ${SOTY_SOURCE_DIR}/models/default.h5 ${SOTY_SOURCE_DIR}/datasets/heldout.h5)
unset(ENV{PYTHONPATH})

file(GLOB_RECURSE targets_files ${prefix}/lib/cmake/soty/*.cmake)
foreach(f IN LISTS targets_files)
  file(READ ${f} text)
  foreach(tree ${SOTY_SOURCE_DIR} ${SOTY_BUILD_DIR})
    string(FIND "${text}" "${tree}/" pos)
    if(NOT pos EQUAL -1)
      message(FATAL_ERROR "install_package: ${f} names the tree ${tree}")
    endif()
  endforeach()
endforeach()

set(launcher "")
if(SOTY_LAUNCHER)
  set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${SOTY_LAUNCHER})
endif()
run("configure the outside project" ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_LIST_DIR} -B ${build}
    -G ${SOTY_GENERATOR} -DCMAKE_CXX_COMPILER=${SOTY_CXX_COMPILER}
    -DCMAKE_C_COMPILER=${SOTY_C_COMPILER} ${launcher}
    -DCMAKE_BUILD_TYPE=${SOTY_CONFIG} -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
run("build it" ${CMAKE_COMMAND} --build ${build} -j 2)
file(MAKE_DIRECTORY ${SOTY_WORK_DIR}/out)
run("run it" ${build}/consumer ${SOTY_WORK_DIR}/out)
message("install_package: the outside project found, linked and ran the installed soty")
