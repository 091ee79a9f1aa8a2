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

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgcodecs imgproc features2d video calib3d)
# cairo draws the report's figures (PNG and SVG from one drawing code, with text).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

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
  add_library(fcvio::${name} ALIAS fcvio_${name})
  target_include_directories(fcvio_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(fcvio_${name} PUBLIC ${M_PUBLIC} PRIVATE ${M_PRIVATE})
  fcvio_warnings(fcvio_${name})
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
add_subdirectory(apps)
add_subdirectory(tests)
add_subdirectory(bench)
if(FCVIO_FUZZ)
  add_subdirectory(fuzz)
endif()
