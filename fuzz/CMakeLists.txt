# libFuzzer harnesses (docs/errors.md, "Fuzzed readers"): every fuzz/<name>_fuzz.cpp becomes
# bin/<name>_fuzz; its seeds are fuzz/corpus/<name>/. A harness names the modules it links in
# a line "// soty-modules: io label" (soty::lib, everything, when it names none), so the fuzz
# build compiles only what the harnesses use. A reader that sits in a large module may
# instead name its own sources, relative to lib/src, in "// soty-sources: host/serial.cpp":
# they are compiled into the harness alone (the serial frame parser needs link, not the
# simulator, the agent and the game that the host module links). Built only with
# -DSOTY_FUZZ=ON by clang, which scripts/fuzz.sh sets up (ASan + UBSan, build-fuzz/).
file(GLOB harnesses CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp)
foreach(f ${harnesses})
  get_filename_component(name ${f} NAME_WE)
  file(STRINGS ${f} modules_line REGEX "^// soty-modules:")
  file(STRINGS ${f} sources_line REGEX "^// soty-sources:")
  set(libs soty::lib)
  if(modules_line)
    string(REGEX REPLACE "^// soty-modules:[ ]*" "" modules "${modules_line}")
    separate_arguments(modules)
    list(TRANSFORM modules PREPEND soty_ OUTPUT_VARIABLE libs)
  endif()
  set(sources "")
  if(sources_line)
    string(REGEX REPLACE "^// soty-sources:[ ]*" "" sources "${sources_line}")
    separate_arguments(sources)
    list(TRANSFORM sources PREPEND ${PROJECT_SOURCE_DIR}/lib/src/)
  endif()
  add_executable(${name} ${f} ${sources})
  target_link_libraries(${name} PRIVATE ${libs})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
