# SPDX-License-Identifier: Apache-2.0
"""planning: online, per query: the row-centered planner and its grid searches."""

from .planner import (
    Method,
    Planner,
    PlannerConfig,
    PlanResult,
    PlanStatus,
    SmoothingConfig,
    StageTimes,
    ThetaStarConfig,
    astar,
    dump_planner_config,
    inscribed_radius_m,
    load_planner_config,
    theta_star,
)

__all__ = [
    "Method",
    "PlanResult",
    "PlanStatus",
    "Planner",
    "PlannerConfig",
    "SmoothingConfig",
    "StageTimes",
    "ThetaStarConfig",
    "astar",
    "dump_planner_config",
    "inscribed_radius_m",
    "load_planner_config",
    "theta_star",
]
