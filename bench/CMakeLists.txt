find_package(benchmark REQUIRED)
# bench/*_bench.cpp: one Google Benchmark binary each (bin/NAME), linking soty::lib.
# scripts/bench.sh builds and runs them all. The experiment drivers (labs) and their analyses
# are in research/.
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
