# SPDX-License-Identifier: Apache-2.0
"""``python -m agronav.bench table1 [--plots DIR] [--markdown FILE] [--quick]``."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .table1 import Settings, run_table1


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
        "--repeats",
        type=int,
        default=None,
        help="timing repetitions in the paper settings (default 10)",
    )
    args = parser.parse_args(argv)

    settings = Settings.quick() if args.quick else Settings()
    if args.repeats is not None:
        if args.repeats < 1:
            parser.error("--repeats: must be at least 1")
        settings.repeats = args.repeats
    report = run_table1(settings, log=lambda s: print(s, file=sys.stderr, flush=True))
    print(report.markdown)
    print(f"(total {report.seconds:.0f} s)", file=sys.stderr)
    if args.markdown:
        Path(args.markdown).write_text(report.markdown + "\n", encoding="utf-8")
    if args.plots:
        from .plots import write_plots

        for p in write_plots(report, args.plots):
            print(f"wrote {p}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
