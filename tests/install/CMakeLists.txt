# The installed package, as a user's project sees it. Install.Package installs
# this (already built) tree into a prefix in the build tree, the fixture
# fcvio_installed; each example test builds one examples/<name>/ project against
# that prefix, runs it and checks its output (cmake/InstallAndBuildExample.cmake).
# Nothing of fcvio is rebuilt, so the tests need the full build (make test).
set(FCVIO_INSTALL_TEST_PREFIX ${CMAKE_CURRENT_BINARY_DIR}/prefix)
set(FCVIO_INSTALL_TEST_SCRIPT ${PROJECT_SOURCE_DIR}/cmake/InstallAndBuildExample.cmake)
add_test(NAME Install.Package COMMAND ${CMAKE_COMMAND} -DINSTALL_FROM=${PROJECT_BINARY_DIR}
  -DPREFIX=${FCVIO_INSTALL_TEST_PREFIX} -P ${FCVIO_INSTALL_TEST_SCRIPT})
set_tests_properties(Install.Package PROPERTIES FIXTURES_SETUP fcvio_installed LABELS install
  TIMEOUT ${FCVIO_TIMEOUT_120})

# fcvio_example_test(NAME RUN program [ARGS "a b"] EXPECT regex): Install.Example.NAME
# builds examples/NAME against the installed package, runs RUN ARGS in its build
# directory and passes when the output matches EXPECT.
function(fcvio_example_test name)
  cmake_parse_arguments(E "" "RUN;ARGS;EXPECT" "" ${ARGN})
  add_test(NAME Install.Example.${name} COMMAND ${CMAKE_COMMAND} -DEXAMPLE_DIR=${PROJECT_SOURCE_DIR}/examples/${name}
    -DPREFIX=${FCVIO_INSTALL_TEST_PREFIX} -DBUILD_DIR=${CMAKE_CURRENT_BINARY_DIR}/example-${name} -DRUN=${E_RUN}
    "-DARGS=${E_ARGS}" "-DEXPECT=${E_EXPECT}" "-DGENERATOR=${CMAKE_GENERATOR}" -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    -P ${FCVIO_INSTALL_TEST_SCRIPT})
  set_tests_properties(Install.Example.${name} PROPERTIES FIXTURES_REQUIRED fcvio_installed LABELS install
    TIMEOUT ${FCVIO_TIMEOUT_300})
endfunction()

# The estimator alone (fcvio::filter): 30 frames at 10 m/s, a vision update in each
# once the window is full (frame 2 on), within 1 cm of the truth.
fcvio_example_test(core_only RUN core_only
  EXPECT "core_only: 29 vision updates in 30 frames, travelled (29\\.99|30\\.00)[0-9] m, position error 0\\.00[0-9]+ m")

# The streaming facade from a program of its own (fcvio::odometry, datasets,
# config): the EuRoC excerpt fed sample by sample and image by image, one TUM
# line per frame; skipped without the shared data.
set(FCVIO_EUROC_EXCERPT ${PROJECT_SOURCE_DIR}/../shared/data/euroc/V1_01_easy_excerpt)
if(EXISTS ${FCVIO_EUROC_EXCERPT}/mav0)
  fcvio_example_test(stream_euroc RUN stream_euroc ARGS "${FCVIO_EUROC_EXCERPT}"
    EXPECT "stream_euroc: [0-9]+ frames given, [1-9][0-9]+ estimated, 0 IMU samples dropped")
else()
  add_test(NAME Install.Example.stream_euroc
    COMMAND ${CMAKE_COMMAND} -E echo "skipped: no ${FCVIO_EUROC_EXCERPT} (the shared data is absent)")
  set_tests_properties(Install.Example.stream_euroc PROPERTIES SKIP_REGULAR_EXPRESSION "skipped:" LABELS install)
endif()
