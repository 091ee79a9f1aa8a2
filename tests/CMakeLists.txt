include(GoogleTest)
# One folder per module; each registers its GoogleTest executable(s).
# FCVIO_TEST_MODULES restricts the set (developer convenience; default: all).
set(FCVIO_TEST_MODULES "geometry;imu;filter;sim;io;eval;runner;e2e;datasets;frontend;report;robustness" CACHE STRING "test folders to build")
foreach(dir ${FCVIO_TEST_MODULES})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
