# soty_module(NAME [DEPS soty_a soty_b ...] [LIBS external ...] [PRIVATE_LIBS external ...])
# Makes the library soty_NAME (alias soty::NAME, exported as soty::NAME) from
# lib/src/NAME/*.cpp (an INTERFACE library while it has no sources) with the public headers
# under lib/include; lib/src is private to it. DEPS are the modules whose public headers it may
# include: the `walls` test (cmake/CheckWalls.cmake) fails on an include of any other module.
# LIBS are external libraries that its public headers use; PRIVATE_LIBS ones that only its
# sources use (their headers stay out of every consumer; the module's tests get them).
# soty::lib links every module.
set(SOTY_MODULES "" CACHE INTERNAL "")
set(SOTY_INCLUDE_DIRS $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/lib/include>
                      $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/lib/include>
                      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
function(soty_module name)
  cmake_parse_arguments(M "" "" "DEPS;LIBS;PRIVATE_LIBS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lib/src/${name}/*.cpp)
  if(srcs)
    add_library(soty_${name} STATIC ${srcs})
    target_include_directories(soty_${name} PUBLIC ${SOTY_INCLUDE_DIRS}
                                            PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)
    target_link_libraries(soty_${name} PUBLIC ${M_DEPS} ${M_LIBS}
                                       PRIVATE ${M_PRIVATE_LIBS} $<BUILD_INTERFACE:soty_warnings>)
  else()
    add_library(soty_${name} INTERFACE)
    target_include_directories(soty_${name} INTERFACE ${SOTY_INCLUDE_DIRS})
    target_link_libraries(soty_${name} INTERFACE ${M_DEPS} ${M_LIBS} ${M_PRIVATE_LIBS})
  endif()
  set_target_properties(soty_${name} PROPERTIES EXPORT_NAME ${name}
                                                SOTY_PRIVATE_LIBS "${M_PRIVATE_LIBS}")
  add_library(soty::${name} ALIAS soty_${name})
  set(SOTY_MODULES ${SOTY_MODULES} soty_${name} CACHE INTERNAL "")
endfunction()

# soty_write_module_deps(FILE): writes the declared module graph, read back from the targets'
# link libraries, as a CMake script for cmake/CheckWalls.cmake (SOTY_WALL_MODULES and
# SOTY_WALL_DEPS_<m>). Call it after every soty_module().
function(soty_write_module_deps file)
  set(names "")
  set(text "")
  foreach(t IN LISTS SOTY_MODULES)
    string(REGEX REPLACE "^soty_" "" m ${t})
    list(APPEND names ${m})
    get_target_property(type ${t} TYPE)
    if(type STREQUAL "INTERFACE_LIBRARY")
      get_target_property(libs ${t} INTERFACE_LINK_LIBRARIES)
    else()
      get_target_property(libs ${t} LINK_LIBRARIES)
    endif()
    set(deps "")
    foreach(l IN LISTS libs)
      if(l MATCHES "^soty(_|::)([a-z0-9_]+)$" AND NOT CMAKE_MATCH_2 STREQUAL "warnings")
        list(APPEND deps ${CMAKE_MATCH_2})
      endif()
    endforeach()
    string(APPEND text "set(SOTY_WALL_DEPS_${m} \"${deps}\")\n")
  endforeach()
  file(CONFIGURE OUTPUT ${file} CONTENT "set(SOTY_WALL_MODULES \"${names}\")\n${text}")
endfunction()

# soty_app(NAME SOURCES ...): an executable bin/NAME linking soty::lib and CLI11, installed.
function(soty_app name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/apps)
  target_link_libraries(${name} PRIVATE soty::lib CLI11::CLI11 soty_warnings)
  set_property(GLOBAL APPEND PROPERTY SOTY_APPS ${name})
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

# soty_test(FILE MODULE LABELS...): one GoogleTest binary per test source, registered with CTest.
# Tests see their module's private headers too (lib/src, e.g. "io/hdf5.hpp").
function(soty_test file module)
  get_filename_component(stem ${file} NAME_WE)
  set(target test_${stem})
  add_executable(${target} ${file})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)
  get_target_property(private_libs ${module} SOTY_PRIVATE_LIBS)
  if(private_libs)
    target_link_libraries(${target} PRIVATE ${private_libs})
  endif()
  target_link_libraries(${target} PRIVATE ${module} GTest::gtest GTest::gmock GTest::gtest_main
                                          soty_warnings)
  target_compile_definitions(${target} PRIVATE
    SOTY_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SOTY_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
    SOTY_PYTHON="${SOTY_PYTHON}")
  add_test(NAME ${stem} COMMAND ${target})
  set_tests_properties(${stem} PROPERTIES LABELS "${ARGN}" TIMEOUT 900
                       ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endfunction()
