# A project of its own that uses an installed fcvio: only the estimator
# (fcvio::filter: Eigen, no OpenCV; C++20 comes with the target). Built
# against an install prefix:
#   cmake -S examples/core_only -B build-example -DCMAKE_PREFIX_PATH=<prefix> && cmake --build build-example
cmake_minimum_required(VERSION 3.22)
project(fcvio_core_only LANGUAGES CXX)

find_package(fcvio 0.1 REQUIRED COMPONENTS filter)
message(STATUS "fcvio ${fcvio_VERSION} from ${fcvio_DIR}")

add_executable(core_only main.cpp)
target_link_libraries(core_only PRIVATE fcvio::filter)
