"""What the line benchmarks (bench_line_accuracy.py, bench_speed_grid.py) share: their
command line, a line's bridges to run over."""

from __future__ import annotations

import argparse
import os
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def line_arguments(description: str,
                   step: float | None = None) -> tuple[argparse.Namespace, list[str]]:  # fmt: skip
    """(--line, --results, --jobs, --bridges, and --step (km/h) where a default `step` is
    given, parsed; the bridges' ids, every one of the line unless --bridges names some).
    One BLAS thread per worker."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--line", default=str(ROOT / "config" / "lines" / "example.yaml"))
    parser.add_argument("--results", default=str(ROOT / "results"))
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--bridges", default="", help="ids, comma-separated (default: all)")
    if step is not None:
        parser.add_argument("--step", type=float, default=step, help="km/h")
    args = parser.parse_args()
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    from trainbridge.eurocode.line.linefile import read_line

    ids = args.bridges.split(",") if args.bridges else [r.id for r in read_line(
        args.line, quiet=True).rows]  # fmt: skip
    return args, ids
