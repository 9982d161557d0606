// SPDX-License-Identifier: Apache-2.0
// Shared helpers of the binding sources: numpy out by move, and the bind_<stage> declarations.
#pragma once

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <utility>
#include <vector>

#include "agronav/core/types.hpp"

namespace agronav::py_bindings {

namespace py = pybind11;

/// Moves an Eigen matrix to the heap and hands numpy a view that owns it: no copy of the data.
template <typename Scalar, int Cols, int Options>
py::array_t<Scalar> move_to_numpy(Eigen::Matrix<Scalar, Eigen::Dynamic, Cols, Options>&& m) {
  using M = Eigen::Matrix<Scalar, Eigen::Dynamic, Cols, Options>;
  auto* heap = new M(std::move(m));
  py::capsule owner(heap, [](void* p) { delete static_cast<M*>(p); });
  const auto s = static_cast<py::ssize_t>(sizeof(Scalar));
  const py::ssize_t rows = heap->rows(), cols = heap->cols();
  const std::vector<py::ssize_t> strides = (Options & Eigen::RowMajor)
                                               ? std::vector<py::ssize_t>{cols * s, s}
                                               : std::vector<py::ssize_t>{s, rows * s};
  return py::array_t<Scalar>({rows, cols}, strides, heap->data(), owner);
}

/// Moves a vector to the heap and returns it as a numpy array of the given shape.
template <typename T>
py::array_t<T> move_to_numpy(std::vector<T>&& v, std::vector<py::ssize_t> shape) {
  auto* heap = new std::vector<T>(std::move(v));
  py::capsule owner(heap, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(shape, heap->data(), owner);
}

/// An (E, 2) int64 array of the node index pairs of edges: `first` and `second` name the members
/// (TopoGraph::Edge::a, b; TopologicalMap::Edge::from, to).
template <typename Edge>
py::array_t<std::int64_t> edge_index_pairs(const std::vector<Edge>& edges, int Edge::*first,
                                           int Edge::*second) {
  Eigen::Matrix<std::int64_t, Eigen::Dynamic, 2, Eigen::RowMajor> e(
      static_cast<Eigen::Index>(edges.size()), 2);
  for (std::size_t k = 0; k < edges.size(); ++k) {
    e.row(static_cast<Eigen::Index>(k)) << edges[k].*first, edges[k].*second;
  }
  return move_to_numpy(std::move(e));
}

/// (x, y, yaw) or (x, y) as a pose; `name` names the argument in errors.
Pose2D pose_from(const py::object& o, const char* name);
/// None or an (N, 2) array of points.
std::vector<Eigen::Vector2d> points_from(const py::object& o, const char* name);

void bind_io(py::module_& m);
void bind_perception(py::module_& m);  // synthetic orchards, ground, trunks
void bind_rows_graph(py::module_& m);  // rows, graph, other inputs
void bind_map(py::module_& m);         // cost map, OrchardMap, configs
void bind_render(py::module_& m);      // pictures of a map
void bind_planner(py::module_& m);     // Planner, grid search
void bind_eval(py::module_& m);        // metrics, RANSAC baseline

}  // namespace agronav::py_bindings
