# Fuzz targets: one LLVMFuzzerTestOneInput per parser, each in NAME_fuzz.cc.
#
# With the fuzz preset (clang, HEXSIM_FUZZ: every library compiled with coverage
# instrumentation, ASan and UBSan) each becomes a libFuzzer binary NAME_fuzz and a test
# fuzz_NAME (label `fuzz`) that loads the seed corpus corpus/NAME/ and every input that
# ever crashed it, regressions/NAME/, then fuzzes for a fixed number of executions
# with -seed=1 (fuzz_run.cmake). Build them all with the target fuzz_targets.
#
# In every other build each becomes NAME_replay (fuzz_replay_main.cc: the same entry
# point fed each file of the two folders once) and a test fuzz_replay_NAME (label
# `unit`), so that every seed and every old crash stays covered by the gcc, ASan and
# UBSan runs too.
#
# corpus/ is written by fuzz_seed_corpus (seed_corpus.cc) and the test
# fuzz_seed_corpus_current fails when the files in the tree differ from what it writes:
#   build/release/bin/fuzz_seed_corpus test/fuzz/corpus

if(HEXSIM_FUZZ)
  add_custom_target(fuzz_targets)
endif()

# hexsim_fuzz_target(NAME RUNS n LIBS lib...): NAME_fuzz.cc fuzzed for n executions.
function(hexsim_fuzz_target name)
  cmake_parse_arguments(ARG "" "RUNS" "LIBS" ${ARGN})
  set(source ${CMAKE_CURRENT_SOURCE_DIR}/${name}_fuzz.cc)
  set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set(regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  if(HEXSIM_FUZZ)
    add_executable(${name}_fuzz ${source})
    target_link_libraries(${name}_fuzz PRIVATE ${ARG_LIBS})
    target_include_directories(${name}_fuzz PRIVATE ${HEXSIM_SOURCE_DIR})
    target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
    target_compile_definitions(${name}_fuzz PRIVATE HEXSIM_SOURCE_DIR="${HEXSIM_SOURCE_DIR}")
    add_dependencies(fuzz_targets ${name}_fuzz)
    add_test(NAME fuzz_${name}
      COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:${name}_fuzz> -DRUNS=${ARG_RUNS}
              -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work/${name} -DSEEDS=${seeds}
              -DREGRESSIONS=${regressions} -P ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_run.cmake)
    set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz)
  else()
    add_executable(${name}_replay ${source} fuzz_replay_main.cc)
    target_link_libraries(${name}_replay PRIVATE ${ARG_LIBS})
    target_include_directories(${name}_replay PRIVATE ${HEXSIM_SOURCE_DIR})
    target_compile_definitions(${name}_replay PRIVATE HEXSIM_SOURCE_DIR="${HEXSIM_SOURCE_DIR}")
    add_test(NAME fuzz_replay_${name} COMMAND ${name}_replay ${seeds} ${regressions})
    set_tests_properties(fuzz_replay_${name} PROPERTIES LABELS unit)
  endif()
endfunction()

# Executions per target: about 4-20 s each on one core of the CI machine, about 95 s
# of fuzzing in all, 50 s of wall time with two at once.
hexsim_fuzz_target(mk_decoder RUNS 750000 LIBS hexsim_wire)
hexsim_fuzz_target(gs_packet RUNS 1500000 LIBS hexsim_wire)
hexsim_fuzz_target(gs_stream RUNS 375000 LIBS hexsim_wire)
hexsim_fuzz_target(gs_signed RUNS 750000 LIBS hexsim_wire)
hexsim_fuzz_target(time_sync RUNS 375000 LIBS hexsim_wire)
hexsim_fuzz_target(inputs_log RUNS 150000 LIBS hexsim_wire)
hexsim_fuzz_target(pose_datagram RUNS 62500 LIBS hexsim_hexgs)
hexsim_fuzz_target(pose_csv RUNS 30000 LIBS hexsim_hexgs)
hexsim_fuzz_target(hexgs_config RUNS 50000 LIBS hexsim_hexgs)
hexsim_fuzz_target(fsw_config RUNS 25000 LIBS hexfsw_app)
hexsim_fuzz_target(scenario RUNS 15000 LIBS hexsim_app)
hexsim_fuzz_target(csv_table RUNS 30000 LIBS hexsim_app)

# The seed corpus generator and its check against the files in the tree.
if(NOT HEXSIM_FUZZ)
  add_executable(fuzz_seed_corpus seed_corpus.cc)
  target_link_libraries(fuzz_seed_corpus PRIVATE hexsim_wire hexsim_hexgs)
  target_include_directories(fuzz_seed_corpus PRIVATE ${HEXSIM_SOURCE_DIR})
  target_compile_definitions(fuzz_seed_corpus PRIVATE HEXSIM_SOURCE_DIR="${HEXSIM_SOURCE_DIR}")
  add_test(NAME fuzz_seed_corpus_current
    COMMAND ${CMAKE_COMMAND} -DGENERATOR=$<TARGET_FILE:fuzz_seed_corpus>
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/seed_corpus -DTREE=${CMAKE_CURRENT_SOURCE_DIR}/corpus
            -P ${CMAKE_CURRENT_SOURCE_DIR}/seed_corpus_check.cmake)
  set_tests_properties(fuzz_seed_corpus_current PROPERTIES LABELS unit)
endif()
