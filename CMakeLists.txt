# transmomo: motion retargeting service (TransMoMo, CVPR 2020) in C++ with LibTorch and gRPC.
# Build:  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release && cmake --build build -j2
# Every executable lands in build/bin/.
cmake_minimum_required(VERSION 3.25)
project(transmomo VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(TRANSMOMO_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TRANSMOMO_BUILD_BENCH "Build the Google Benchmark binary" ON)
option(TRANSMOMO_FUZZ "Build the libFuzzer targets of fuzz/ (clang; scripts/ci/fuzz.sh)" OFF)

# Warnings for our own targets only (third-party headers are system includes).
set(TRANSMOMO_WARNINGS -Wall -Wextra -Wno-unused-parameter)

find_package(Threads REQUIRED)
find_package(absl CONFIG REQUIRED)
find_package(spdlog CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(Torch REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(prometheus-cpp CONFIG REQUIRED)  # the server's /metrics (server/metrics/metrics.h)

add_subdirectory(common)
# The serving network (model/), and beside it what trains and judges it.
add_subdirectory(model)
add_subdirectory(mocap)
add_subdirectory(training)
add_subdirectory(evaluation)
add_subdirectory(tools)
# The service: label-map rendering (no LibTorch), the gRPC API, the server and the client CLI.
add_subdirectory(render)
add_subdirectory(formats)
add_subdirectory(pose)
add_subdirectory(proto)
add_subdirectory(server)
add_subdirectory(client)
add_subdirectory(examples)
if(TRANSMOMO_BUILD_BENCH)
  find_package(benchmark CONFIG REQUIRED)
  add_subdirectory(bench)
endif()
if(TRANSMOMO_BUILD_TESTS)
  enable_testing()
  find_package(GTest CONFIG REQUIRED)
  add_subdirectory(tests)
  add_subdirectory(client/python)  # the Python client's test (python3-grpcio; skipped without)
endif()
if(TRANSMOMO_FUZZ)
  add_subdirectory(fuzz)
endif()
