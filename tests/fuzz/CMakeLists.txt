# libFuzzer targets (-DSWARM_FUZZ=ON with clang; docs/HARDENING.md). Each has a committed
# seed corpus in corpus/<target>/; ctest replays it (fuzz.<target>.corpus, label fuzz) and
# fuzzes for a bounded time (fuzz.<target>.run, label fuzz; SWARM_FUZZ_SECONDS, default 20).
set(SWARM_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz target runs in ctest (fuzz.<target>.run)")

function(swarm_fuzz_target name)
  add_executable(${name} ${name}.cpp)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE ${ARGN})
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set(dict ${CMAKE_CURRENT_SOURCE_DIR}/${name}.dict)
  set(dict_opt "")
  if(EXISTS ${dict})
    set(dict_opt -dict=${dict})
  endif()
  # Replays every committed input (corpus and regressions): runs each once, fails on any finding.
  add_test(NAME fuzz.${name}.corpus COMMAND ${name} -runs=0 -timeout=30 -rss_limit_mb=2048 -malloc_limit_mb=512 ${corpus})
  set_tests_properties(fuzz.${name}.corpus PROPERTIES TIMEOUT 120 LABELS fuzz
                       ENVIRONMENT "UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1")
  # Fuzzes for a bounded time from the corpus (new inputs go to a scratch folder, not the repo).
  add_test(NAME fuzz.${name}.run
           COMMAND ${CMAKE_COMMAND} -E env UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
                   ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh $<TARGET_FILE:${name}> ${corpus}
                   ${CMAKE_CURRENT_BINARY_DIR}/work/${name} ${SWARM_FUZZ_SECONDS} ${dict_opt})
  set_tests_properties(fuzz.${name}.run PROPERTIES TIMEOUT 300 LABELS fuzz)
endfunction()

swarm_fuzz_target(fuzz_config swarm::core)
swarm_fuzz_target(fuzz_set swarm::core yaml-cpp)
# The config targets' seed writers read the repository's scenario files.
foreach(t fuzz_config fuzz_set)
  target_compile_definitions(${t} PRIVATE SWARM_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/launch/scenarios"
                             SWARM_TEST_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/tests/integration/scenarios")
endforeach()
swarm_fuzz_target(fuzz_world_cdr swarm::dds swarm::engine)
swarm_fuzz_target(fuzz_agent_cdr swarm::dds swarm::engine)
swarm_fuzz_target(fuzz_truth_map_cdr swarm::dds swarm::engine)
