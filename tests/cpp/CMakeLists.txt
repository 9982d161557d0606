# SPDX-License-Identifier: Apache-2.0
# GoogleTest suites, one folder per stage. Tests build their scenes with the simulator, so every
# suite links agronav::eval as well as the robot library.
find_package(GTest REQUIRED)
include(GoogleTest)

# Real third-party data (../shared/data beside the project); AGRONAV_DATA overrides at run time.
set(AGRONAV_TEST_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Directory of the shared real data")

function(agronav_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE agronav::agronav agronav::eval GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE AGRONAV_TEST_DATA_DIR="${AGRONAV_TEST_DATA_DIR}")
  agronav_target_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

# core
agronav_add_test(test_io core/test_io.cpp)
agronav_add_test(test_geometry core/test_geometry.cpp)
agronav_add_test(test_csv core/test_csv.cpp)
# mapping
agronav_add_test(test_trunks mapping/test_trunks.cpp)
agronav_add_test(test_cloud_stats mapping/test_cloud_stats.cpp)
agronav_add_test(test_rows mapping/test_rows.cpp)
agronav_add_test(test_graph mapping/test_graph.cpp)
agronav_add_test(test_inputs mapping/test_inputs.cpp)
agronav_add_test(test_geo mapping/test_geo.cpp)
agronav_add_test(test_tmap mapping/test_tmap.cpp)
agronav_add_test(test_costmap mapping/test_costmap.cpp)
agronav_add_test(test_orchard_map mapping/test_orchard_map.cpp)
agronav_add_test(test_map_config mapping/test_map_config.cpp)
agronav_add_test(test_render mapping/test_render.cpp)
# planning
agronav_add_test(test_grid_search core/test_grid_search.cpp)
agronav_add_test(test_planner planning/test_planner.cpp)
agronav_add_test(test_planner_parts planning/test_planner_parts.cpp)
agronav_add_test(test_query_allocations planning/test_query_allocations.cpp)
agronav_add_test(test_planner_queries planning/test_planner_queries.cpp)
agronav_add_test(test_curves planning/test_curves.cpp)
agronav_add_test(test_coverage planning/test_coverage.cpp)
# eval
agronav_add_test(test_synthetic eval/test_synthetic.cpp)
agronav_add_test(test_metrics eval/test_metrics.cpp)
agronav_add_test(test_ransac eval/test_ransac.cpp)
agronav_add_test(test_baselines eval/test_baselines.cpp)
# The graph tests inspect the GeoJSON they write.
target_link_libraries(test_graph PRIVATE nlohmann_json::nlohmann_json)
target_link_libraries(test_geo PRIVATE nlohmann_json::nlohmann_json)
target_link_libraries(test_tmap PRIVATE yaml-cpp)
# The curve tests compare with OMPL's own state spaces.
target_include_directories(test_curves SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(test_curves PRIVATE ${OMPL_LIBRARIES})
