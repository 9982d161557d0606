# SPDX-License-Identifier: Apache-2.0
# agronav_add_stage(<stage> SOURCES ... [STAGES earlier stages ...] [DEPS private dependencies ...])
#
# One stage of the pipeline as an OBJECT library `agronav_<stage>_objects` whose public headers live in
# cpp/<stage>/include/agronav/<stage>/. A stage sees the headers of the stages it names in STAGES
# and nothing else, so `#include "agronav/planning/..."` from mapping fails to compile: the order
# core → mapping → planning is enforced by the target links. The objects are linked into
# libagronav (core, mapping, planning) or libagronav_eval.
function(agronav_add_stage stage)
  cmake_parse_arguments(ARG "" "" "SOURCES;STAGES;DEPS" ${ARGN})
  set(target agronav_${stage}_objects)
  add_library(${target} OBJECT ${ARG_SOURCES})
  target_compile_features(${target} PUBLIC cxx_std_17)
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
  target_link_libraries(${target} PUBLIC Eigen3::Eigen)
  foreach(earlier IN LISTS ARG_STAGES)
    target_link_libraries(${target} PUBLIC agronav_${earlier}_objects)
  endforeach()
  foreach(dep IN LISTS ARG_DEPS)
    if(dep STREQUAL "PCL")
      # PCL's include directories stay private to the stage, never reaching a consumer.
      target_include_directories(${target} SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
      target_compile_definitions(${target} PRIVATE ${PCL_DEFINITIONS})
    elseif(dep STREQUAL "OMPL")
      # OMPL (Reeds–Shepp curves) stays private too; its headers bring Boost's.
      target_include_directories(${target} SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
    elseif(dep STREQUAL "OpenCV")
      target_include_directories(${target} SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
    else()
      target_link_libraries(${target} PRIVATE ${dep})
    endif()
  endforeach()
  agronav_target_warnings(${target})
  install(DIRECTORY include/agronav/${stage}
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/agronav COMPONENT dev)
endfunction()
