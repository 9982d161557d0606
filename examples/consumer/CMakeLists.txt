# SPDX-License-Identifier: Apache-2.0
# A standalone project that uses an installed agronav:
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=<agronav install prefix>
cmake_minimum_required(VERSION 3.16)
project(agronav_consumer LANGUAGES CXX)

if(NOT TARGET agronav::agronav)  # in-tree builds (AGRONAV_BUILD_EXAMPLES) already have the target
  find_package(agronav 0.2 REQUIRED)
endif()

add_executable(agronav_consumer main.cpp)
# The robot library, and the evaluation library for the synthetic orchard of the default run.
target_link_libraries(agronav_consumer PRIVATE agronav::agronav agronav::eval)
