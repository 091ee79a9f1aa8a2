# Robustness: the bad-input corpus (tests/data/bad) run through the fcvio CLI.
fcvio_test(test_bad_inputs SOURCES test_bad_inputs.cpp bad_input_cases.cpp APP
  DEFINES FCVIO_BAD_INPUTS="${PROJECT_SOURCE_DIR}/tests/data/bad" TIMEOUT ${FCVIO_TIMEOUT_120})

# `fcvio bench --resume`, --shard / --merge and the simulated (hard-conditions) bench, the bench compiled in.
fcvio_test(test_bench_resume SOURCES test_bench_resume.cpp test_bench_shard.cpp ${FCVIO_APP_BENCH_SOURCES} LIBS ${FCVIO_APP_BENCH_LIBS}
  INCLUDES ${PROJECT_SOURCE_DIR}/apps ${PROJECT_SOURCE_DIR}/tests/runner APP TIMEOUT ${FCVIO_TIMEOUT_300})
