# SPDX-License-Identifier: Apache-2.0
# mapping: offline, once per orchard — ground, trunks, rows, cost map, graph, the map directory.
agronav_add_stage(mapping
  SOURCES src/ground.cpp src/trunks.cpp src/rows.cpp src/graph.cpp src/graph_io.cpp src/route_server_graph.cpp
          src/inputs.cpp src/geo.cpp src/tmap.cpp src/costmap.cpp src/cost_layers.cpp src/connectors.cpp src/orchard_map.cpp src/map_config.cpp src/render.cpp src/cloud_stats.cpp src/map_report.cpp
  STAGES core
  DEPS PCL OpenCV yaml-cpp nlohmann_json::nlohmann_json)
