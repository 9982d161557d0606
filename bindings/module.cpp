// SPDX-License-Identifier: Apache-2.0
// agronav._core: the private native module behind the `agronav` Python package.
#include "agronav/core/version.hpp"
#include "common.hpp"

PYBIND11_MODULE(_core, m) {
  using namespace agronav::py_bindings;
  m.doc() = "agronav native core (private: import agronav instead)";
  m.def("version", &agronav::version, "The C++ library version.");
  bind_io(m);
  bind_perception(m);
  bind_rows_graph(m);
  bind_map(m);
  bind_render(m);
  bind_planner(m);
  bind_eval(m);
}
