include(GoogleTest)
# One folder per module; each registers its GoogleTest executable(s).
# FCVIO_TEST_MODULES restricts the set (developer convenience; default: all).
set(FCVIO_TEST_MODULES "geometry;imu;filter;sim;io;eval;runner;odometry;e2e;datasets;frontend;report;robustness;install"
  CACHE STRING "test folders to build")
# Per-test time limits, scaled for slow builds (make test-sanitize: 10).
set(FCVIO_TEST_TIMEOUT_SCALE 1 CACHE STRING "multiplier of every test's TIMEOUT")
foreach(seconds 120 300 600)
  math(EXPR FCVIO_TIMEOUT_${seconds} "${seconds} * ${FCVIO_TEST_TIMEOUT_SCALE}")
endforeach()
# fcvio_test(NAME SOURCES... LIBS... [INCLUDES dirs...] [DEFINES defs...]
#            [SHARED_DATA] [SOURCE_DIR] [APP] [TIMEOUT s] [DISCOVERY_TIMEOUT s]):
# a GoogleTest executable and its tests. SHARED_DATA: FCVIO_SHARED_DATA, the
# shared data next to the checkout (tests skip when it is absent). SOURCE_DIR:
# FCVIO_SOURCE_DIR, the checkout. APP: FCVIO_APP_PATH, the fcvio app, built first.
# A test whose module, package or app this configuration does not build
# (FCVIO_WITH_OPENCV=OFF, FCVIO_BUILD_APPS=OFF, ...) is left out, with a note.
function(fcvio_test name)
  cmake_parse_arguments(T "SHARED_DATA;SOURCE_DIR;APP" "TIMEOUT;DISCOVERY_TIMEOUT" "SOURCES;LIBS;INCLUDES;DEFINES"
    ${ARGN})
  set(needs ${T_LIBS})
  if(T_APP)
    list(APPEND needs fcvio)
  endif()
  foreach(target ${needs})
    if((target MATCHES "::|^opencv_|^fcvio$") AND NOT TARGET ${target})
      message(STATUS "${name}: not built (this configuration has no ${target})")
      return()
    endif()
  endforeach()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${T_INCLUDES})
  if(T_APP)
    target_compile_definitions(${name} PRIVATE FCVIO_APP_PATH="$<TARGET_FILE:fcvio>")
    add_dependencies(${name} fcvio)
  endif()
  if(T_SHARED_DATA)
    target_compile_definitions(${name} PRIVATE FCVIO_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
  endif()
  if(T_SOURCE_DIR)
    target_compile_definitions(${name} PRIVATE FCVIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
  target_compile_definitions(${name} PRIVATE ${T_DEFINES})
  fcvio_warnings(${name})
  set(discovery)
  if(T_TIMEOUT)
    list(APPEND discovery PROPERTIES TIMEOUT ${T_TIMEOUT})
  endif()
  if(T_DISCOVERY_TIMEOUT)
    list(APPEND discovery DISCOVERY_TIMEOUT ${T_DISCOVERY_TIMEOUT})
  endif()
  gtest_discover_tests(${name} ${discovery})
endfunction()

# The app's bench harness, compiled into test_bench and test_bench_resume.
set(FCVIO_APP_BENCH_SOURCES ${PROJECT_SOURCE_DIR}/apps/bench.cpp ${PROJECT_SOURCE_DIR}/apps/bench_tasks.cpp
  ${PROJECT_SOURCE_DIR}/apps/bench_resume.cpp ${PROJECT_SOURCE_DIR}/apps/bench_sim.cpp
  ${PROJECT_SOURCE_DIR}/apps/bench_shard.cpp
  ${PROJECT_SOURCE_DIR}/apps/run_dataset.cpp ${PROJECT_SOURCE_DIR}/apps/progress.cpp)
set(FCVIO_APP_BENCH_LIBS fcvio::runner fcvio::config fcvio::datasets fcvio::io fcvio::sim
  nlohmann_json::nlohmann_json CLI11::CLI11)

foreach(dir ${FCVIO_TEST_MODULES})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# The layout of every tracked C++ file (.clang-format; scripts/check-format.sh --fix applies it).
find_program(FCVIO_CLANG_FORMAT NAMES clang-format clang-format-14)
if(FCVIO_CLANG_FORMAT)
  add_test(NAME Format.EveryCppFileFollowsClangFormat COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-format.sh)
  set_tests_properties(Format.EveryCppFileFollowsClangFormat PROPERTIES ENVIRONMENT CLANG_FORMAT=${FCVIO_CLANG_FORMAT}
    TIMEOUT ${FCVIO_TIMEOUT_120})
else()
  message(STATUS "clang-format not found: the format test is not registered (scripts/install-deps.sh installs it)")
endif()
