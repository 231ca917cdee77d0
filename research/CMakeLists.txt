# research/: the experiment drivers (labs) and analyses the README's figures rest on, and the
# lab notebook (research/README.md). Not product tools: each lab has a smoke test in CTest
# (label `research`) that builds it, runs it on tiny games and runs its Python analyses on
# what it wrote, so that CI keeps them working.

# The driver behind the README's "How it got there" (issue 5) and most of the notebook.
add_executable(intervention_lab intervention_lab.cpp)
target_link_libraries(intervention_lab PRIVATE soty::lib CLI11::CLI11 soty_warnings)

# Labels from branched replays (notebook section 19); its branching is game::Branch, the one
# soty-label outcomes uses too.
add_executable(rollout_lab rollout_lab.cpp)
target_link_libraries(rollout_lab PRIVATE soty::lib CLI11::CLI11 soty_warnings)

# Candidate interventions' leverage before O's goals (notebook sections 20-21, issue 29).
add_executable(leverage_lab leverage_lab.cpp)
target_link_libraries(leverage_lab PRIVATE soty::lib CLI11::CLI11 soty_warnings)

# Live rules for R's intervention against the plain ASM, paired on the same seeds (notebook
# sections 22-25, issue 29's teacher).
add_executable(teacher_lab teacher_lab.cpp)
target_link_libraries(teacher_lab PRIVATE soty::lib CLI11::CLI11 soty_warnings)

foreach(lab intervention_lab rollout_lab leverage_lab teacher_lab)
  add_test(NAME research_${lab}
           COMMAND ${CMAKE_COMMAND} -DLAB=${lab} -DSOTY_BIN_DIR=${PROJECT_BINARY_DIR}/bin
                   -DSOTY_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DSOTY_PYTHON=${SOTY_PYTHON_EXECUTABLE}
                   -DSOTY_PYTHONPATH=${SOTY_PYTHON_BUILD_DIR}
                   -DSOTY_WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/smoke_${lab}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/smoke.cmake)
  set_tests_properties(research_${lab} PROPERTIES LABELS research TIMEOUT 300)
endforeach()
