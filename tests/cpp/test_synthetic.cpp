// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include "agronav/synthetic.hpp"

namespace agronav {
namespace {

TEST(Synthetic, Builds) {
  const auto o = simulate_orchard(orchard_preset("default"));
  std::cout << o.cloud.rows() << "\n";
}

}  // namespace
}  // namespace agronav
