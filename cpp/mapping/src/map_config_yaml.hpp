// SPDX-License-Identifier: Apache-2.0
// The map config from a YAML document already parsed (load_map reads agronav.yaml once).
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

#include "agronav/mapping/orchard_map.hpp"

namespace agronav::detail {

/// As parse_map_config, from the parsed document: a config file, or a map directory's
/// agronav.yaml (the config under `config`). Errors name `source`.
MapConfig parse_map_config_yaml(const YAML::Node& doc, const std::string& source);

}  // namespace agronav::detail
