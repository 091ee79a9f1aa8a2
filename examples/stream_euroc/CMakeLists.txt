# A program of its own on an installed fcvio: an EuRoC ASL folder (or a
# recording of your own rig in that layout) streamed through fcvio::Odometry
# one sample and one image at a time, one TUM line per frame on stdout.
#   cmake -S examples/stream_euroc -B build-stream -DCMAKE_PREFIX_PATH=<prefix> && cmake --build build-stream
#   build-stream/stream_euroc path/to/V1_01_easy [config.yaml] > trajectory_tum.txt
cmake_minimum_required(VERSION 3.22)
project(fcvio_stream_euroc LANGUAGES CXX)

find_package(fcvio 0.1 REQUIRED COMPONENTS odometry datasets config)
find_package(OpenCV 4 REQUIRED COMPONENTS imgcodecs)
message(STATUS "fcvio ${fcvio_VERSION} from ${fcvio_DIR}")

add_executable(stream_euroc main.cpp)
target_link_libraries(stream_euroc PRIVATE fcvio::odometry fcvio::datasets fcvio::config opencv_imgcodecs)
