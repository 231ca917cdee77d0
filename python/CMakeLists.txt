# The Python package soty (python/soty/): pure Python on numpy and h5py (Debian's python3-numpy
# and python3-h5py). Usable from the build tree with PYTHONPATH=build/python (copied there at
# build time); `cmake --install` puts it into the prefix's Python site folder, computed from
# the found Python's sysconfig relative to the prefix (on Debian lib/python3/dist-packages,
# the deb_system scheme; elsewhere posix_prefix's lib/python3.X/site-packages).
if(NOT DEFINED Python3_ROOT_DIR AND EXISTS /usr/bin/python3)
  set(Python3_ROOT_DIR /usr)  # Debian's python first, as tests/CMakeLists.txt
endif()
set(Python3_FIND_VIRTUALENV STANDARD)
find_package(Python3 COMPONENTS Interpreter)
set(SOTY_PYTHON_EXECUTABLE "${Python3_EXECUTABLE}" CACHE INTERNAL
    "The Python that runs the package's tests and research/'s analyses")

file(GLOB soty_py_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/soty/*.py)
set(SOTY_PYTHON_BUILD_DIR ${PROJECT_BINARY_DIR}/python CACHE INTERNAL
    "The build tree's Python folder (PYTHONPATH) holding the package soty")
set(soty_py_outputs "")
foreach(f ${soty_py_sources})
  get_filename_component(name ${f} NAME)
  set(out ${SOTY_PYTHON_BUILD_DIR}/soty/${name})
  add_custom_command(OUTPUT ${out} COMMAND ${CMAKE_COMMAND} -E copy ${f} ${out}
                     DEPENDS ${f} COMMENT "python/soty/${name}")
  list(APPEND soty_py_outputs ${out})
endforeach()
add_custom_target(soty_python ALL DEPENDS ${soty_py_outputs})

if(SOTY_INSTALL)
  set(soty_site lib/python3/dist-packages)
  if(Python3_Interpreter_FOUND)
    execute_process(
      COMMAND ${Python3_EXECUTABLE} -c
              "import sysconfig as s; n = 'deb_system' if 'deb_system' in s.get_scheme_names() else 'posix_prefix'; v = {k: '/P' for k in ('base', 'platbase', 'installed_base', 'installed_platbase')}; print(s.get_path('purelib', n, vars=v)[3:])"
      OUTPUT_VARIABLE soty_site_found OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc)
    if(rc EQUAL 0 AND soty_site_found)
      set(soty_site ${soty_site_found})
    endif()
  endif()
  set(SOTY_PYTHON_INSTALL_DIR ${soty_site} CACHE STRING
      "Where cmake --install puts the Python package soty, relative to the prefix")
  install(FILES ${soty_py_sources} DESTINATION ${SOTY_PYTHON_INSTALL_DIR}/soty)
endif()
