find_package(benchmark REQUIRED)
# bench/*_bench.cpp: one Google Benchmark binary each (bin/NAME), linking soty::lib.
# scripts/bench.sh builds and runs them all.
file(GLOB files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(f ${files})
  get_filename_component(stem ${f} NAME_WE)
  add_executable(${stem} ${f})
  target_link_libraries(${stem} PRIVATE soty::lib benchmark::benchmark soty_warnings)
  target_compile_definitions(${stem} PRIVATE SOTY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(stem STREQUAL "fann_bench")
    target_link_libraries(${stem} PRIVATE doublefann)  # double precision, as soty
  endif()
endforeach()

# The experiment driver behind the README's "How it got there" (issue 5): not a benchmark.
add_executable(intervention_lab intervention_lab.cpp)
target_link_libraries(intervention_lab PRIVATE soty::lib CLI11::CLI11 soty_warnings)

# Labels from branched replays (docs/edge.md section 19): an experiment driver, not a benchmark.
add_executable(rollout_lab rollout_lab.cpp)
target_link_libraries(rollout_lab PRIVATE soty::lib CLI11::CLI11 soty_warnings)
