// SPDX-License-Identifier: Apache-2.0
// STRANDS / LCAS `.tmap` topological maps: read, write, and to and from agronav's graph.
#include "agronav/mapping/tmap.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "agronav/core/io.hpp"
#include "agronav/core/util.hpp"
#include "open_input.hpp"

namespace agronav {
namespace {

using detail::format_double;

/// The yaw [rad] of a quaternion about z (roll and pitch ignored).
double yaw_of(const YAML::Node& q) {
  if (!q || !q.IsMap()) return 0.0;
  const double x = q["x"].as<double>(0.0), y = q["y"].as<double>(0.0);
  const double z = q["z"].as<double>(0.0), w = q["w"].as<double>(1.0);
  return std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
}

/// The list of `{meta, node}` entries: the document itself, or its `nodes` key (tmap2).
YAML::Node entries_of(const YAML::Node& doc, const std::string& path) {
  if (doc.IsSequence()) return doc;
  if (doc.IsMap() && doc["nodes"] && doc["nodes"].IsSequence()) return doc["nodes"];
  throw std::invalid_argument(path + ": not a topological map (a YAML list of {meta, node} "
                              "entries, or a map with a `nodes` list)");
}

/// A node's entries as the file gives them, before edges are resolved.
struct RawEdge {
  int from;
  std::string to, edge_id, action;
};

TopologicalMap parse_tmap(const std::string& path) {
  std::ifstream f = detail::open_input(path, ".tmap");
  YAML::Node doc;
  try {
    doc = YAML::Load(f);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(path + ": not valid YAML (" + detail::one_line(e.what()) + ")");
  }
  const YAML::Node entries = entries_of(doc, path);
  TopologicalMap map;
  if (doc.IsMap() && doc["name"] && doc["name"].IsScalar()) map.name = doc["name"].Scalar();
  std::map<std::string, int> index;
  std::vector<RawEdge> raw;
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const YAML::Node node = entries[k]["node"] ? entries[k]["node"] : entries[k];
    std::string where = path + ": entry " + std::to_string(k);
    try {
      if (!node.IsMap() || !node["name"] || !node["name"].IsScalar()) {
        throw std::invalid_argument(where + ": no node name");
      }
      TopologicalMap::Node n;
      n.name = node["name"].Scalar();
      where = path + ": node '" + n.name + "'";
      const YAML::Node pos = node["pose"] ? node["pose"]["position"] : YAML::Node();
      if (!pos || !pos["x"] || !pos["y"]) {
        throw std::invalid_argument(where + ": no pose.position x and y");
      }
      n.position_m = {pos["x"].as<double>(), pos["y"].as<double>()};
      if (!n.position_m.allFinite() || n.position_m.cwiseAbs().maxCoeff() > 1e9) {
        throw std::invalid_argument(where + ": the position is not finite or beyond 1e9 m");
      }
      n.yaw_rad = yaw_of(node["pose"]["orientation"]);
      if (!index.emplace(n.name, static_cast<int>(map.nodes.size())).second) {
        throw std::invalid_argument(where + ": a second node of that name");
      }
      const YAML::Node meta = entries[k].IsMap() ? entries[k]["meta"] : YAML::Node();
      const bool has_meta = meta && meta.IsMap();
      for (const YAML::Node& named : {node["pointset"], has_meta ? meta["pointset"] : YAML::Node(),
                                      has_meta ? meta["map"] : YAML::Node()}) {
        if (map.name.empty() && named && named.IsScalar()) map.name = named.Scalar();
      }
      const int from = static_cast<int>(map.nodes.size());
      map.nodes.push_back(std::move(n));
      const YAML::Node edges = node["edges"];
      if (edges && !edges.IsNull() && !edges.IsSequence()) {
        throw std::invalid_argument(where + ": `edges` is not a list");
      }
      if (edges && edges.IsSequence()) {
        for (const auto& e : edges) {
          if (!e["node"] || !e["node"].IsScalar()) {
            throw std::invalid_argument(where + ": an edge without its target `node`");
          }
          raw.push_back({from, e["node"].Scalar(), e["edge_id"].as<std::string>(""),
                         e["action"].as<std::string>("move_base")});
        }
      }
    } catch (const YAML::Exception& e) {
      throw std::invalid_argument(where + ": malformed (" + detail::one_line(e.what()) + ")");
    }
    if (map.nodes.size() > input_limits().max_graph_nodes) {
      throw std::invalid_argument(path + ": over " +
                                  std::to_string(input_limits().max_graph_nodes) +
                                  " nodes (InputLimits::max_graph_nodes)");
    }
  }
  if (map.nodes.empty()) throw std::invalid_argument(path + ": the topological map has no nodes");
  // A map that names itself nowhere (no `name`, no pointset) takes its file's name.
  if (map.name.empty()) map.name = std::filesystem::path(path).stem().string();
  if (map.name.empty()) map.name = "tmap";
  for (const RawEdge& e : raw) {
    const auto to = index.find(e.to);
    if (to == index.end()) {
      throw std::invalid_argument(path + ": node '" + map.nodes[e.from].name + "': edge '" +
                                  e.edge_id + "' leads to node '" + e.to +
                                  "', which the map does not hold");
    }
    map.edges.push_back({e.from, to->second, e.edge_id, e.action});
  }
  return map;
}

void check_map(const TopologicalMap& map, const std::string& what) {
  if (map.name.empty()) throw std::invalid_argument(what + ": the topological map has no name");
  if (map.nodes.empty()) throw std::invalid_argument(what + ": the topological map has no nodes");
  std::set<std::string> names;
  for (const auto& n : map.nodes) {
    if (n.name.empty() || !names.insert(n.name).second) {
      throw std::invalid_argument(what + ": node name '" + n.name + "' is empty or not unique");
    }
  }
  const int n = static_cast<int>(map.nodes.size());
  for (const auto& e : map.edges) {
    if (e.from < 0 || e.to < 0 || e.from >= n || e.to >= n) {
      throw std::invalid_argument(what + ": edge '" + e.edge_id + "' names a missing node");
    }
  }
}

void emit_double(YAML::Emitter& out, const char* key, double v) {
  out << YAML::Key << key << YAML::Value << format_double(v);
}

}  // namespace

TopologicalMap read_tmap(const std::string& path) {
  return detail::guard_file(".tmap", path, [&] { return parse_tmap(path); });
}

void write_tmap(const std::string& path, const TopologicalMap& map,
                const TmapWriteConfig& config) {
  check_map(map, path);
  std::vector<std::vector<const TopologicalMap::Edge*>> out_edges(map.nodes.size());
  for (const auto& e : map.edges) out_edges[e.from].push_back(&e);
  // The octagon footprint of the polytunnel files' nodes [m].
  const double a = 0.689999997616, b = 0.287000000477;
  const double verts[8][2] = {{a, b},   {b, a},   {-b, a}, {-a, b},
                              {-a, -b}, {-b, -a}, {b, -a}, {a, -b}};
  YAML::Emitter out;
  out << YAML::BeginSeq;
  for (std::size_t i = 0; i < map.nodes.size(); ++i) {
    const auto& n = map.nodes[i];
    out << YAML::BeginMap;
    out << YAML::Key << "meta" << YAML::Value << YAML::BeginMap << YAML::Key << "map"
        << YAML::Value << map.name << YAML::Key << "node" << YAML::Value << n.name << YAML::Key
        << "pointset" << YAML::Value << map.name << YAML::EndMap;
    out << YAML::Key << "node" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "edges" << YAML::Value;
    if (out_edges[i].empty()) out << YAML::Flow;
    out << YAML::BeginSeq;
    for (const auto* e : out_edges[i]) {
      const std::string id =
          e->edge_id.empty() ? n.name + "_" + map.nodes[e->to].name : e->edge_id;
      out << YAML::BeginMap << YAML::Key << "action" << YAML::Value << e->action << YAML::Key
          << "edge_id" << YAML::Value << id;
      emit_double(out, "inflation_radius", 0.0);
      out << YAML::Key << "map_2d" << YAML::Value << map.name << YAML::Key << "node"
          << YAML::Value << map.nodes[e->to].name << YAML::Key << "recovery_behaviours_config"
          << YAML::Value << YAML::SingleQuoted << "";
      emit_double(out, "top_vel", config.top_vel);
      out << YAML::EndMap;
    }
    out << YAML::EndSeq;
    out << YAML::Key << "localise_by_topic" << YAML::Value << YAML::SingleQuoted << "";
    out << YAML::Key << "map" << YAML::Value << map.name << YAML::Key << "name" << YAML::Value
        << n.name << YAML::Key << "pointset" << YAML::Value << map.name;
    out << YAML::Key << "pose" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "orientation" << YAML::Value << YAML::BeginMap;
    emit_double(out, "w", std::cos(0.5 * n.yaw_rad));
    emit_double(out, "x", 0.0);
    emit_double(out, "y", 0.0);
    emit_double(out, "z", std::sin(0.5 * n.yaw_rad));
    out << YAML::EndMap << YAML::Key << "position" << YAML::Value << YAML::BeginMap;
    emit_double(out, "x", n.position_m.x());
    emit_double(out, "y", n.position_m.y());
    emit_double(out, "z", 0.0);
    out << YAML::EndMap << YAML::EndMap;
    out << YAML::Key << "verts" << YAML::Value << YAML::BeginSeq;
    for (const auto& v : verts) {
      out << YAML::BeginMap;
      emit_double(out, "x", v[0]);
      emit_double(out, "y", v[1]);
      out << YAML::EndMap;
    }
    out << YAML::EndSeq;
    emit_double(out, "xy_goal_tolerance", config.xy_goal_tolerance);
    emit_double(out, "yaw_goal_tolerance", config.yaw_goal_tolerance);
    out << YAML::EndMap << YAML::EndMap;
  }
  out << YAML::EndSeq;
  if (!out.good()) throw std::logic_error(path + ": " + out.GetLastError());
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw std::runtime_error(path + ": cannot open for writing the .tmap");
  f << out.c_str() << '\n';
  f.close();
  if (!f) throw std::runtime_error(path + ": writing the .tmap failed");
}

TopoGraph tmap_to_graph(const TopologicalMap& map) {
  check_map(map, "tmap_to_graph");
  TopoGraph g;
  for (const auto& n : map.nodes) g.nodes.push_back(n.position_m);
  g.node_corridor.assign(g.nodes.size(), -1);
  std::set<std::pair<int, int>> seen;
  for (const auto& e : map.edges) {
    if (e.from == e.to) continue;
    const auto key = std::minmax(e.from, e.to);
    if (!seen.insert({key.first, key.second}).second) continue;
    TopoGraph::Edge edge;
    edge.a = e.from;
    edge.b = e.to;
    edge.length_m = (g.nodes[e.to] - g.nodes[e.from]).norm();
    edge.lateral = true;
    g.edges.push_back(edge);
  }
  return g;
}

TopologicalMap graph_to_tmap(const TopoGraph& graph, const std::string& name,
                             const std::string& action) {
  if (name.empty()) throw std::invalid_argument("graph_to_tmap: the map name is empty");
  if (graph.nodes.empty()) throw std::invalid_argument("graph_to_tmap: the graph has no nodes");
  const int n = static_cast<int>(graph.nodes.size());
  TopologicalMap map;
  map.name = name;
  std::vector<int> first_neighbour(n, -1);
  for (const auto& e : graph.edges) {
    if (e.a < 0 || e.b < 0 || e.a >= n || e.b >= n) {
      throw std::invalid_argument("graph_to_tmap: an edge names a node the graph does not hold");
    }
    if (first_neighbour[e.a] < 0) first_neighbour[e.a] = e.b;
    if (first_neighbour[e.b] < 0) first_neighbour[e.b] = e.a;
  }
  for (int i = 0; i < n; ++i) {
    TopologicalMap::Node node;
    node.name = "WayPoint" + std::to_string(i + 1);
    node.position_m = graph.nodes[i];
    if (first_neighbour[i] >= 0) {
      const Eigen::Vector2d d = graph.nodes[first_neighbour[i]] - graph.nodes[i];
      node.yaw_rad = std::atan2(d.y(), d.x());
    }
    map.nodes.push_back(node);
  }
  for (const auto& e : graph.edges) {
    for (const auto& [s, t] : {std::pair{e.a, e.b}, std::pair{e.b, e.a}}) {
      map.edges.push_back({s, t, map.nodes[s].name + "_" + map.nodes[t].name, action});
    }
  }
  return map;
}

}  // namespace agronav
