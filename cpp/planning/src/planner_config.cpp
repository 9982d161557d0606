// SPDX-License-Identifier: Apache-2.0
// PlannerConfig as YAML, driven by the field tables of its sections.
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "agronav/core/yaml_fields.hpp"
#include "agronav/planning/planner.hpp"

namespace agronav {

PlannerConfig parse_planner_config(const std::string& text, const std::string& source) {
  PlannerConfig c = yaml_fields::parse<PlannerConfig>(text, source);
  try {
    validate(c);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
  return c;
}

PlannerConfig load_planner_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot open the planner config");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_planner_config(text.str(), path);
}

std::string dump_planner_config(const PlannerConfig& config) {
  return yaml_fields::dump(config);
}

}  // namespace agronav
