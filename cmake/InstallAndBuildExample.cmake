# The installed package as a user's project sees it; run with cmake -P. Two steps:
#   cmake -DINSTALL_FROM=<build tree> -DPREFIX=<dir> -P InstallAndBuildExample.cmake
#     installs the (already built) tree into PREFIX, emptied first;
#   cmake -DEXAMPLE_DIR=<dir> -DPREFIX=<dir> -DBUILD_DIR=<dir> -DRUN=<program> [-DARGS="a b"]
#         [-DEXPECT=<regex>] [-DGENERATOR=<gen>] [-DCXX_COMPILER=<path>] -P InstallAndBuildExample.cmake
#     configures the example (its own project: find_package(fcvio) with
#     CMAKE_PREFIX_PATH=PREFIX), checks that it found fcvio in PREFIX, builds it
#     (nothing of fcvio is rebuilt), runs BUILD_DIR/RUN ARGS and checks its output
#     against EXPECT.
# tests/install/CMakeLists.txt registers both as CTest tests (fcvio_example_test).
cmake_minimum_required(VERSION 3.22)

function(fcvio_step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "${what} failed (${status}):\n${out}")
  endif()
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

if(NOT PREFIX)
  message(FATAL_ERROR "PREFIX is not set")
endif()

if(INSTALL_FROM)
  file(REMOVE_RECURSE ${PREFIX})
  fcvio_step("cmake --install ${INSTALL_FROM}" ${CMAKE_COMMAND} --install ${INSTALL_FROM} --prefix ${PREFIX})
  if(NOT EXISTS ${PREFIX}/lib/cmake/fcvio/fcvioConfig.cmake)
    message(FATAL_ERROR "no ${PREFIX}/lib/cmake/fcvio/fcvioConfig.cmake after the install")
  endif()
  message(STATUS "installed ${INSTALL_FROM} into ${PREFIX}")
  return()
endif()

foreach(var EXAMPLE_DIR BUILD_DIR RUN)
  if(NOT ${var})
    message(FATAL_ERROR "${var} is not set")
  endif()
endforeach()
file(REMOVE_RECURSE ${BUILD_DIR})
set(configure ${CMAKE_COMMAND} -S ${EXAMPLE_DIR} -B ${BUILD_DIR} -DCMAKE_PREFIX_PATH=${PREFIX}
  -DCMAKE_BUILD_TYPE=Release)
if(GENERATOR)
  list(APPEND configure -G ${GENERATOR})
endif()
if(CXX_COMPILER)
  list(APPEND configure -DCMAKE_CXX_COMPILER=${CXX_COMPILER})
endif()
fcvio_step("configuring ${EXAMPLE_DIR}" ${configure})
# The package must be the installed one, not a build tree found some other way.
file(STRINGS ${BUILD_DIR}/CMakeCache.txt fcvio_dir REGEX "^fcvio_DIR:")
file(REAL_PATH ${PREFIX} real_prefix)
string(REGEX REPLACE "^fcvio_DIR:[A-Z]+=" "" fcvio_dir "${fcvio_dir}")
file(REAL_PATH "${fcvio_dir}" fcvio_dir)
string(FIND "${fcvio_dir}" "${real_prefix}/" at)
if(NOT at EQUAL 0)
  message(FATAL_ERROR "the example found fcvio in '${fcvio_dir}', not under ${PREFIX}")
endif()
fcvio_step("building ${EXAMPLE_DIR}" ${CMAKE_COMMAND} --build ${BUILD_DIR})
separate_arguments(args UNIX_COMMAND "${ARGS}")
fcvio_step("running ${RUN}" ${BUILD_DIR}/${RUN} ${args})
message("${step_output}")
if(DEFINED EXPECT AND NOT step_output MATCHES "${EXPECT}")
  message(FATAL_ERROR "the output of ${RUN} does not match '${EXPECT}'")
endif()
