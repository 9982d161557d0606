# SPDX-License-Identifier: Apache-2.0
"""The online stage: row-centered paths over an OrchardMap, and the grid baselines.

Coordinates are map-frame metres, headings radians counter-clockwise from +x. Grid cells are
``(col, row)`` with row 0 at the lowest y, as in nav_msgs/OccupancyGrid.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Literal, Union

import numpy as np
import numpy.typing as npt

from .. import _core
from .._core import (
    CostMap,
    CoverageMetrics,
    ObstacleModel,
    OrchardMap,
    PlannerConfig,
    PlanStatus,
    SegmentKind,
    SmoothingConfig,
    StageTimes,
    ThetaStarConfig,
)

Method = Literal["agronav", "astar", "thetastar", "ransac"]
#: The kind of each pose of a coverage route, by its ``pose_kind`` code.
SEGMENT_KINDS = ("row", "turn", "transit")
PoseLike = Union[Sequence[float], npt.ArrayLike]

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
    "dump_planner_config",
    "inscribed_radius_m",
    "load_planner_config",
    "astar",
    "theta_star",
]


class PlanResult:
    """The answer to one query.

    Attributes:
        status: a :class:`PlanStatus` (``OK``, ``START_OUTSIDE_MAP``, ``GOAL_OUTSIDE_MAP``,
            ``START_OCCUPIED``, ``GOAL_OCCUPIED``, ``INVALID_VIA``, ``NO_VALID_PATH``,
            ``LIMIT_EXCEEDED``).
        message: what happened, in words (names fallback legs and smoothing repairs).
        poses: ``(M, 3)`` float64 array of x [m], y [m], yaw [rad], every ``resample_step_m``;
            ``(0, 3)`` when there is no path.
        route: ``(N, 2)`` joined waypoints before smoothing [m].
        length: path length [m].
        times: per-stage wall times [ms] (:class:`StageTimes`).
        fallback_legs: legs (0 = start to the first via point) planned on the cost map because
            the graph could not serve them.
        unknown_legs: those of them that had to cross unknown (unmapped) cells.
        cusps: reversals of the direction of travel (each one also a warning).
        warnings: what the robot should know about a path found anyway (points on unknown
            cells, points moved off obstacles, reversals, tight turns, narrow corridors).
    """

    __slots__ = ("_r", "poses", "route")

    def __init__(self, core_result: _core.PlanResult) -> None:
        self._r = core_result
        self.poses: np.ndarray = core_result.poses
        self.route: np.ndarray = core_result.route

    @property
    def ok(self) -> bool:
        """True when a path was found."""
        return bool(self._r.ok)

    @property
    def status(self) -> PlanStatus:
        return self._r.status

    @property
    def message(self) -> str:
        return self._r.message

    @property
    def length(self) -> float:
        """Path length [m]."""
        return float(self._r.length_m)

    @property
    def times(self) -> StageTimes:
        return self._r.times

    @property
    def fallback_legs(self) -> list[int]:
        return list(self._r.fallback_legs)

    @property
    def unknown_legs(self) -> list[int]:
        """Grid legs that had to cross unknown (unmapped) cells."""
        return list(self._r.unknown_legs)

    @property
    def repair_iterations(self) -> int:
        return int(self._r.repair_iterations)

    @property
    def local_fallbacks(self) -> int:
        return int(self._r.local_fallbacks)

    @property
    def cusps(self) -> int:
        """Reversals of the direction of travel along the path."""
        return int(self._r.cusps)

    @property
    def warnings(self) -> list[str]:
        return list(self._r.warnings)

    def __repr__(self) -> str:
        if not self.ok:
            return f"PlanResult({self.status.name}: {self.message!r})"
        extra = f", fallback_legs={self.fallback_legs}" if self.fallback_legs else ""
        return (
            f"PlanResult(OK, {len(self.poses)} poses, length={self.length:.2f} m, "
            f"total={self.times.total_ms:.3f} ms{extra})"
        )


class CoverageResult(PlanResult):
    """A coverage route (:meth:`Planner.cover`): a :class:`PlanResult` whose poses drive every
    selected corridor once, with what each pose is part of.

    Attributes:
        pose_corridor: ``(M,)`` int array, the corridor each pose drives (``-1`` in turns and
            transits).
        pose_kind: ``(M,)`` uint8 array of :class:`SegmentKind` codes: 0 row, 1 turn, 2 transit
            (``SEGMENT_KINDS[code]`` names them).
        order: the corridors in the order driven.
        directions: ``+1`` where a corridor is driven along its node order, ``-1`` against it.
        metrics: :class:`CoverageMetrics` (row, turn and transit lengths, the share in rows, the
            number of turns, the tightest turn, the order's estimated cost).
    """

    __slots__ = ("_c", "pose_corridor", "pose_kind")

    def __init__(self, core_result: _core.CoverageResult) -> None:
        super().__init__(core_result)
        self._c = core_result
        self.pose_corridor: np.ndarray = core_result.pose_corridor
        self.pose_kind: np.ndarray = core_result.pose_kind

    @property
    def order(self) -> list[int]:
        return list(self._c.order)

    @property
    def directions(self) -> list[int]:
        return list(self._c.directions)

    @property
    def metrics(self) -> CoverageMetrics:
        return self._c.metrics

    def __repr__(self) -> str:
        if not self.ok:
            return f"CoverageResult({self.status.name}: {self.message!r})"
        m = self.metrics
        return (
            f"CoverageResult(OK, {len(self.order)} corridors, length={self.length:.1f} m, "
            f"{m.turns} turns, {100 * m.row_share:.0f} % in rows)"
        )


def corridor_blocks(graph: _core.TopoGraph) -> list[list[int]]:
    """The graph's corridors as blocks: runs of corridors side by side (each shares a row with
    the next), each in order across the rows; every corridor is in exactly one block."""
    return [list(b) for b in _core.corridor_blocks(graph)]


class Planner:
    """The row-centered planner over a built :class:`OrchardMap`.

    Immutable after construction; :meth:`plan` releases the GIL and may be called from several
    threads at once.

    Args:
        map: the OrchardMap (from ``build_map`` or ``OrchardMap.load``); the planner keeps it.
        config: a :class:`PlannerConfig`; ``None`` takes the C++ defaults.
    """

    def __init__(self, map: OrchardMap, config: PlannerConfig | None = None) -> None:  # noqa: A002
        self._p = _core.Planner(map, config)

    @property
    def config(self) -> PlannerConfig:
        return self._p.config

    @property
    def usable_edges(self) -> int:
        """Graph edges the planner routes over (edges through obstacle cells are left out)."""
        return int(self._p.usable_edges)

    @property
    def blocked_edges(self) -> int:
        return int(self._p.blocked_edges)

    @property
    def notes(self) -> list[str]:
        """What the constructor found that limits the routes (corridors narrower than the robot)."""
        return list(self._p.notes)

    def planning_cost(self) -> CostMap:
        """The cost map the planner plans on (a copy): the map's, with the robot's inscribed
        radius (253) and, with ``rows_are_walls``, the tree-row lines (254) drawn in."""
        return self._p.planning_cost()

    def plan(
        self,
        start: PoseLike,
        goal: PoseLike,
        via: npt.ArrayLike | None = None,
        method: Method = "agronav",
    ) -> PlanResult:
        """Plan from ``start`` to ``goal`` through the ``via`` points in order.

        Args:
            start: ``(x, y, yaw)`` [m, m, rad] (or ``(x, y)``).
            goal: ``(x, y, yaw)`` (or ``(x, y)``).
            via: ``(N, 2)`` points [m] that choose the rows, visited in order, or ``(N, 3)``
                poses whose yaw also fixes the direction of travel there; may be empty.
            method: ``"agronav"`` (graph + Theta* + B-spline), or a baseline on the cost map:
                ``"astar"``, ``"thetastar"`` (the same via points, no smoothing), ``"ransac"``.

        Raises ``ValueError`` for non-finite input or an unknown method. A query that cannot be
        answered returns a result with ``ok == False`` and its status.
        """
        via_arr = None if via is None else np.asarray(via, dtype=np.float64)
        s = np.asarray(start, dtype=np.float64)
        g = np.asarray(goal, dtype=np.float64)
        if method == "agronav":
            if via_arr is not None and via_arr.ndim == 2 and via_arr.shape[1] == 3:
                return PlanResult(self._p.plan_through(s, g, [tuple(v) for v in via_arr]))
            return PlanResult(self._p.plan(s, g, via_arr))
        # The baselines live in the evaluation library, on this planner's map and settings.
        return PlanResult(_core.plan_with(self._p, method, s, g, via_arr))

    def cover(
        self,
        start: PoseLike,
        corridors: Sequence[int] | None = None,
        order: str = "snake",
        *,
        goal: PoseLike | None = None,
        blocks: Sequence[int] | None = None,
        region: npt.ArrayLike | None = None,
        min_turning_radius_m: float | None = None,
        allow_reverse: bool = False,
        exact_max_corridors: int = 10,
    ) -> CoverageResult:
        """A route that drives every selected corridor once, end to end.

        Args:
            start: ``(x, y, yaw)`` where the robot is.
            corridors: corridor ids to drive (for ``order="given"`` in that order); ``None``
                selects every corridor, or those of ``blocks``, or those whose midpoint lies in
                ``region``.
            order: ``"snake"`` (the next corridor over), ``"skip:N"`` (every (N+1)-th first,
                for a turning circle wider than the rows), ``"shortest"`` (least headland
                travel; exact up to ``exact_max_corridors`` corridors, at most 16), or
                ``"given"``.
            goal: ``(x, y, yaw)`` to end at after the last corridor.
            blocks: block indices (:func:`corridor_blocks`) whose corridors to drive.
            region: ``(K, 2)`` polygon [m].
            min_turning_radius_m: the robot's turning radius [m]; ``None`` takes the config's.
                Turns are Dubins curves (forward only), or Reeds–Shepp with ``allow_reverse``.
            allow_reverse: turns may reverse (three-point turns where the headland is short).
            exact_max_corridors: ``order="shortest"`` is solved exactly up to this many.

        Raises ``ValueError`` for a corridor or block that does not exist, a bad order or
        non-finite poses. A turn that cannot be driven gives ``ok == False`` and a message naming
        every such turn.
        """
        s = np.asarray(start, dtype=np.float64)
        g = None if goal is None else np.asarray(goal, dtype=np.float64)
        reg = None if region is None else np.asarray(region, dtype=np.float64)
        return CoverageResult(
            self._p.cover(
                s,
                None if corridors is None else [int(c) for c in corridors],
                order,
                g,
                None if blocks is None else [int(b) for b in blocks],
                reg,
                min_turning_radius_m,
                bool(allow_reverse),
                int(exact_max_corridors),
            )
        )

    def __repr__(self) -> str:
        return f"Planner(usable_edges={self.usable_edges}, config={self.config!r})"


def astar(
    cost: CostMap,
    start: Sequence[int],
    goal: Sequence[int],
    *,
    allow_unknown: bool | None = None,
    lethal_from: int | None = None,
) -> np.ndarray | None:
    """8-connected grid A* with NavFn's cost model between cells ``(col, row)``.

    ``allow_unknown`` and ``lethal_from`` default to :class:`ObstacleModel`'s. Returns an
    ``(N, 2)`` int array of cells from start to goal, or ``None`` when the goal is blocked or
    unreachable.
    """
    obstacles = ObstacleModel()
    return _core.astar(
        cost,
        start,
        goal,
        allow_unknown=obstacles.allow_unknown if allow_unknown is None else allow_unknown,
        lethal_from=obstacles.lethal_from if lethal_from is None else lethal_from,
    )


def theta_star(
    cost: CostMap,
    start: Sequence[int],
    goal: Sequence[int],
    *,
    w_euc_cost: float | None = None,
    w_traversal_cost: float | None = None,
    allow_unknown: bool | None = None,
    lethal_from: int | None = None,
) -> np.ndarray | None:
    """Theta* with nav2_theta_star_planner's semantics between cells ``(col, row)``.

    The weights default to :class:`ThetaStarConfig`'s, ``allow_unknown`` and ``lethal_from`` to
    :class:`ObstacleModel`'s. Returns the ``(N, 2)`` int any-angle vertices from start to goal, or
    ``None``.
    """
    weights, obstacles = ThetaStarConfig(), ObstacleModel()
    return _core.theta_star(
        cost,
        start,
        goal,
        w_euc_cost=weights.w_euc_cost if w_euc_cost is None else w_euc_cost,
        w_traversal_cost=weights.w_traversal_cost if w_traversal_cost is None else w_traversal_cost,
        allow_unknown=obstacles.allow_unknown if allow_unknown is None else allow_unknown,
        lethal_from=obstacles.lethal_from if lethal_from is None else lethal_from,
    )


def load_planner_config(path: str) -> PlannerConfig:
    """A :class:`PlannerConfig` from a YAML file (the keys :func:`dump_planner_config` writes;
    absent keys keep their default). Raises ``ValueError`` naming the file and the bad key."""
    return _core.load_planner_config(str(path))


def inscribed_radius_m(config: PlannerConfig) -> float:
    """The radius the planner inflates the cost map by [m]: the inscribed radius of
    ``config.footprint`` (the distance from the robot's origin to its nearest edge, as Nav2) when
    it is set, else ``config.robot_radius_m``."""
    return float(_core.inscribed_radius_m(config))


def dump_planner_config(config: PlannerConfig | None = None) -> str:
    """Every planner setting as YAML (the defaults without a config)."""
    return _core.dump_planner_config(config if config is not None else PlannerConfig())
