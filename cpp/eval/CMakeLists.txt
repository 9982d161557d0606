# SPDX-License-Identifier: Apache-2.0
# eval: synthetic orchards, the paper's metrics and its baselines (A*, Theta*, RANSAC midline).
# Never part of the robot library: a consumer links agronav::eval to get them.
agronav_add_stage(eval
  SOURCES src/synthetic.cpp src/metrics.cpp src/ransac.cpp src/baselines.cpp
  STAGES core mapping planning
  DEPS nlohmann_json::nlohmann_json)
