# SPDX-License-Identifier: Apache-2.0
cmake_minimum_required(VERSION 3.16)
# PCL's CMake config needs the C language enabled as well as C++.
project(agronav VERSION 0.2.0 LANGUAGES C CXX)

option(AGRONAV_BUILD_PYTHON "Build the agronav._core Python module (pybind11)" OFF)
option(AGRONAV_BUILD_CLI "Build the agronav_plan command-line tool" ON)
option(AGRONAV_BUILD_EXAMPLES "Build examples/ in-tree against the library target" OFF)
option(AGRONAV_BUILD_BENCHMARKS "Build the C++ benchmarks of benchmarks/cpp" OFF)
option(AGRONAV_WERROR "Treat compiler warnings as errors (CI)" OFF)
option(BUILD_SHARED_LIBS "Build libagronav as a shared library" ON)
option(AGRONAV_SANITIZE "Instrument every target with AddressSanitizer and UBSan" OFF)
option(AGRONAV_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; implies AGRONAV_SANITIZE)"
       OFF)
include(CTest)  # defines BUILD_TESTING (ON by default)

# Default to Release only when nothing was asked for; never override a choice.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(AGRONAV_SANITIZE OR AGRONAV_FUZZ)
  # Every object, so that a report points into agronav's own code too; UBSan stops at the first
  # finding instead of printing and going on.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(AGRONAV_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)  # coverage feedback for libFuzzer
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(AgronavWarnings)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# --- dependencies (Debian 12 packages) --------------------------------------------------------
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
set(AGRONAV_PCL_COMPONENTS common io kdtree search filters segmentation sample_consensus)
find_package(PCL 1.10 REQUIRED COMPONENTS ${AGRONAV_PCL_COMPONENTS})
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(PNG REQUIRED)  # map images are decoded by libpng itself (cpp/core/src/image_read.cpp)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(ompl 1.5 REQUIRED)  # Reeds–Shepp curves of coverage turns (libompl-dev)
find_package(Threads REQUIRED)

# --- the stages and the two libraries ----------------------------------------------------------
include(AgronavStage)
add_subdirectory(cpp/core)
add_subdirectory(cpp/mapping)
add_subdirectory(cpp/planning)
add_subdirectory(cpp/eval)

# agronav::agronav, what robot software links: core, mapping and planning in one library.
add_library(agronav
  $<TARGET_OBJECTS:agronav_core_objects> $<TARGET_OBJECTS:agronav_mapping_objects> $<TARGET_OBJECTS:agronav_planning_objects>)
add_library(agronav::agronav ALIAS agronav)
# agronav::eval: the simulator, the metrics and the baselines, on top of agronav::agronav.
add_library(agronav_eval $<TARGET_OBJECTS:agronav_eval_objects>)
add_library(agronav::eval ALIAS agronav_eval)
set(AGRONAV_STAGES core mapping planning)
foreach(lib agronav agronav_eval)
  set_target_properties(${lib} PROPERTIES
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  target_compile_features(${lib} PUBLIC cxx_std_17)
endforeach()
set_target_properties(agronav PROPERTIES EXPORT_NAME agronav)
set_target_properties(agronav_eval PROPERTIES EXPORT_NAME eval)
foreach(stage IN LISTS AGRONAV_STAGES)
  target_include_directories(agronav PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/cpp/${stage}/include>)
endforeach()
target_include_directories(agronav PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(agronav
  PUBLIC Eigen3::Eigen
  PRIVATE ${PCL_LIBRARIES} ${OpenCV_LIBS} PNG::PNG ${OMPL_LIBRARIES} yaml-cpp nlohmann_json::nlohmann_json Threads::Threads)
target_include_directories(agronav_eval PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/cpp/eval/include>)
target_link_libraries(agronav_eval PUBLIC agronav)

# --- the CLI ----------------------------------------------------------------------------------
if(AGRONAV_BUILD_CLI)
  find_package(CLI11 REQUIRED)
  add_executable(agronav_plan
    cpp/apps/agronav_plan.cpp
    cpp/apps/cmd_info.cpp
    cpp/apps/cmd_demo.cpp
    cpp/apps/cmd_simulate.cpp
    cpp/apps/cmd_map.cpp
    cpp/apps/cmd_plan.cpp
  )
  target_link_libraries(agronav_plan
    PRIVATE agronav::agronav agronav::eval CLI11::CLI11 nlohmann_json::nlohmann_json)
  target_compile_definitions(agronav_plan PRIVATE AGRONAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(agronav_plan PROPERTIES
    INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
  agronav_target_warnings(agronav_plan)
endif()

# --- the Python module ------------------------------------------------------------------------
if(AGRONAV_BUILD_PYTHON)
  find_package(Python 3.8 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 3.0 CONFIG REQUIRED)  # typed **kwargs (py::KWArgs)
  pybind11_add_module(_core
    bindings/module.cpp
    bindings/core/io.cpp
    bindings/mapping/perception.cpp
    bindings/mapping/rows_graph.cpp
    bindings/mapping/map.cpp
    bindings/mapping/render.cpp
    bindings/planning/planner.cpp
    bindings/eval/eval.cpp
  )
  target_link_libraries(_core PRIVATE agronav::agronav agronav::eval)
  target_include_directories(_core PRIVATE ${PROJECT_SOURCE_DIR}/bindings)
  target_compile_definitions(_core PRIVATE AGRONAV_VERSION="${PROJECT_VERSION}")
  agronav_target_warnings(_core)
  install(TARGETS _core LIBRARY DESTINATION agronav COMPONENT python)
endif()

# --- tests and examples -----------------------------------------------------------------------
if(BUILD_TESTING)
  add_subdirectory(tests/cpp)
endif()
if(AGRONAV_BUILD_EXAMPLES)
  add_subdirectory(examples/consumer)
endif()
if(AGRONAV_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(AGRONAV_BUILD_BENCHMARKS)
  find_package(Boost REQUIRED)  # Boost.Geometry, headers only (PCL depends on Boost)
  add_executable(agronav_bench_geometry benchmarks/cpp/geometry_libraries.cpp)
  target_link_libraries(agronav_bench_geometry PRIVATE agronav::agronav agronav::eval Boost::boost)
  agronav_target_warnings(agronav_bench_geometry)
  add_executable(agronav_bench_query benchmarks/cpp/query_stages.cpp)
  target_link_libraries(agronav_bench_query PRIVATE agronav::agronav agronav::eval)
  agronav_target_warnings(agronav_bench_query)
endif()

# --- install and export (not part of the wheel: the wheel installs only COMPONENT python) ----
install(TARGETS agronav agronav_eval EXPORT agronavTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
if(AGRONAV_BUILD_CLI)
  install(TARGETS agronav_plan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
  install(FILES examples/data/lfuji_frame_0000.pcd examples/data/LICENSE.lfuji
          DESTINATION ${CMAKE_INSTALL_DATADIR}/agronav/samples COMPONENT runtime)
endif()
set(AGRONAV_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/agronav)
install(EXPORT agronavTargets NAMESPACE agronav:: DESTINATION ${AGRONAV_CMAKE_DIR} COMPONENT dev)
configure_package_config_file(cmake/agronavConfig.cmake.in
  ${PROJECT_BINARY_DIR}/agronavConfig.cmake INSTALL_DESTINATION ${AGRONAV_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/agronavConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/agronavConfig.cmake ${PROJECT_BINARY_DIR}/agronavConfigVersion.cmake
  DESTINATION ${AGRONAV_CMAKE_DIR} COMPONENT dev)
