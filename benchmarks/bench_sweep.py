"""The compiled moving-load sweep alone, in-process: every sweep a check (or a line's
bridge) runs, moving loads, both mass variants, every train, each timed best of --repeat,
summed. A benchmark, not a test: it prints seconds (docs/performance.md, "Four speeds at a
time"). Run it beside another build with PYTHONPATH=<that tree>/src to compare back to back.

    python benchmarks/bench_sweep.py B0001 B0020 config/checks/two_track_25m.yaml
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from bench_recursion import check_sweeps  # benchmarks/, the script's own folder

from trainbridge.envelope import moving_sweep
from trainbridge.eurocode import rules
from trainbridge.eurocode.checkfile import load_check
from trainbridge.eurocode.line import check_of, read_line

ROOT = Path(__file__).resolve().parents[1]


def sweep_seconds(check, repeat: int) -> tuple[float, int]:
    """The sum over the check's sweeps of each one's best time (s), and the passages."""
    total, passages = 0.0, 0
    for deck, train, speeds in check_sweeps(check):
        best = float("inf")
        for _ in range(repeat):
            start = time.perf_counter()
            moving_sweep(deck, train, speeds, check.dt, recursion=rules.CHECK_RECURSION,
                         crossings=rules.CHECK_CROSSINGS)  # fmt: skip
            best = min(best, time.perf_counter() - start)
        total += best
        passages += speeds.size
    return total, passages


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("targets", nargs="+", help="a check file, or a bridge id of --line")
    parser.add_argument("--line", default=str(ROOT / "config/lines/example.yaml"))
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    line = None
    for target in args.targets:
        if target.endswith((".yaml", ".yml")):
            check = load_check(target)
        else:
            line = line or read_line(args.line, quiet=True)
            check = check_of(line, line.row(target))
        seconds, passages = sweep_seconds(check, args.repeat)
        print(f"{target}: {seconds:.3f} s for {passages} passages "
              f"({1e3 * seconds / passages:.3f} ms each; best of {args.repeat} per sweep)",
              flush=True)  # fmt: skip


if __name__ == "__main__":
    main()
