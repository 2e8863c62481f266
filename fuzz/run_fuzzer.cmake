# ctest's short run of one harness: a fresh corpus folder, the seed folders read,
# RENDEZVOUS_FUZZ_SECONDS of fuzzing; any finding (crash, leak, sanitizer report,
# timeout, property) fails the test. Called as
#   cmake -DFUZZER=... -DCORPUS=... -DSECONDS=... -DSEEDS="a|b" -P run_fuzzer.cmake
string(REPLACE "|" ";" SEEDS "${SEEDS}")
file(REMOVE_RECURSE ${CORPUS})
file(MAKE_DIRECTORY ${CORPUS})
get_filename_component(artifacts ${CORPUS} DIRECTORY)
execute_process(
  COMMAND ${FUZZER} -max_total_time=${SECONDS} -timeout=20 -rss_limit_mb=2048 -print_final_stats=1
          -artifact_prefix=${artifacts}/ ${CORPUS} ${SEEDS}
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${FUZZER}: a finding (exit ${rc}); the input is saved in ${artifacts}")
endif()
