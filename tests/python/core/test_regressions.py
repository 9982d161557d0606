# SPDX-License-Identifier: Apache-2.0
"""The regression corpus (tests/fuzz/corpus/regressions): malformed inputs that once crashed
agronav, allocated what their header claimed, or failed with a message naming no file.

Each one must end `agronav_plan` with exit 1 or 2 and one line on stderr naming the file, under a
4 GB address-space limit and within 30 s, and make the Python API raise ValueError (nothing
else). The corpus is built by tests/fuzz/make_regressions.py; crashers found by the fuzz targets
are kept beside it, one subdirectory per target.
"""

from __future__ import annotations

import json
import os
import resource
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]
CORPUS = ROOT / "tests" / "fuzz" / "corpus" / "regressions"
ADDRESS_SPACE = 4 << 30  # bytes
TIMEOUT_S = 30

# Fuzz-target crashers: subdirectory → the corpus kind whose command reads them.
FUZZ_KINDS = {"fuzz_pcd": "cloud", "fuzz_ply": "cloud", "fuzz_tree_csv": "trees",
              "fuzz_geojson": "lines", "fuzz_config": "config", "fuzz_tmap": "tmap"}


def cli_path() -> Path:
    env = os.environ.get("AGRONAV_CLI")
    candidates = [Path(env)] if env else []
    candidates += [ROOT / "build" / "agronav_plan", ROOT / "install" / "bin" / "agronav_plan"]
    for exe in candidates:
        if exe.is_file():
            return exe
    pytest.skip("agronav_plan is not built in ./build nor installed in ./install")


def limit_address_space() -> None:
    resource.setrlimit(resource.RLIMIT_AS, (ADDRESS_SPACE, ADDRESS_SPACE))


def run(args: list[str]) -> subprocess.CompletedProcess:
    return subprocess.run(args, capture_output=True, text=True, timeout=TIMEOUT_S,
                          preexec_fn=limit_address_space)


def cases(kind: str) -> list[Path]:
    found = sorted((CORPUS / kind).iterdir()) if (CORPUS / kind).is_dir() else []
    for target, k in FUZZ_KINDS.items():
        if k == kind and (CORPUS / target).is_dir():
            found += sorted(p for p in (CORPUS / target).iterdir() if p.is_file())
    return found


def fuzz_cloud_path(p: Path, tmp: Path) -> Path:
    """A fuzz crasher has no extension: give it the one its target reads."""
    if p.parent.name in ("fuzz_pcd", "fuzz_ply"):
        q = tmp / (p.name + (".pcd" if p.parent.name == "fuzz_pcd" else ".ply"))
        shutil.copyfile(p, q)
        return q
    return p


def expect_clean_failure(result: subprocess.CompletedProcess, names: list[str]) -> None:
    assert result.returncode in (1, 2), (result.returncode, result.stderr)
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert any(n in lines[0] for n in names), (names, lines[0])


GOOD_TREES = "x,y,radius\n" + "".join(
    f"{2.0 * i:.1f},{4.0 * r:.1f},0.1\n" for r in range(5) for i in range(10))
START, GOAL = "5,2,0", "13,10,0"


@pytest.fixture(scope="module")
def good(tmp_path_factory) -> dict[str, Path]:
    """A good tree CSV and the map directory built from it."""
    d = tmp_path_factory.mktemp("good")
    (d / "trees.csv").write_text(GOOD_TREES)
    r = run([str(cli_path()), "map", str(d / "trees.csv"), "-o", str(d / "map"), "-q"])
    assert r.returncode == 0, r.stderr
    r = run([str(cli_path()), "plan", str(d / "map"), "--start", START, "--goal", GOAL])
    assert r.returncode == 0, r.stderr
    return {"trees": d / "trees.csv", "map": d / "map"}


def broken_map(good_map: Path, case: Path, tmp: Path) -> Path:
    out = tmp / case.name
    shutil.copytree(good_map, out)
    for f in case.iterdir():
        shutil.copyfile(f, out / f.name)
    return out


@pytest.mark.parametrize("case", cases("cloud"), ids=lambda p: f"{p.parent.name}/{p.name}")
def test_cloud(case: Path, tmp_path: Path) -> None:
    path = fuzz_cloud_path(case, tmp_path)
    cli = str(cli_path())
    expect_clean_failure(run([cli, "info", str(path)]), [path.name])
    expect_clean_failure(run([cli, "map", str(path), "-o", str(tmp_path / "m"), "-q",
                              "--input-kind", "cloud"]), [path.name])


@pytest.mark.parametrize("case", cases("nav2"), ids=lambda p: p.name)
def test_nav2(case: Path, tmp_path: Path) -> None:
    cli = str(cli_path())
    yaml = case / "map.yaml"
    expect_clean_failure(run([cli, "info", str(yaml)]), [case.name])
    expect_clean_failure(run([cli, "map", str(yaml), "-o", str(tmp_path / "m"), "-q"]),
                         [case.name])


@pytest.mark.parametrize("kind", ["trees", "lines", "tmap"])
def test_trees_lines_and_tmaps(kind: str, tmp_path: Path) -> None:
    cli = str(cli_path())
    input_kind = kind
    for case in cases(kind):
        expect_clean_failure(run([cli, "map", str(case), "-o", str(tmp_path / "m"), "-q",
                                  "--input-kind", input_kind]), [case.name])


def test_configs(good: dict[str, Path], tmp_path: Path) -> None:
    cli = str(cli_path())
    for case in cases("config"):
        expect_clean_failure(run([cli, "map", str(good["trees"]), "--config", str(case), "-o",
                                  str(tmp_path / "m"), "-q"]), [case.name])


@pytest.mark.parametrize("case", cases("mapdir"), ids=lambda p: p.name)
def test_map_directories(case: Path, good: dict[str, Path], tmp_path: Path) -> None:
    mapdir = broken_map(good["map"], case, tmp_path)
    names = [f.name for f in case.iterdir()]
    r = run([str(cli_path()), "plan", str(mapdir), "--start", START, "--goal", GOAL])
    expect_clean_failure(r, names)
    assert case.name in r.stderr


PYTHON_CHECK = r"""
import json, sys
import agronav
calls = {
    "cloud": [agronav.read_cloud, agronav.inspect_cloud],
    "nav2": [agronav.read_nav2_map],
    "trees": [agronav.read_tree_csv],
    "lines": [agronav.read_tree_lines_geojson],
    "tmap": [agronav.read_tmap],
    "config": [agronav.load_map_config],
    "mapdir": [agronav.load_map],
}
bad = []
for kind, path in json.load(sys.stdin):
    for f in calls[kind]:
        try:
            f(path)
            bad.append([path, f.__name__, "no exception"])
        except ValueError as e:
            if path.split("/")[-1] not in str(e) and path.split("/")[-2] not in str(e):
                bad.append([path, f.__name__, "ValueError naming no file: " + str(e)])
        except BaseException as e:
            bad.append([path, f.__name__, type(e).__name__ + ": " + str(e)])
print(json.dumps(bad))
"""


def test_python_raises_only_value_error(good: dict[str, Path], tmp_path: Path) -> None:
    pytest.importorskip("agronav")
    todo = []
    for kind in ("cloud", "trees", "lines", "tmap", "config"):
        todo += [[kind, str(fuzz_cloud_path(p, tmp_path))] for p in cases(kind)]
    todo += [["nav2", str(p / "map.yaml")] for p in cases("nav2")]
    todo += [["mapdir", str(broken_map(good["map"], p, tmp_path))] for p in cases("mapdir")]
    r = subprocess.run([sys.executable, "-c", PYTHON_CHECK], input=json.dumps(todo),
                       capture_output=True, text=True, timeout=10 * TIMEOUT_S,
                       preexec_fn=limit_address_space, env={**os.environ})
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout) == []
