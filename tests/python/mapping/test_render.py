# SPDX-License-Identifier: Apache-2.0
"""Pictures of a map: the legend and scale bar are there and true to scale, off-map paths and
unwritable formats are refused in one line, and agronav.plot draws the same on matplotlib."""

from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np
import pytest

import agronav

BLACK = np.array([0, 0, 0], dtype=np.uint8)
FREE = np.array([255, 229, 191], dtype=np.uint8)


@pytest.fixture(scope="module")
def small_map():
    trees = np.array([(t * 2.5, r * 4.0) for r in range(4) for t in range(10)])
    return agronav.build_map_from_trees(trees)


def _path(m) -> np.ndarray:
    """A straight pose line along the middle of the first corridor."""
    nodes = np.asarray(m.graph.nodes)[m.graph.corridors[0].nodes]
    a, b = nodes[0], nodes[-1]
    yaw = np.arctan2(*(b - a)[::-1])
    return np.array([[*(a + t * (b - a)), yaw] for t in np.linspace(0, 1, 50)])


def _longest_black_run(image: np.ndarray) -> int:
    black = np.all(image == BLACK, axis=-1)
    best = 0
    for row in black:
        run = 0
        for v in row:
            run = run + 1 if v else 0
            best = max(best, run)
    return best


def test_legend_and_scale_bar_are_drawn_beside_the_map(small_map) -> None:
    bare = agronav.render(small_map, max_side_px=400, legend=False, scale_bar=False, grid=False)
    full, layout = agronav._core.render_map(small_map, _path(small_map), via=[[5.0, 2.0]],
                                            max_side_px=400, title="rows")
    assert full.shape[1] > bare.shape[1] + 100 and full.shape[0] >= bare.shape[0]
    left, top = layout["map_left_px"], layout["map_top_px"]
    h, w = bare.shape[:2]
    # The map keeps its pixels (the grid lines aside), shifted into the margins.
    same = np.all(full[top:top + h, left:left + w] == bare, axis=-1).mean()
    assert same > 0.9
    # Right of the map: a free-cell swatch and ink (text, the scale bar).
    right = full[:, left + w + 1:]
    assert np.all(right == FREE, axis=-1).sum() > 20
    assert np.all(right == BLACK, axis=-1).sum() > 100
    no_legend = agronav.render(small_map, path=_path(small_map), max_side_px=400, title="rows",
                               legend=False)
    assert no_legend.shape[1] < full.shape[1]


def test_the_scale_bar_is_as_long_as_its_metres(small_map) -> None:
    res = small_map.cost.geometry.resolution_m
    cells = max(small_map.cost.geometry.width, small_map.cost.geometry.height)
    for side in (300, 2400):
        image, layout = agronav._core.render_map(small_map, max_side_px=side)
        assert layout["px_per_m"] == pytest.approx(max(1.0, side / cells) / res)
        bar_m = layout["scale_bar_m"]
        width_m = small_map.cost.geometry.width * res
        assert bar_m == agronav._core.round_step_m(width_m, 5.0) or bar_m < width_m / 5
        assert abs(_longest_black_run(image) - bar_m * layout["px_per_m"]) <= 1.0


def test_a_path_off_the_map_is_refused_with_how_far(small_map, tmp_path: Path) -> None:
    path = _path(small_map)
    path[-1, 0] += 100.0
    with pytest.raises(ValueError, match=r"the path lies off the map, up to \d+\.\d\d m"):
        agronav.render(small_map, path=path)
    with pytest.raises(ValueError, match="via point"):
        agronav.render(small_map, via=[[-500.0, 0.0]])
    for name, says in (("r", "no extension"), ("r.jpg", "'.jpg' is not supported")):
        with pytest.raises(ValueError, match=f"{says}; only PNG is written, name it '.*r.png'"):
            agronav.render(small_map, output=tmp_path / name)
        assert not (tmp_path / name).exists()


def _cli() -> Path:
    root = Path(__file__).resolve().parents[3]
    exe = root / "build" / "agronav_plan"
    if not exe.is_file():
        pytest.skip("agronav_plan is not built in ./build")
    return exe


def test_cli_render_draws_via_points_and_refuses_off_map_paths_in_one_line(
    small_map, tmp_path: Path
) -> None:
    exe = _cli()
    small_map.save(tmp_path / "block")
    path = _path(small_map)
    np.savetxt(tmp_path / "p.csv", path, delimiter=",", header="x,y,yaw", comments="")
    ok = subprocess.run([exe, "render", tmp_path / "block", "--path", tmp_path / "p.csv",
                         "--via", "5,2", "--via", "10,6", "--start", "1,2,0", "--size", "600",
                         "-o", tmp_path / "r.png"], capture_output=True, text=True)
    assert ok.returncode == 0, ok.stderr
    assert (tmp_path / "r.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    path[10, 1] -= 50.0
    np.savetxt(tmp_path / "off.csv", path, delimiter=",", header="x,y,yaw", comments="")
    cases: list[tuple[list[str | Path], str]] = [
        (["--path", tmp_path / "off.csv", "-o", tmp_path / "x.png"], "off.csv' lies off the map"),
        (["-o", tmp_path / "r"], "no extension; only PNG is written"),
        (["-o", tmp_path / "r.jpg"], "'.jpg' is not supported"),
        (["--via", "1", "-o", tmp_path / "x.png"], "--via"),
    ]
    for extra, says in cases:
        r = subprocess.run([exe, "render", tmp_path / "block", *extra], capture_output=True,
                           text=True)
        lines = r.stderr.strip().splitlines()
        assert r.returncode == 2 and len(lines) == 1 and says in lines[0], r.stderr
    assert not (tmp_path / "x.png").exists() and not (tmp_path / "r").exists()


def test_plot_returns_an_axes_with_the_map_path_markers_legend_and_scale_bar(small_map) -> None:
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection
    from matplotlib.image import AxesImage
    from mpl_toolkits.axes_grid1.anchored_artists import AnchoredSizeBar

    path = _path(small_map)
    fig, given = plt.subplots()
    ax = agronav.plot(small_map, path=path, start=path[0], goal=path[-1], via=[[5.0, 2.0]],
                      ax=given, title="rows")
    assert ax is given
    images = [a for a in ax.get_children() if isinstance(a, AxesImage)]
    array = images[0].get_array() if len(images) == 1 else None
    assert array is not None and array.shape[:2] == small_map.cost.data.shape
    legend = ax.get_legend()
    assert legend is not None
    labels = [t.get_text() for t in legend.get_texts()]
    for want in ("free", "lethal / inscribed", "unknown", "trunk", "tree row",
                 "graph: corridor edge", "path", "start (arrow: heading)",
                 "goal (arrow: heading)", "via point"):
        assert want in labels, labels
    assert any(isinstance(a, LineCollection) for a in ax.collections)
    assert any(isinstance(a, AnchoredSizeBar) for a in ax.artists)
    length = np.hypot(*np.diff(path[:, :2], axis=0).T).sum()
    assert ax.get_title() == f"rows, route {length:.1f} m"
    assert ax.get_xlabel() == "x [m]"
    plt.close(fig)
    fresh = agronav.plot(small_map, legend=False, scale_bar=False)
    assert fresh.get_legend() is None and not fresh.artists
    plt.close(fresh.figure)


def test_plot_without_matplotlib_says_how_to_install_it(small_map, monkeypatch) -> None:
    import sys

    monkeypatch.setitem(sys.modules, "matplotlib.pyplot", None)  # import fails as if missing
    with pytest.raises(ImportError, match=r"agronav\.plot needs matplotlib: pip install"):
        agronav.plot(small_map)
