cmake_minimum_required(VERSION 3.22)
project(fcvio VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# -O2 for release builds (CMake's default is -O3).
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")
set(CMAKE_CXX_FLAGS_DEBUG "-O0 -g -DEIGEN_INITIALIZE_MATRICES_BY_NAN")

include(CMakeDependentOption)
# What to build (README "Building and installing"). A top-level build builds
# everything (make test, CI); used through add_subdirectory, fcvio builds its
# libraries and the app but not its tests and benchmarks.
option(FCVIO_WITH_OPENCV "Build the modules that need OpenCV: frontend, datasets, runner (off: the estimator core)" ON)
cmake_dependent_option(FCVIO_BUILD_REPORT "Build the report module (cairo figures, HTML report)" ON
  "FCVIO_WITH_OPENCV" OFF)
cmake_dependent_option(FCVIO_BUILD_APPS "Build the fcvio command line" ON "FCVIO_WITH_OPENCV" OFF)
option(FCVIO_BUILD_TESTS "Build the test suite (GoogleTest)" ${PROJECT_IS_TOP_LEVEL})
cmake_dependent_option(FCVIO_BUILD_BENCH "Build the benchmarks (Google Benchmark)" ${PROJECT_IS_TOP_LEVEL}
  "FCVIO_WITH_OPENCV" OFF)

# Each package only for what uses it (the module table in src/fcvio/CMakeLists.txt).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)
if(FCVIO_WITH_OPENCV)
  find_package(OpenCV 4 REQUIRED COMPONENTS core imgcodecs imgproc features2d video calib3d)
  find_package(nlohmann_json 3 REQUIRED)
endif()
if(FCVIO_BUILD_REPORT)
  # cairo draws the report's figures (PNG and SVG from one drawing code, with text).
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
endif()
if(FCVIO_BUILD_APPS)
  find_package(CLI11 REQUIRED)
endif()
if(FCVIO_BUILD_TESTS)
  find_package(GTest REQUIRED)
  # Tests that compile the app's sources need CLI11 even without the app.
  find_package(CLI11 QUIET)
endif()
if(FCVIO_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

include(GNUInstallDirs)

# Warnings as errors on our own code only.
function(fcvio_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
    -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Wunused -Woverloaded-virtual
    -Wconversion-null -Wnull-dereference -Wdouble-promotion -Wformat=2 -Werror)
endfunction()

# fcvio_module(NAME SOURCES... PUBLIC deps... PRIVATE deps...): one static
# library per folder, alias fcvio::NAME. PUBLIC: the modules and packages its
# headers include (its users compile against them too); PRIVATE: those only its
# .cpp files include. Every module shares the include root src/.
function(fcvio_module name)
  cmake_parse_arguments(M "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(fcvio_${name} STATIC ${M_SOURCES})
  target_link_libraries(fcvio_${name} PUBLIC ${M_PUBLIC} PRIVATE ${M_PRIVATE})
  fcvio_warnings(fcvio_${name})
  fcvio_export(${name})
endfunction()

# fcvio_export(NAME): the alias fcvio::NAME, the include root (src/ here,
# include/ once installed), C++20 for its users (the headers need it) and a
# place in the installed package (cmake/FcvioInstall.cmake) for the target fcvio_NAME.
function(fcvio_export name)
  add_library(fcvio::${name} ALIAS fcvio_${name})
  get_target_property(type fcvio_${name} TYPE)
  set(scope PUBLIC)
  if(type STREQUAL "INTERFACE_LIBRARY")
    set(scope INTERFACE)
  endif()
  target_include_directories(fcvio_${name} ${scope} $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(fcvio_${name} ${scope} cxx_std_20)
  set_target_properties(fcvio_${name} PROPERTIES EXPORT_NAME ${name})
  set_property(GLOBAL APPEND PROPERTY FCVIO_EXPORTED_MODULES ${name})
endfunction()

# libFuzzer builds (clang; `make fuzz`): every target gets coverage
# instrumentation and AddressSanitizer + UndefinedBehaviorSanitizer.
option(FCVIO_FUZZ "Build the libFuzzer targets in fuzz/ (clang only)" OFF)
if(FCVIO_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
    -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

enable_testing()
add_subdirectory(src/fcvio)
if(FCVIO_BUILD_APPS)
  add_subdirectory(apps)
endif()
include(cmake/FcvioInstall.cmake)
if(FCVIO_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(FCVIO_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(FCVIO_FUZZ)
  add_subdirectory(fuzz)
endif()
