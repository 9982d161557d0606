// SPDX-License-Identifier: Apache-2.0
// GeoJSON files of the graph (Nav2 Route Server format) and of the tree rows.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "agronav/mapping/graph.hpp"
#include "agronav/core/io.hpp"
#include "agronav/core/util.hpp"

namespace agronav {
namespace {

using ojson = nlohmann::ordered_json;
using json = nlohmann::json;

void write_text(const std::string& path, const std::string& text, const char* what) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw std::runtime_error(path + ": cannot open for writing the " + what);
  f << text << '\n';
  f.close();
  if (!f) throw std::runtime_error(path + ": writing the " + what + " failed");
}

json read_json(const std::string& path, const char* what) {
  std::ifstream f(path, std::ios::binary);
  if (!f)
    throw std::invalid_argument(path + ": cannot open the " + what + " (missing or unreadable)");
  try {
    return json::parse(f);
  } catch (const json::exception& e) {
    throw std::invalid_argument(path + ": the " + what + " is not valid JSON (" + e.what() + ")");
  }
}

ojson xy(const Eigen::Vector2d& p) { return ojson::array({p.x(), p.y()}); }

/// Coordinates in the file's frame: map-frame metres, or WGS84 longitude/latitude.
struct Coordinates {
  const GeoJsonFrame& frame;
  ojson operator()(const Eigen::Vector2d& p) const {
    return frame.wgs84 ? xy(local_to_lonlat(p, *frame.origin)) : xy(p);
  }
};

Coordinates coordinates_of(const GeoJsonFrame& frame, const std::string& path) {
  if (frame.wgs84 && !frame.origin) {
    throw std::invalid_argument(path + ": WGS84 coordinates need the map's geo origin");
  }
  if (frame.origin) validate_geo_origin(*frame.origin, path + ": the geo origin");
  return {frame};
}

/// The top-level members that say which frame the file is in: `crs` (none in WGS84, RFC 7946)
/// and the agronav member's frame, units and origin.
void add_frame_members(const GeoJsonFrame& frame, ojson* doc, ojson* agronav) {
  if (!frame.wgs84) {
    (*doc)["crs"] = {{"type", "name"},
                     {"properties", {{"name", map_frame_crs_name(frame.origin)}}}};
  }
  (*agronav)["frame"] = "map";
  (*agronav)["units"] = frame.wgs84 ? "deg" : "m";
  if (frame.origin) {
    (*agronav)["geo_origin"] = {{"lon_deg", frame.origin->lon_deg},
                                {"lat_deg", frame.origin->lat_deg},
                                {"projection", geo_proj_string(*frame.origin)}};
  }
}

Eigen::Vector2d to_point(const json& c, const std::string& where) {
  if (!c.is_array() || c.size() < 2 || !c[0].is_number() || !c[1].is_number()) {
    throw std::invalid_argument(where + ": a coordinate must be an array of at least two numbers");
  }
  const Eigen::Vector2d p(c[0].get<double>(), c[1].get<double>());
  if (!p.allFinite() || p.cwiseAbs().maxCoeff() > 1e9) {
    throw std::invalid_argument(where + ": a coordinate is not finite or beyond 1e9 m");
  }
  return p;
}

const json& features_of(const json& doc, const std::string& path) {
  if (!doc.is_object() || !doc.contains("features") || !doc["features"].is_array()) {
    throw std::invalid_argument(path + ": not a GeoJSON FeatureCollection (no \"features\" array)");
  }
  return doc["features"];
}

TopoGraph read_route_graph(const std::string& path);
std::vector<TreeRow> read_rows(const std::string& path);

}  // namespace

namespace {

/// A metadata value of the Route Server graph: not written when 0, refused when negative.
bool metadata_value(double v, const char* name, const std::string& path) {
  if (!(v >= 0.0) || !std::isfinite(v)) {
    throw std::invalid_argument(path + ": the route graph's " + name +
                                " must be a finite number >= 0 (0: not written)");
  }
  return v > 0.0;
}

}  // namespace

std::string map_frame_crs_name(const std::optional<GeoOrigin>& origin) {
  return origin ? geo_proj_string(*origin) : "agronav:map-frame-metres";
}

void write_route_graph_geojson(const std::string& path, const TopoGraph& graph,
                               const RouteGraphMetadata& metadata, const GeoJsonFrame& frame) {
  const Coordinates at = coordinates_of(frame, path);
  const bool speed = metadata_value(metadata.headland_speed_limit, "headland speed_limit", path);
  const bool penalty = metadata_value(metadata.headland_penalty, "headland penalty", path);
  const int n = static_cast<int>(graph.nodes.size());
  // Each node's corridor (-1: none) and position within it.
  std::vector<int> order(n, -1);
  for (const auto& c : graph.corridors) {
    for (std::size_t k = 0; k < c.nodes.size(); ++k) {
      if (c.nodes[k] >= 0 && c.nodes[k] < n) order[c.nodes[k]] = static_cast<int>(k);
    }
  }
  auto corridor_of = [&](int i) {
    return i < static_cast<int>(graph.node_corridor.size()) ? graph.node_corridor[i] : -1;
  };
  ojson features = ojson::array();
  for (int i = 0; i < n; ++i) {
    const int corridor = corridor_of(i);
    ojson meta{{"class", corridor >= 0 ? "corridor" : "headland"}};
    if (corridor >= 0) {
      meta["corridor"] = static_cast<unsigned>(corridor);
      if (order[i] >= 0) meta["order"] = static_cast<unsigned>(order[i]);
    }
    ojson props{{"id", i}};
    if (!frame.wgs84) props["frame"] = "map";
    props["metadata"] = meta;
    features.push_back({{"type", "Feature"},
                        {"properties", props},
                        {"geometry", {{"type", "Point"}, {"coordinates", at(graph.nodes[i])}}}});
  }
  int id = n;
  for (const auto& e : graph.edges) {
    if (e.a < 0 || e.b < 0 || e.a >= n || e.b >= n) {
      throw std::runtime_error(path + ": graph edge refers to a node that does not exist");
    }
    const int corridor = corridor_of(e.a) == corridor_of(e.b) ? corridor_of(e.a) : -1;
    ojson meta{{"class", e.lateral ? "headland" : "corridor"}};
    if (!e.lateral && corridor >= 0) meta["corridor"] = static_cast<unsigned>(corridor);
    if (e.connector) meta["connector"] = true;
    if (e.lateral && speed) meta["speed_limit"] = metadata.headland_speed_limit;
    if (e.lateral && penalty) meta["penalty"] = metadata.headland_penalty;
    for (const auto& [s, t] : {std::pair{e.a, e.b}, std::pair{e.b, e.a}}) {
      ojson props{{"id", id++},
                  {"startid", s},
                  {"endid", t},
                  {"cost", e.length_m},
                  {"metadata", meta}};
      ojson coords = ojson::array({ojson::array({at(graph.nodes[s]), at(graph.nodes[t])})});
      features.push_back({{"type", "Feature"},
                          {"properties", props},
                          {"geometry", {{"type", "MultiLineString"}, {"coordinates", coords}}}});
    }
  }
  ojson corridors = ojson::array();
  for (const auto& c : graph.corridors) {
    ojson line = ojson::array();
    for (const auto& p : c.centerline) line.push_back(at(p));
    corridors.push_back(
        {{"row_a", c.row_a}, {"row_b", c.row_b}, {"spacing_m", c.spacing_m}, {"centerline", line}});
  }
  ojson doc{{"type", "FeatureCollection"}, {"name", "graph"}};
  ojson agronav{{"format", 1}};
  add_frame_members(frame, &doc, &agronav);
  agronav["corridors"] = corridors;
  doc["agronav"] = agronav;
  doc["features"] = features;
  write_text(path, doc.dump(1), "route graph");
}

TopoGraph read_route_graph_geojson(const std::string& path) {
  return detail::guard_file("route graph", path, [&] { return read_route_graph(path); });
}

std::vector<TreeRow> read_rows_geojson(const std::string& path) {
  return detail::guard_file("tree rows", path, [&] { return read_rows(path); });
}

namespace {

/// A node and an edge as a route graph file gives them.
struct NodeIn {
  long long id;
  Eigen::Vector2d p;
  int corridor;
  int order;
};
struct EdgeIn {
  long long id, start, end;
  double cost;
  bool has_cost, lateral, connector;
};

struct GraphIn {
  std::vector<NodeIn> nodes;
  std::vector<EdgeIn> edges;
};

/// An edge is lateral when its class is "headland", or (files of agronav 0.2) its metadata says
/// `lateral: true`.
bool is_lateral(const json& meta) {
  if (meta.contains("class")) return meta["class"].get<std::string>() == "headland";
  return meta.contains("lateral") && meta["lateral"].get<bool>();
}

/// Appends feature `f` to `in` when it is a node (Point) or an edge (MultiLineString,
/// LineString); `where` names it.
void add_graph_feature(const json& f, const std::string& where, GraphIn* in) {
  if (!f.contains("geometry") || !f["geometry"].is_object() || !f["geometry"].contains("type"))
    return;
  const std::string type = f["geometry"]["type"].get<std::string>();
  if (type != "Point" && type != "MultiLineString" && type != "LineString") return;
  if (!f.contains("properties") || !f["properties"].is_object() ||
      !f["properties"].contains("id")) {
    throw std::invalid_argument(where + ": no properties.id");
  }
  const json& pr = f["properties"];
  const long long id = pr["id"].get<long long>();
  const json meta =
      pr.contains("metadata") && pr["metadata"].is_object() ? pr["metadata"] : json::object();
  if (type == "Point") {
    if (!f["geometry"].contains("coordinates"))
      throw std::invalid_argument(where + ": a node without coordinates");
    in->nodes.push_back({id, to_point(f["geometry"]["coordinates"], where),
                         meta.contains("corridor") ? meta["corridor"].get<int>() : -1,
                         meta.contains("order") ? meta["order"].get<int>() : -1});
  } else {
    if (!pr.contains("startid") || !pr.contains("endid")) {
      throw std::invalid_argument(where + ": an edge without startid/endid");
    }
    in->edges.push_back({id, pr["startid"].get<long long>(), pr["endid"].get<long long>(),
                         pr.contains("cost") ? pr["cost"].get<double>() : 0.0,
                         pr.contains("cost"),
                         is_lateral(meta),
                         meta.contains("connector") && meta["connector"].get<bool>()});
  }
}

GraphIn graph_features(const json& features, const std::string& path) {
  GraphIn in;
  try {
    for (std::size_t k = 0; k < features.size(); ++k) {
      add_graph_feature(features[k], path + ": feature " + std::to_string(k), &in);
    }
  } catch (const json::exception& e) {
    throw std::invalid_argument(path + ": malformed route graph (" + e.what() + ")");
  }
  return in;
}

/// How many corridors the agronav member lists.
std::size_t listed_corridors(const json& doc) {
  return doc.contains("agronav") && doc["agronav"].is_object() &&
                 doc["agronav"].contains("corridors") && doc["agronav"]["corridors"].is_array()
             ? doc["agronav"]["corridors"].size()
             : 0;
}

void check_nodes(const std::vector<NodeIn>& nodes_in, std::size_t n_listed,
                 const std::string& path) {
  if (nodes_in.empty())
    throw std::invalid_argument(path + ": the route graph has no nodes (Point features)");
  if (nodes_in.size() > input_limits().max_graph_nodes) {
    throw std::invalid_argument(path + ": " + std::to_string(nodes_in.size()) +
                                " nodes, over the limit of " +
                                std::to_string(input_limits().max_graph_nodes) +
                                " (InputLimits::max_graph_nodes)");
  }
  // A corridor index names one of the corridors: at most one per node or per listed corridor.
  const auto max_corridor = static_cast<long long>(nodes_in.size() + n_listed);
  for (const auto& nd : nodes_in) {
    if (nd.corridor < -1 || nd.corridor >= max_corridor) {
      throw std::invalid_argument(path + ": node " + std::to_string(nd.id) + " names corridor " +
                                  std::to_string(nd.corridor) + ", which cannot exist");
    }
  }
}

/// The nodes and edges (one per pair of directions) of a graph whose nodes and edges are sorted
/// by id.
TopoGraph nodes_and_edges(const GraphIn& in, const std::string& path) {
  std::map<long long, int> index;
  std::set<long long> used_ids;
  TopoGraph g;
  for (const auto& nd : in.nodes) {
    if (!used_ids.insert(nd.id).second) {
      throw std::invalid_argument(path + ": duplicate id " + std::to_string(nd.id));
    }
    index[nd.id] = static_cast<int>(g.nodes.size());
    g.nodes.push_back(nd.p);
    g.node_corridor.push_back(nd.corridor);
  }
  std::set<std::pair<int, int>> seen;
  for (const auto& e : in.edges) {
    if (!used_ids.insert(e.id).second)
      throw std::invalid_argument(path + ": duplicate id " + std::to_string(e.id));
    const auto a = index.find(e.start), b = index.find(e.end);
    if (a == index.end() || b == index.end()) {
      throw std::invalid_argument(path + ": edge " + std::to_string(e.id) + " refers to node " +
                                  std::to_string(a == index.end() ? e.start : e.end) +
                                  ", which does not exist");
    }
    const auto key = std::minmax(a->second, b->second);
    if (!seen.insert({key.first, key.second}).second) continue;  // the reverse direction
    const double len = e.has_cost ? e.cost : (g.nodes[b->second] - g.nodes[a->second]).norm();
    g.edges.push_back({a->second, b->second, len, e.lateral, e.connector});
  }
  return g;
}

/// Corridors: the agronav member, and the node order from the node metadata.
void add_corridors(const json& doc, std::size_t n_listed, const std::vector<NodeIn>& nodes_in,
                   const std::string& path, TopoGraph* g) {
  int n_corr = 0;
  for (int c : g->node_corridor) n_corr = std::max(n_corr, c + 1);
  try {
    if (n_listed > 0) {
      const json& cs = doc["agronav"]["corridors"];
      n_corr = std::max(n_corr, static_cast<int>(cs.size()));
      g->corridors.resize(n_corr);
      for (std::size_t k = 0; k < cs.size(); ++k) {
        Corridor& c = g->corridors[k];
        c.row_a = cs[k].value("row_a", -1);
        c.row_b = cs[k].value("row_b", -1);
        c.spacing_m = cs[k].value("spacing_m", 0.0);
        if (cs[k].contains("centerline")) {
          for (const auto& p : cs[k]["centerline"])
            c.centerline.push_back(to_point(p, path + ": corridor"));
        }
      }
    }
  } catch (const json::exception& e) {
    throw std::invalid_argument(path + ": malformed agronav corridors (" + e.what() + ")");
  }
  g->corridors.resize(n_corr);
  std::vector<std::vector<std::pair<int, int>>> members(n_corr);
  for (int i = 0; i < static_cast<int>(g->nodes.size()); ++i) {
    const int c = g->node_corridor[i];
    if (c >= 0) members[c].push_back({nodes_in[i].order, i});
  }
  for (int c = 0; c < n_corr; ++c) {
    std::sort(members[c].begin(), members[c].end());
    for (const auto& m : members[c]) g->corridors[c].nodes.push_back(m.second);
  }
}

TopoGraph read_route_graph(const std::string& path) {
  const json doc = read_json(path, "route graph");
  GraphIn in = graph_features(features_of(doc, path), path);
  const std::size_t n_listed = listed_corridors(doc);
  check_nodes(in.nodes, n_listed, path);
  std::sort(in.nodes.begin(), in.nodes.end(),
            [](const auto& a, const auto& b) { return a.id < b.id; });
  std::sort(in.edges.begin(), in.edges.end(),
            [](const auto& a, const auto& b) { return a.id < b.id; });
  TopoGraph g = nodes_and_edges(in, path);
  add_corridors(doc, n_listed, in.nodes, path, &g);
  return g;
}

}  // namespace

void write_rows_geojson(const std::string& path, const std::vector<TreeRow>& rows,
                        const GeoJsonFrame& frame) {
  const Coordinates at = coordinates_of(frame, path);
  ojson features = ojson::array();
  for (std::size_t k = 0; k < rows.size(); ++k) {
    ojson line = ojson::array();
    for (const auto& p : rows[k].line) line.push_back(at(p));
    ojson props{{"id", k}};
    if (!rows[k].source_id.empty()) props["source_id"] = rows[k].source_id;
    props["trunks"] = rows[k].trunk_ids.size();
    props["trunk_ids"] = rows[k].trunk_ids;
    features.push_back({{"type", "Feature"},
                        {"properties", props},
                        {"geometry", {{"type", "LineString"}, {"coordinates", line}}}});
  }
  ojson doc{{"type", "FeatureCollection"}, {"name", "tree_rows"}};
  ojson agronav{{"format", 1}};
  add_frame_members(frame, &doc, &agronav);
  doc["agronav"] = agronav;
  doc["features"] = features;
  write_text(path, doc.dump(1), "tree rows");
}

namespace {

std::vector<TreeRow> read_rows(const std::string& path) {
  const json doc = read_json(path, "tree rows");
  const json& features = features_of(doc, path);
  std::vector<std::pair<long long, TreeRow>> rows;
  try {
    for (std::size_t k = 0; k < features.size(); ++k) {
      const json& f = features[k];
      const std::string where = path + ": feature " + std::to_string(k);
      if (!f.contains("geometry") || f["geometry"].value("type", "") != "LineString") continue;
      TreeRow row;
      for (const auto& c : f["geometry"].at("coordinates")) row.line.push_back(to_point(c, where));
      if (row.line.size() < 2)
        throw std::invalid_argument(where + ": a tree line needs at least two points");
      long long id = static_cast<long long>(k);
      if (f.contains("properties") && f["properties"].is_object()) {
        const json& pr = f["properties"];
        id = pr.value("id", id);
        if (pr.contains("trunk_ids")) row.trunk_ids = pr["trunk_ids"].get<std::vector<int>>();
        if (pr.contains("source_id")) row.source_id = pr["source_id"].get<std::string>();
      }
      rows.push_back({id, std::move(row)});
    }
  } catch (const json::exception& e) {
    throw std::invalid_argument(path + ": malformed tree rows (" + e.what() + ")");
  }
  std::stable_sort(rows.begin(), rows.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<TreeRow> out;
  for (auto& r : rows) out.push_back(std::move(r.second));
  return out;
}

}  // namespace

}  // namespace agronav
