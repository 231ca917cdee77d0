# libFuzzer harnesses (docs/development.md, "Fuzzing"): every fuzz/<name>_fuzz.cpp becomes
# bin/<name>_fuzz; its seeds are fuzz/corpus/<name>/. A harness names the modules it links in
# a line "// soty-modules: io label" (soty::lib, everything, when it names none), so the fuzz
# build compiles only what the harnesses use. Built only with -DSOTY_FUZZ=ON by clang, which
# scripts/fuzz.sh sets up (ASan + UBSan, build-fuzz/).
file(GLOB harnesses CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp)
foreach(f ${harnesses})
  get_filename_component(name ${f} NAME_WE)
  file(STRINGS ${f} modules_line REGEX "^// soty-modules:")
  set(libs soty::lib)
  if(modules_line)
    string(REGEX REPLACE "^// soty-modules:[ ]*" "" modules "${modules_line}")
    separate_arguments(modules)
    list(TRANSFORM modules PREPEND soty_ OUTPUT_VARIABLE libs)
  endif()
  add_executable(${name} ${f})
  target_link_libraries(${name} PRIVATE ${libs})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
