// SPDX-License-Identifier: Apache-2.0
#include "common.hpp"

namespace agronav::py_bindings {

void bind_rows_graph(py::module_& /*m*/) {}

}  // namespace agronav::py_bindings
