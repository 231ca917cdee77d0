# Checks that cmake/CheckWalls.cmake fails on each kind of broken wall and passes otherwise:
# on a copy of lib/ and apps/ in SOTY_WORK_DIR, one edit at a time (CTest test walls_selftest).
cmake_minimum_required(VERSION 3.25)
set(check ${SOTY_ROOT}/cmake/CheckWalls.cmake)
set(copy ${SOTY_WORK_DIR}/tree)
file(REMOVE_RECURSE ${copy})
file(MAKE_DIRECTORY ${copy})
file(COPY ${SOTY_ROOT}/lib ${SOTY_ROOT}/apps DESTINATION ${copy})

set(failures "")
# run_case(NAME FILE TEXT EXPECT): appends TEXT to FILE (relative to the copy), runs the check,
# wants it to pass (EXPECT "") or to fail with output containing EXPECT, then restores FILE.
function(run_case name rel text expect)
  set(f ${copy}/${rel})
  set(saved "")
  if(EXISTS ${f})
    file(READ ${f} saved)
  endif()
  file(APPEND ${f} "${text}\n")
  execute_process(COMMAND ${CMAKE_COMMAND} -DSOTY_ROOT=${copy} -DSOTY_DEPS_FILE=${SOTY_DEPS_FILE}
                          -P ${check}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(saved STREQUAL "")
    file(REMOVE ${f})
  else()
    file(WRITE ${f} "${saved}")
  endif()
  if(expect STREQUAL "")
    if(NOT rc EQUAL 0)
      list(APPEND failures "${name}: the check failed where it should pass:\n${out}")
    endif()
  else()
    string(FIND "${out}" "${expect}" pos)
    if(rc EQUAL 0 OR pos EQUAL -1)
      list(APPEND failures "${name}: wanted a failure naming `${expect}`, got exit ${rc}:\n${out}")
    endif()
  endif()
  message("${name}: exit ${rc}")
  set(failures "${failures}" PARENT_SCOPE)
endfunction()

run_case(unchanged lib/src/core/log.cpp "" "")
run_case(transitive_dep_allowed lib/src/game/match.cpp "#include \"soty/geometry/vec2.hpp\"" "")
run_case(app_any_public_header apps/record/main.cpp "#include \"soty/train/fit.hpp\"" "")
run_case(undeclared_edge_in_source lib/src/core/log.cpp "#include \"soty/train/fit.hpp\""
         "lib/src/core/log.cpp:")
run_case(undeclared_edge_message lib/src/core/log.cpp "#include \"soty/train/fit.hpp\""
         "soty_core does not depend on soty_train")
run_case(undeclared_edge_in_header lib/include/soty/geometry/vec2.hpp
         "#include \"soty/sim/world.hpp\"" "soty_geometry does not depend on soty_sim")
run_case(upward_edge lib/src/sim/world.cpp "#include \"soty/game/match.hpp\""
         "soty_sim does not depend on soty_game")
run_case(unknown_module lib/src/core/log.cpp "#include \"soty/nosuch/thing.hpp\""
         "no module `nosuch`")
run_case(hdf5_in_public_header lib/include/soty/io/gamelog.hpp "#include <hdf5.h>"
         "includes <hdf5.h>")
run_case(private_header_of_other_module lib/src/sim/world.cpp "#include \"io/hdf5.hpp\""
         "module `sim` includes the private header \"io/hdf5.hpp\" of module `io`")
run_case(private_header_in_public_header lib/include/soty/nn/mlp.hpp "#include \"nn/mlp_impl.hpp\""
         "public header includes the private header")
run_case(private_header_in_app apps/train/main.cpp "#include \"nn/mlp_impl.hpp\""
         "an app includes the private header")
run_case(impl_accessor lib/include/soty/nn/mlp.hpp "  const Impl& impl() const;"
         "exposes its Impl")
run_case(undeclared_folder lib/src/nosuch/x.cpp "int x;" "folder of no declared module")

if(failures)
  string(REPLACE ";" "\n" text "${failures}")
  message(FATAL_ERROR "walls_selftest:\n${text}")
endif()
message("walls_selftest: every case as expected")
