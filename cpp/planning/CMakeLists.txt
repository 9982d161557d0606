# SPDX-License-Identifier: Apache-2.0
# planning: online, per query — grid search, smoothing and the row-centered planner.
agronav_add_stage(planning
  SOURCES src/smoothing.cpp src/plan_result.cpp src/grid_leg.cpp
          src/route_graph.cpp src/edge_index.cpp src/clearance.cpp src/route_search.cpp src/planner.cpp
          src/planner_config.cpp
          src/through_route.cpp src/turns.cpp src/curves.cpp src/coverage.cpp
  STAGES core mapping
  DEPS yaml-cpp OpenCV OMPL)
