# SPDX-License-Identifier: Apache-2.0
"""Replacing a map directory is atomic: `agronav_plan map` is killed (SIGKILL, injected by strace)
at every file-system call of its save — each mkdir, openat of the new files, write, rename,
unlink and rmdir — and after every kill MAPDIR holds the old map or the new one, complete and
loadable. The next successful save leaves no temporary behind.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]
SAVE_CALLS = ["mkdir", "openat", "write", "rename", "renameat", "renameat2", "unlink",
              "unlinkat", "rmdir"]


def cli() -> Path:
    for exe in (ROOT / "build" / "agronav_plan", ROOT / "install" / "bin" / "agronav_plan"):
        if exe.is_file():
            return exe
    pytest.skip("agronav_plan is not built in ./build nor installed in ./install")


def strace() -> str:
    exe = shutil.which("strace")
    if exe is None:
        if os.environ.get("AGRONAV_REQUIRE_STRACE") == "1":
            pytest.fail("strace is not installed (apt-get install strace)")
        pytest.skip("strace is not installed")
    return exe


def trees_csv(path: Path, rows: int) -> Path:
    path.write_text("x,y,radius\n" + "".join(
        f"{2.0 * i:.1f},{4.0 * r:.1f},0.1\n" for r in range(rows) for i in range(10)))
    return path


def map_cmd(csv: Path, mapdir: Path) -> list[str]:
    return [str(cli()), "map", str(csv), "-o", str(mapdir), "-q"]


def trunks_of(mapdir: Path) -> int | None:
    """The trunk count of the complete map at `mapdir`, None when there is none."""
    yaml = mapdir / "agronav.yaml"
    if not mapdir.is_dir() or not yaml.is_file():
        return None
    m = re.search(r"^  trunks: (\d+)$", yaml.read_text(), re.MULTILINE)
    return int(m.group(1)) if m else None


def call_counts(cmd: list[str], tmp: Path, marker: str) -> dict[str, tuple[int, int]]:
    """For each save call: (first, last) invocation numbers from the first one touching `marker`
    (library loading opens hundreds of files before the save starts)."""
    log = tmp / "trace.log"
    subprocess.run([strace(), "-f", "-qq", "-o", str(log), "-e", "trace=" + ",".join(SAVE_CALLS)]
                   + cmd, check=True, capture_output=True)
    seen: dict[str, int] = {}
    first: dict[str, int] = {}
    for line in log.read_text().splitlines():
        m = re.match(r"\d+\s+(\w+)\(", line)
        if not m or m.group(1) not in SAVE_CALLS:
            continue
        name = m.group(1)
        seen[name] = seen.get(name, 0) + 1
        if name not in first and (marker in line or name == "write" and first):
            first[name] = seen[name]
    return {n: (first.get(n, 1), seen[n]) for n in seen}


def killed_run(cmd: list[str], call: str, n: int, extra: list[str] | None = None) -> int:
    r = subprocess.run([strace(), "-f", "-qq", "-o", "/dev/null", *(extra or []),
                        "-e", f"inject={call}:signal=SIGKILL:when={n}"] + cmd,
                       capture_output=True, timeout=60)
    return r.returncode


def loadable(mapdir: Path, what: str) -> None:
    try:
        import agronav  # noqa: PLC0415
    except ImportError:
        r = subprocess.run([str(cli()), "plan", str(mapdir), "--start", "5,2,0", "--goal",
                            "13,10,0"], capture_output=True, text=True)
        assert r.returncode == 0, f"{what}: {r.stderr}"
        return
    agronav.load_map(mapdir)


def stale(mapdir: Path) -> list[str]:
    return sorted(p.name for p in mapdir.parent.iterdir()
                  if p.name.startswith("." + mapdir.name + "."))


def kill_everywhere(tmp: Path, replace: bool, extra: list[str] | None = None) -> int:
    old_csv, new_csv = trees_csv(tmp / "old.csv", 5), trees_csv(tmp / "new.csv", 6)
    mapdir = tmp / "orchard"
    if replace:
        subprocess.run(map_cmd(old_csv, mapdir), check=True, capture_output=True)
    expected = {50, 60} if replace else {None, 60}
    probe = tmp / "probe"
    if replace:
        subprocess.run(map_cmd(old_csv, probe), check=True, capture_output=True)
    counts = call_counts(map_cmd(new_csv, probe), tmp, ".probe")
    kills = 0
    for call, (first, last) in counts.items():
        if extra and call == "renameat2":
            continue  # made to fail with EINVAL
        for n in range(first, last + 1):
            if replace and trunks_of(mapdir) != 50:  # start every kill from the old map
                shutil.rmtree(mapdir, ignore_errors=True)
                subprocess.run(map_cmd(old_csv, mapdir), check=True, capture_output=True)
            if not replace:
                shutil.rmtree(mapdir, ignore_errors=True)
            killed_run(map_cmd(new_csv, mapdir), call, n, extra)
            kills += 1
            if extra:  # the fallback without RENAME_EXCHANGE: load_map repairs a kill
                import agronav  # noqa: PLC0415

                agronav.load_map(mapdir)
            got = trunks_of(mapdir)
            assert got in expected, f"kill at {call} #{n}: MAPDIR holds {got}"
            if got is not None:
                loadable(mapdir, f"kill at {call} #{n}")
    subprocess.run(map_cmd(new_csv, mapdir), check=True, capture_output=True)
    assert trunks_of(mapdir) == 60
    assert stale(mapdir) == []
    print(f"{kills} kills ({'replacing' if replace else 'first save'}"
          f"{', without RENAME_EXCHANGE' if extra else ''}): MAPDIR complete after each")
    return kills


def test_a_kill_anywhere_in_a_replacement_leaves_the_old_or_the_new_map(tmp_path: Path) -> None:
    assert kill_everywhere(tmp_path, replace=True) >= 40


def test_a_kill_anywhere_in_a_first_save_leaves_no_map_or_the_whole_map(tmp_path: Path) -> None:
    assert kill_everywhere(tmp_path, replace=False) >= 20


def test_without_rename_exchange_the_next_load_repairs_a_kill(tmp_path: Path) -> None:
    pytest.importorskip("agronav")
    # renameat2 fails as on a file system without RENAME_EXCHANGE: the two-rename fallback.
    assert kill_everywhere(tmp_path, replace=True,
                           extra=["-e", "inject=renameat2:error=EINVAL"]) >= 40
