fcvio_test(test_e2e SOURCES test_e2e.cpp test_e2e_methods.cpp test_e2e_hard.cpp LIBS fcvio::runner fcvio::config
  TIMEOUT ${FCVIO_TIMEOUT_600})
