# Robustness: the bad-input corpus (tests/data/bad) run through the fcvio CLI.
add_executable(test_bad_inputs test_bad_inputs.cpp bad_input_cases.cpp)
target_link_libraries(test_bad_inputs PRIVATE GTest::gtest_main)
target_compile_definitions(test_bad_inputs PRIVATE FCVIO_APP_PATH="$<TARGET_FILE:fcvio>"
  FCVIO_BAD_INPUTS="${PROJECT_SOURCE_DIR}/tests/data/bad")
add_dependencies(test_bad_inputs fcvio)
fcvio_warnings(test_bad_inputs)
gtest_discover_tests(test_bad_inputs PROPERTIES TIMEOUT 120)
