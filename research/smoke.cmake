# CTest tests research_intervention_lab, research_rollout_lab, research_leverage_lab and
# research_teacher_lab: each
# lab on tiny games, then the Python analyses (with the package soty from the build tree) on
# what it wrote. A step that exits non-zero, or a file a step should write that is missing or
# empty, fails the test.
cmake_minimum_required(VERSION 3.25)
set(work ${SOTY_WORK_DIR})
file(REMOVE_RECURSE ${work})
file(MAKE_DIRECTORY ${work})
set(bin ${SOTY_BIN_DIR})
set(research ${SOTY_SOURCE_DIR}/research)
set(ENV{PYTHONPATH} ${SOTY_PYTHONPATH})

function(run what)
  execute_process(COMMAND ${ARGN} WORKING_DIRECTORY ${work} RESULT_VARIABLE rc
                  OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("== ${what}\n${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${LAB} smoke test: ${what} failed (exit ${rc})")
  endif()
  set(last_out "${out}" PARENT_SCOPE)
endfunction()

function(expect_file path)
  if(NOT EXISTS ${path})
    message(FATAL_ERROR "${LAB} smoke test: ${path} was not written")
  endif()
  file(SIZE ${path} size)
  if(size EQUAL 0)
    message(FATAL_ERROR "${LAB} smoke test: ${path} is empty")
  endif()
endfunction()

function(expect_output fragment)
  string(FIND "${last_out}" "${fragment}" pos)
  if(pos EQUAL -1)
    message(FATAL_ERROR "${LAB} smoke test: the output lacks '${fragment}'")
  endif()
endfunction()

if(LAB STREQUAL "intervention_lab")
  # Two 20-second games with the teacher live, logged; the teacher's labels beside each log.
  file(MAKE_DIRECTORY ${work}/logs)
  run("intervention_lab" ${bin}/intervention_lab --games 2 --minutes 0.34 --seed 11 --threads 1
      --teacher --record ${work}/logs)
  expect_output("R: teacher rules live")
  set(logs ${work}/logs/game-000.h5 ${work}/logs/game-001.h5)
  foreach(log ${logs})
    expect_file(${log})
    run("soty-label auto ${log}" ${bin}/soty-label auto ${log})
  endforeach()
  expect_file(${work}/logs/game-000.labels.h5)
  set(py ${SOTY_PYTHON})
  run("intervention_goals.py labels" ${py} ${research}/intervention_goals.py labels ${logs})
  run("intervention_goals.py goals" ${py} ${research}/intervention_goals.py goals ${logs})
  run("intervention_outcomes.py" ${py} ${research}/intervention_outcomes.py ${logs})
  foreach(sub danger against arrivals before beside)
    run("intervention_outcomes.py ${sub}" ${py} ${research}/intervention_outcomes.py ${sub} ${logs})
  endforeach()
  run("block_race.py" ${py} ${research}/block_race.py 0.1 0.2 0.08 ${logs})
  run("early_danger.py" ${py} ${research}/early_danger.py ${logs})
elseif(LAB STREQUAL "rollout_lab")
  # One 20-second training game branched every 60th frame, with a placebo and the check that a
  # branch with R's own play is the recorded game; a dataset of its frames; the leverage.
  run("rollout_lab rollout" ${bin}/rollout_lab rollout --games 1 --minutes 0.34 --seed 1
      --stride 60 --placebo 6 --check --threads 1 --out ${work}/values.csv)
  expect_output("check: 0 of")
  expect_file(${work}/values.csv)
  run("rollout_lab dataset" ${bin}/rollout_lab dataset --games 1 --minutes 0.34 --seed 1
      --csv ${work}/values.csv --out ${work}/train.h5)
  expect_file(${work}/train.h5)
  run("soty-train evaluate on it" ${bin}/soty-train evaluate
      ${SOTY_SOURCE_DIR}/models/default.h5 ${work}/train.h5)
  run("rollout_leverage.py" ${SOTY_PYTHON} ${research}/rollout_leverage.py ${work}/values.csv
      --stride 60)
elseif(LAB STREQUAL "leverage_lab")
  # Half-minute training games (mirosot96: goals come quicker than on vss3v3), one on one and
  # three a side, every 60th frame before O's goals branched per candidate, with the check that
  # the branch's own controller with nothing forced is the recorded game; then the table.
  set(header "game,frame,candidate,robot,base_for,base_against,for,against,fired")
  foreach(k 1 3)
    if(k EQUAL 1)
      set(games 2)
    else()
      set(games 1)
    endif()
    set(csv ${work}/leverage-${k}.csv)
    run("leverage_lab --team-size ${k}" ${bin}/leverage_lab --games ${games} --minutes 0.5
        --field mirosot96 --seed 2 --team-size ${k} --stride 60 --check --threads 1 --out ${csv})
    expect_output("check: 0 of")
    expect_file(${csv})
    expect_file(${csv}.games.csv)
    file(STRINGS ${csv} lines)
    list(GET lines 0 first)
    if(NOT first STREQUAL header)
      message(FATAL_ERROR "${LAB} smoke test: ${csv} starts '${first}', not '${header}'")
    endif()
    list(LENGTH lines n)
    if(n LESS 2)
      message(FATAL_ERROR "${LAB} smoke test: ${csv} has no branch rows")
    endif()
    foreach(line ${lines})
      if(NOT line STREQUAL header AND NOT line MATCHES "^[0-9]+,[0-9]+,[a-z_]+,[0-2],[0-9]+,[0-9]+,[0-9]+,[0-9]+,-?[0-9]+$")
        message(FATAL_ERROR "${LAB} smoke test: ${csv}: bad row '${line}'")
      endif()
    endforeach()
    set(cands placebo sweep block guard keeper_out clear_wing stop wander)
    if(k EQUAL 3)
      list(APPEND cands second_back swap_block)
    endif()
    foreach(c ${cands})
      string(FIND "${lines}" ",${c}," pos)
      if(pos EQUAL -1)
        message(FATAL_ERROR "${LAB} smoke test: ${csv} has no ${c} rows")
      endif()
    endforeach()
    run("leverage_table.py --team-size ${k}" ${SOTY_PYTHON} ${research}/leverage_table.py ${csv}
        --boot 50)
    foreach(c ${cands} "sweep|block" "net of placebo, random-moment leverage above 0.3")
      expect_output("${c}")
    endforeach()
  endforeach()
  # Before R's goals: what the moves cost R.
  run("leverage_lab --before R" ${bin}/leverage_lab --games 2 --minutes 0.5 --field mirosot96
      --seed 2 --stride 60 --before R --threads 1 --out ${work}/cost.csv)
  expect_file(${work}/cost.csv)
  run("leverage_table.py --before R" ${SOTY_PYTHON} ${research}/leverage_table.py
      ${work}/cost.csv --before R --boot 50)
  expect_output("windows before R's goals")
  # A table needs its placebo: the lab refuses candidates without it (exit 2, naming it).
  execute_process(COMMAND ${bin}/leverage_lab --games 1 --minutes 0.1 --candidates sweep,block
                  --out ${work}/no-placebo.csv RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
  if(NOT rc EQUAL 2 OR NOT err MATCHES "placebo")
    message(FATAL_ERROR "${LAB} smoke test: --candidates without placebo gave exit ${rc}: ${err}")
  endif()
elseif(LAB STREQUAL "teacher_lab")
  # Tiny games (30 s, mirosot96: goals come quicker), the control, the product's teacher, the
  # same teacher through the lab's rule scene (it must give the teacher's games exactly), a rule
  # that never fires (it must give the control's), a defence-move rule and a combination, with
  # the truth diagnostics and the shadow; then both tables.
  set(out ${work}/t)
  run("teacher_lab" ${bin}/teacher_lab --games 3 --minutes 0.5 --field mirosot96 --seed 3
      --position-noise 0.005 --heading-noise 0.05 --threads 1 --truth --shadow
      --rules control,noop,teacher,teacher_rule,keeper_threat:hold=0.5,teacher+keeper_press
      --out ${out})
  expect_output("truth: rule fires on")
  expect_file(${out}.games.csv)
  expect_file(${out}.episodes.csv)
  # The paired checks: noop = control and teacher_rule = teacher, game for game.
  file(STRINGS ${out}.games.csv rows)
  foreach(pair "noop;control" "teacher_rule;teacher")
    list(GET pair 0 a)
    list(GET pair 1 b)
    foreach(g 0 1 2)
      set(sa "")
      set(sb "")
      foreach(row ${rows})
        if(row MATCHES "^${a},${g},([0-9]+),([0-9]+),")
          set(sa "${CMAKE_MATCH_1}:${CMAKE_MATCH_2}")
        elseif(row MATCHES "^${b},${g},([0-9]+),([0-9]+),")
          set(sb "${CMAKE_MATCH_1}:${CMAKE_MATCH_2}")
        endif()
      endforeach()
      if(sa STREQUAL "" OR NOT sa STREQUAL sb)
        message(FATAL_ERROR "${LAB} smoke test: game ${g}: ${a} ${sa}, ${b} ${sb}: must be equal")
      endif()
    endforeach()
  endforeach()
  run("teacher_table.py" ${SOTY_PYTHON} ${research}/teacher_table.py ${out} --markdown)
  expect_output("| t | keeper_threat:hold=0.5 | 3 |")
  run("teacher_table.py episodes" ${SOTY_PYTHON} ${research}/teacher_table.py episodes ${out})
  expect_output("teacher_rule@control")
  # Every arm is paired against the control: the lab refuses a list without it first (exit 2).
  execute_process(COMMAND ${bin}/teacher_lab --games 1 --minutes 0.1 --rules teacher
                  --out ${work}/no-control RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
  if(NOT rc EQUAL 2 OR NOT err MATCHES "control")
    message(FATAL_ERROR "${LAB} smoke test: --rules without control gave exit ${rc}: ${err}")
  endif()
else()
  message(FATAL_ERROR "smoke.cmake: unknown LAB '${LAB}'")
endif()
message("${LAB} smoke test: every step ran")
