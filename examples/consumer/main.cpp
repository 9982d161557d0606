// SPDX-License-Identifier: Apache-2.0
// A robot-side program that uses an installed agronav through find_package(agronav): it builds
// the map of a small synthetic orchard (or loads a map directory given on the command line) and
// plans a row-centered route through two corridors. Exit 0 on a path, 1 without, 2 on bad input.
#include <agronav/core/version.hpp>
#include <agronav/eval/synthetic.hpp>
#include <agronav/mapping/orchard_map.hpp>
#include <agronav/planning/planner.hpp>
#include <iostream>
#include <memory>
#include <stdexcept>

int main(int argc, char** argv) {
  std::cout << "agronav " << agronav::version() << "\n";
  try {
    std::shared_ptr<const agronav::OrchardMap> map;
    if (argc > 1) {
      map = std::make_shared<agronav::OrchardMap>(agronav::load_map(argv[1]));
    } else {
      const agronav::SyntheticOrchard orchard =
          agronav::simulate_orchard(agronav::orchard_preset("small"));
      map = std::make_shared<agronav::OrchardMap>(agronav::build_map(orchard.cloud));
    }
    const agronav::Planner planner(map);
    const auto& corridors = map->graph.corridors;
    if (corridors.size() < 2) {
      std::cerr << "the map has fewer than two corridors\n";
      return 2;
    }
    // Start at one end of the first corridor, end at the far end of the second: a U-turn.
    const auto& c0 = corridors[0].centerline;
    const auto& c1 = corridors[1].centerline;
    const agronav::Pose2D start{c0.front().x(), c0.front().y(), 0.0};
    const agronav::Pose2D goal{c1.front().x(), c1.front().y(), 0.0};
    const agronav::PlanResult r = planner.plan(start, goal, {c0.back(), c1.back()});
    std::cout << "status " << agronav::to_string(r.status) << ": " << r.poses.size() << " poses, "
              << r.length_m << " m, " << r.times.total_ms << " ms\n";
    return r.ok() ? 0 : 1;
  } catch (const std::invalid_argument& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
}
