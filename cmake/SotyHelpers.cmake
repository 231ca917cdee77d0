# soty_module(NAME [DEPS soty_a soty_b ...] [LIBS external ...])
# Makes the library soty_NAME from lib/src/NAME/*.cpp (an INTERFACE library while it has
# no sources) with the public headers under lib/include. soty::lib links every module.
set(SOTY_MODULES "" CACHE INTERNAL "")
function(soty_module name)
  cmake_parse_arguments(M "" "" "DEPS;LIBS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lib/src/${name}/*.cpp)
  if(srcs)
    add_library(soty_${name} STATIC ${srcs})
    target_include_directories(soty_${name} PUBLIC ${PROJECT_SOURCE_DIR}/lib/include
                                            PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)
    target_link_libraries(soty_${name} PUBLIC ${M_DEPS} ${M_LIBS} PRIVATE soty_warnings)
  else()
    add_library(soty_${name} INTERFACE)
    target_include_directories(soty_${name} INTERFACE ${PROJECT_SOURCE_DIR}/lib/include)
    target_link_libraries(soty_${name} INTERFACE ${M_DEPS} ${M_LIBS})
  endif()
  add_library(soty::${name} ALIAS soty_${name})
  set(SOTY_MODULES ${SOTY_MODULES} soty_${name} CACHE INTERNAL "")
endfunction()

# soty_app(NAME SOURCES ...): an executable bin/NAME linking soty::lib and CLI11.
function(soty_app name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/apps)
  target_link_libraries(${name} PRIVATE soty::lib CLI11::CLI11 soty_warnings)
  set_property(GLOBAL APPEND PROPERTY SOTY_APPS ${name})
endfunction()

# soty_test(FILE MODULE LABELS...): one GoogleTest binary per test source, registered with CTest.
function(soty_test file module)
  get_filename_component(stem ${file} NAME_WE)
  set(target test_${stem})
  add_executable(${target} ${file})
  target_link_libraries(${target} PRIVATE ${module} GTest::gtest GTest::gmock GTest::gtest_main
                                          soty_warnings)
  target_compile_definitions(${target} PRIVATE
    SOTY_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SOTY_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
    SOTY_PYTHON="/usr/bin/python3")
  add_test(NAME ${stem} COMMAND ${target})
  set_tests_properties(${stem} PROPERTIES LABELS "${ARGN}" TIMEOUT 900
                       ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endfunction()
