# SPDX-License-Identifier: Apache-2.0
find_package(GTest REQUIRED)
include(GoogleTest)

# Real third-party data (../shared/data beside the project); AGRONAV_DATA overrides at run time.
set(AGRONAV_TEST_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Directory of the shared real data")

function(agronav_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE agronav::agronav GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE AGRONAV_TEST_DATA_DIR="${AGRONAV_TEST_DATA_DIR}")
  agronav_target_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

agronav_add_test(test_io test_io.cpp)
agronav_add_test(test_geometry test_geometry.cpp)
agronav_add_test(test_synthetic test_synthetic.cpp)
agronav_add_test(test_trunks test_trunks.cpp)
agronav_add_test(test_cloud_stats test_cloud_stats.cpp)
agronav_add_test(test_rows test_rows.cpp)
agronav_add_test(test_graph test_graph.cpp)
agronav_add_test(test_inputs test_inputs.cpp)
agronav_add_test(test_costmap test_costmap.cpp)
agronav_add_test(test_orchard_map test_orchard_map.cpp)
agronav_add_test(test_planner test_planner.cpp)
agronav_add_test(test_grid_search test_grid_search.cpp)
agronav_add_test(test_metrics test_metrics.cpp)
agronav_add_test(test_ransac test_ransac.cpp)
# The graph tests inspect the GeoJSON they write.
target_link_libraries(test_graph PRIVATE nlohmann_json::nlohmann_json)
