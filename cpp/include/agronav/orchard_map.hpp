// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "agronav/costmap.hpp"
#include "agronav/graph.hpp"
#include "agronav/grid.hpp"
#include "agronav/rows.hpp"
#include "agronav/trunks.hpp"

namespace agronav {

/// Every parameter of the offline stage.
struct MapConfig {
  TrunkDetectorConfig trunks;
  RowFitConfig rows;
  GridConfig grid;
  GraphConfig graph;
};

/// Figures of one map build.
struct BuildReport {
  std::size_t input_points = 0;
  std::size_t dropped_points = 0;   ///< NaN / infinite points dropped
  std::vector<std::pair<std::string, double>> stage_ms;  ///< wall time per stage [ms]
};

/// The offline product: occupancy, cost, trunks, rows, graph and the parameters used.
struct OrchardMap {
  MapConfig config;
  OccupancyGrid occupancy;
  CostMap cost;
  std::vector<Trunk> trunks;
  std::vector<TreeRow> rows;
  TopoGraph graph;
  BuildReport report;
};

/// Progress of a long build: the stage name and the fraction done in [0, 1].
using ProgressCallback = std::function<void(const std::string& stage, double fraction)>;

/// The whole offline stage from a cloud.
OrchardMap build_map(const PointCloud& cloud, const MapConfig& config = {},
                     const ProgressCallback& progress = {});

/// Writes the map directory (DESIGN.md) to a temporary sibling and renames it into place: a
/// failure leaves nothing half-written. Throws std::runtime_error on failure.
void save_map(const OrchardMap& map, const std::string& dir);
/// Reads a map directory written by save_map. Throws std::invalid_argument naming the bad file.
OrchardMap load_map(const std::string& dir);

/// Reads a MapConfig from YAML; unknown keys are errors naming the key. Missing keys keep defaults.
MapConfig load_map_config(const std::string& yaml_path);
/// Every parameter with its value, as YAML that load_map_config reads back.
std::string dump_map_config(const MapConfig& config);

}  // namespace agronav
