# libFuzzer harnesses, one per parser of outside input (docs/testing.md): built with
# -DALA_FUZZ=ON -DALA_SANITIZE=address,undefined and clang. Each harness NAME is fuzz_NAME.cpp,
# its seed corpus corpus/NAME/ and its dictionary, where one helps, NAME.dict.
#
# CTest runs every harness once over its corpus and regressions/NAME/ (the inputs that once
# crashed it), so a fixed crash stays fixed; scripts/fuzz runs them for a time.

# ala_fuzzer(NAME LIBS ...): the harness fuzz_NAME and its CTest test fuzz_NAME_corpus.
function(ala_fuzzer name)
  cmake_parse_arguments(F "" "" "LIBS" ${ARGN})
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${F_LIBS} ala_warnings)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set(dirs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    list(APPEND dirs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  endif()
  # -runs=0: every input of the folders once, no mutation, nothing written.
  add_test(NAME fuzz_${name}_corpus COMMAND fuzz_${name} -runs=0 ${dirs})
  set_tests_properties(fuzz_${name}_corpus PROPERTIES LABELS fuzz TIMEOUT 300)
endfunction()

ala_fuzzer(request_head LIBS ala_daemon)
ala_fuzzer(request_parsing LIBS ala_daemon)
ala_fuzzer(api LIBS ala_daemon)
# The temporary folder of the store (tests/server/temp_dir.hpp).
target_include_directories(fuzz_api PRIVATE ${PROJECT_SOURCE_DIR}/tests/server)
ala_fuzzer(job_config LIBS ala::core)
ala_fuzzer(world_list LIBS ala::core)
ala_fuzzer(study LIBS ala_study)
ala_fuzzer(genome_file LIBS ala::core)
ala_fuzzer(checkpoint LIBS ala::core)
