include(GoogleTest)
# One folder per module; each registers its GoogleTest executable(s).
# FCVIO_TEST_MODULES restricts the set (developer convenience; default: all).
set(FCVIO_TEST_MODULES "geometry;imu;filter;sim;io;eval;runner;e2e;datasets;frontend;report;robustness" CACHE STRING "test folders to build")
# Per-test time limits, scaled for slow builds (make test-sanitize: 10).
set(FCVIO_TEST_TIMEOUT_SCALE 1 CACHE STRING "multiplier of every test's TIMEOUT")
foreach(seconds 120 300 600)
  math(EXPR FCVIO_TIMEOUT_${seconds} "${seconds} * ${FCVIO_TEST_TIMEOUT_SCALE}")
endforeach()
foreach(dir ${FCVIO_TEST_MODULES})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
