# Runs one libFuzzer target for a bounded, repeatable session; the driver of the
# fuzz_NAME tests (CMakeLists.txt here).
#   cmake -DFUZZER=exe -DRUNS=n -DWORK=dir -DSEEDS=dir -DREGRESSIONS=dir -P fuzz_run.cmake
# WORK is emptied first and takes the inputs the session finds (the tree's folders are
# only read). A crash leaves its input as WORK/crash-* and fails the test: keep it in
# REGRESSIONS with a name that says what it found, and fix the bug.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK}/corpus)
set(dirs ${WORK}/corpus ${SEEDS})
if(EXISTS ${REGRESSIONS})
  list(APPEND dirs ${REGRESSIONS})
endif()
execute_process(
  COMMAND ${FUZZER} -runs=${RUNS} -seed=1 -max_len=4096 -timeout=10 -rss_limit_mb=2048
          -print_final_stats=1 -artifact_prefix=${WORK}/ ${dirs}
  RESULT_VARIABLE code)
if(NOT code EQUAL 0)
  file(GLOB found ${WORK}/crash-* ${WORK}/leak-* ${WORK}/timeout-* ${WORK}/oom-*)
  message(FATAL_ERROR "fuzzer exited with ${code}; input: ${found}")
endif()
