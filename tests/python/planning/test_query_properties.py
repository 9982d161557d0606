# SPDX-License-Identifier: Apache-2.0
"""The small version of benchmarks/query_properties.py: random orchards, random queries."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import numpy as np

import agronav

_spec = importlib.util.spec_from_file_location(
    "query_properties", Path(__file__).parents[3] / "benchmarks" / "query_properties.py"
)
assert _spec is not None and _spec.loader is not None
qp = importlib.util.module_from_spec(_spec)
sys.modules[_spec.name] = qp  # dataclasses look their module up
_spec.loader.exec_module(qp)


def test_random_orchards_and_queries():
    c = qp.sweep(orchards=20, queries=10, seed=3)
    assert c.queries >= 150
    assert c.ok >= c.queries // 4, c.statuses
    assert c.silent == 0
    assert c.crossings == 0
    assert c.lethal == 0
    assert c.unreported_cusps == 0


def test_the_checks_can_fail():
    # A path straight across two rows and back on itself: the checks see both.
    lines = [
        (np.array([0.0, 0.0]), np.array([10.0, 0.0])),
        (np.array([0.0, 4.0]), np.array([10.0, 4.0])),
    ]
    path = np.array([[5.0, y, 0.0] for y in np.arange(-1.0, 5.0, 0.05)] +
                    [[5.0, y, 0.0] for y in np.arange(5.0, 2.0, -0.05)])
    assert qp.crossings(path, lines) == 3
    assert qp.reversals(path) == 1


def test_true_rows_end_at_their_end_trees():
    # The row is its trees: a line past a noisy end tree would count a path round the row's end,
    # outside that tree, as a crossing.
    trees, lines = qp.random_layout(np.random.default_rng(5))
    for a, b in lines:
        for end in (a, b):
            assert np.hypot(*(trees[:, :2] - end).T).min() < 1e-12


def test_planner_config_keywords_and_result_fields():
    x, y = np.meshgrid(np.arange(12) * 2.5, np.arange(4) * 4.0)
    trees = np.column_stack([x.ravel(), y.ravel(), np.full(x.size, 0.1)])
    m = agronav.build_map_from_trees(trees)
    c = agronav.PlannerConfig(robot_radius_m=0.4, min_turning_radius_m=0.0, goal_tolerance_m=0.3)
    assert c.robot_radius_m == 0.4
    p = agronav.Planner(m, c)
    r = p.plan((-4.0, 2.0, 0.0), (-4.0, 6.0, np.pi), via=[(20.0, 2.0), (5.0, 6.0)])
    assert r.ok, r.message
    assert r.cusps == 0, r.warnings
    assert isinstance(r.warnings, list)
    # A via pose fixes the direction: corridor y = 6 driven in +x means a reversal-free loop.
    rp = p.plan((-4.0, 2.0, 0.0), (-4.0, 6.0, np.pi), via=[(20.0, 2.0, 0.0), (5.0, 6.0, 0.0)])
    assert rp.ok, rp.message
    near = np.hypot(rp.poses[:, 0] - 5.0, rp.poses[:, 1] - 6.0) < 0.15
    yaw_err = np.abs(np.remainder(rp.poses[near, 2] + np.pi, 2 * np.pi) - np.pi)
    assert near.any() and (yaw_err < 0.2).any()
    assert "robot_radius_m: 0.4" in agronav.dump_planner_config(c)


def test_cli_planner_settings(tmp_path: Path):
    import json
    import subprocess

    exe = Path(__file__).resolve().parents[3] / "build" / "agronav_plan"
    if not exe.is_file():
        import pytest

        pytest.skip("agronav_plan is not built in ./build")
    x, y = np.meshgrid(np.arange(12) * 2.5, np.arange(4) * 4.0)
    trees = np.column_stack([x.ravel(), y.ravel(), np.full(x.size, 0.1)])
    agronav.build_map_from_trees(trees).save(str(tmp_path / "m"))
    dumped = subprocess.run([exe, "dump-config", "--planner"], capture_output=True, text=True,
                            check=True).stdout
    assert "robot_radius_m: 0" in dumped and "min_turning_radius_m" in dumped
    (tmp_path / "p.yaml").write_text("robot_radius_m: 3.0\n")
    base: list[str | Path] = [exe, "plan", tmp_path / "m", "--start", "-4,2,0",
                              "--goal", "-4,6,3.14159", "--via", "20,2", "--json"]
    doc = json.loads(subprocess.run([*base, "--robot-radius", "0.4"], capture_output=True,
                                    text=True, check=True).stdout)
    assert doc["status"] == "OK" and doc["cusps"] == 0
    # A 3 m robot does not fit between 4 m rows: the file's setting reaches the planner.
    r = subprocess.run([*base, "--planner-config", tmp_path / "p.yaml"], capture_output=True,
                       text=True)
    assert r.returncode == 1, r.stdout
    r = subprocess.run([*base, "--robot-radius", "-1"], capture_output=True, text=True)
    assert r.returncode == 2 and "robot_radius_m" in r.stderr
    # Nav2's footprint string: its inscribed radius (0.35 m here) is the robot radius; the
    # footprint replaces the file's 3 m radius.
    footprint = "[[0.6, 0.35], [-0.4, 0.35], [-0.4, -0.35], [0.6, -0.35]]"
    doc = json.loads(subprocess.run([*base, "--planner-config", tmp_path / "p.yaml",
                                     "--footprint", footprint], capture_output=True, text=True,
                                    check=True).stdout)
    assert doc["status"] == "OK"
    r = subprocess.run([*base, "--footprint", "[[1, 1], [2, 1], [2, 2]]"], capture_output=True,
                       text=True)
    assert r.returncode == 2 and "--footprint" in r.stderr and "origin" in r.stderr


def test_footprint_in_python_is_the_robot_radius_of_its_inscribed_circle():
    x, y = np.meshgrid(np.arange(12) * 2.5, np.arange(4) * 4.0)
    trees = np.column_stack([x.ravel(), y.ravel(), np.full(x.size, 0.1)])
    m = agronav.build_map_from_trees(trees)
    box = agronav.PlannerConfig(footprint=[[0.6, 0.35], [-0.4, 0.35], [-0.4, -0.35], [0.6, -0.35]])
    disc = agronav.PlannerConfig(robot_radius_m=0.35)
    a, b = agronav.Planner(m, box), agronav.Planner(m, disc)
    assert np.array_equal(a.planning_cost().data, b.planning_cost().data)
    assert (a.planning_cost().data == 253).any()
    assert "footprint: [[0.6, 0.35]" in agronav.dump_planner_config(box)
    import pytest

    with pytest.raises(ValueError, match="footprint"):
        agronav.PlannerConfig(footprint=[[1, 2, 3]])
    with pytest.raises(ValueError, match="not both"):
        agronav.Planner(m, agronav.PlannerConfig(robot_radius_m=0.3, footprint=box.footprint))


def test_limits_end_in_limit_exceeded_naming_the_setting():
    x, y = np.meshgrid(np.arange(12) * 2.5, np.arange(4) * 4.0)
    trees = np.column_stack([x.ravel(), y.ravel(), np.full(x.size, 0.1)])
    m = agronav.build_map_from_trees(trees)
    via = [(5.0, 2.0), (20.0, 2.0)]
    capped = agronav.Planner(m, agronav.PlannerConfig(max_via_points=1))
    r = capped.plan((-4.0, 2.0, 0.0), (-4.0, 6.0, np.pi), via=via)
    assert r.status == agronav.PlanStatus.LIMIT_EXCEEDED and not r.ok
    assert "max_via_points = 1" in r.message
    r = agronav.Planner(m, agronav.PlannerConfig(max_poses=50)).plan((-4.0, 2.0, 0.0),
                                                                     (-4.0, 6.0, np.pi), via=via)
    assert r.status == agronav.PlanStatus.LIMIT_EXCEEDED and "max_poses = 50" in r.message
    assert agronav.Planner(m).plan((-4.0, 2.0, 0.0), (-4.0, 6.0, np.pi), via=via).ok
