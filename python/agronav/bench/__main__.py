# SPDX-License-Identifier: Apache-2.0
"""``python -m agronav.bench table1 [--plots DIR] [--markdown FILE] [--quick]`` and
``python -m agronav.bench slam [--seeds N] [--markdown FILE]``."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .table1 import Settings, run_table1

BEGIN = "<!-- table1:begin (python -m agronav.bench table1 --readme README.md) -->"
END = "<!-- table1:end -->"


def replace_marked(path: Path, text: str) -> None:
    """Replaces what lies between the table1 markers of a file with ``text``."""
    doc = path.read_text(encoding="utf-8")
    if BEGIN not in doc or END not in doc:
        raise SystemExit(f"--readme: {path} has no '{BEGIN}' ... '{END}' markers")
    head, rest = doc.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    path.write_text(f"{head}{BEGIN}\n{text}\n{END}{tail}", encoding="utf-8")


def run_slam(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    from .slam import run_sweep

    if args.seeds < 1:
        parser.error("--seeds: must be at least 1")
    report = run_sweep(args.seeds, log=lambda s: print(s, file=sys.stderr, flush=True))
    print(report.markdown)
    print(f"(total {report.seconds:.0f} s)", file=sys.stderr)
    if args.markdown:
        Path(args.markdown).write_text(report.markdown + "\n", encoding="utf-8")
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m agronav.bench", description="agronav benchmarks (the AGRO-Nav paper)"
    )
    sub = parser.add_subparsers(dest="command", required=True)
    t1 = sub.add_parser("table1", help="reproduce and extend Table I of the paper")
    t1.add_argument("--plots", metavar="DIR", help="write the figures (PNG) into DIR")
    t1.add_argument("--markdown", metavar="FILE", help="write the tables (Markdown) to FILE")
    t1.add_argument(
        "--quick",
        action="store_true",
        help="a small orchard, two routes, two densities: a smoke test of the whole run",
    )
    t1.add_argument(
        "--readme",
        metavar="FILE",
        help="replace the tables between the table1 markers of FILE (the README's Results)",
    )
    t1.add_argument(
        "--figure", metavar="PNG", help="write the README figure (the paper's Fig. 5 layout)"
    )
    t1.add_argument(
        "--robot-radius",
        type=float,
        default=None,
        metavar="M",
        help="block cells nearer than M to an obstacle for every planner (default 0: Nav2's "
        "lethal cells only)",
    )
    t1.add_argument(
        "--repeats",
        type=int,
        default=None,
        help="timing repetitions in the paper settings (default 10)",
    )
    sl = sub.add_parser("slam", help="trunk detection on SLAM-density clouds, and their realism")
    sl.add_argument("--seeds", type=int, default=20, help="seeds per preset x ground density")
    sl.add_argument("--markdown", metavar="FILE", help="write the tables (Markdown) to FILE")
    args = parser.parse_args(argv)

    if args.command == "slam":
        return run_slam(args, parser)
    settings = Settings.quick() if args.quick else Settings()
    if args.repeats is not None:
        if args.repeats < 1:
            parser.error("--repeats: must be at least 1")
        settings.repeats = args.repeats
    if args.robot_radius is not None:
        settings.robot_radius_m = args.robot_radius
    report = run_table1(settings, log=lambda s: print(s, file=sys.stderr, flush=True))
    print(report.markdown)
    print(f"(total {report.seconds:.0f} s)", file=sys.stderr)
    if args.markdown:
        Path(args.markdown).write_text(report.markdown + "\n", encoding="utf-8")
    if args.readme:
        replace_marked(Path(args.readme), report.markdown)
    if args.figure:
        from .plots import fig5

        first = next(iter(report.scenes))
        Path(args.figure).parent.mkdir(parents=True, exist_ok=True)
        fig5(report.scenes[first], report.runs[first], Path(args.figure))
    if args.plots:
        from .plots import write_plots

        for p in write_plots(report, args.plots):
            print(f"wrote {p}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
