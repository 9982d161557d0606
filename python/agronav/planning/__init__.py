# SPDX-License-Identifier: Apache-2.0
"""planning: online, per query: the row-centered planner and its grid searches."""

from .planner import (
    SEGMENT_KINDS,
    CoverageMetrics,
    CoverageResult,
    Method,
    Planner,
    PlannerConfig,
    PlanResult,
    PlanStatus,
    SegmentKind,
    SmoothingConfig,
    StageTimes,
    ThetaStarConfig,
    astar,
    corridor_blocks,
    dump_planner_config,
    inscribed_radius_m,
    load_planner_config,
    theta_star,
)

__all__ = [
    "SEGMENT_KINDS",
    "CoverageMetrics",
    "CoverageResult",
    "Method",
    "SegmentKind",
    "corridor_blocks",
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
