"""The fast path's step of each mode (issue 37, method 1): Newmark's average acceleration
against the exact recursion for a load linear between steps (integrator.modal_recursion),
on the example checks' decks. A benchmark, not a test: it prints the accuracy and the
convergence tables of docs/performance.md ("The exact modal recursion").

For every example check (config/checks/*.yaml), both mass variants, every train of the
check as moving loads over the check's design speeds (1 km/h), the envelope peaks per
(train, effect, section): u_max, a_deck_max, the sections' moment and shear extremes, the
support reactions and, on a deck with torsion, the twist; the reference is the exact
recursion at the check's step / REFINE (its own convergence is printed beside it: the
Newmark recursion at the check's step / REFINE / 2 against it). Errors are signed,
(value - reference) / |reference|, on the magnitude (< 0: below the reference, the unsafe
side); effects smaller than 1 % of their group's largest are left out (a near-zero value's
relative error says nothing).

    python benchmarks/bench_recursion.py [--checks short_15m,span_7_5m] [--factors 1,2,3]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from trainbridge.envelope import moving_sweep
from trainbridge.eurocode.checkfile import load_check
from trainbridge.eurocode.jobs import variant_deck
from trainbridge.parameters import kmh_to_ms

ROOT = Path(__file__).resolve().parents[1]
REFINE = 4
GROUPS = {
    "u": ("u_max",),
    "a": ("a_deck_max",),
    "M": ("bending_moment_max", "bending_moment_min"),
    "V": ("shear_force_max", "shear_force_min"),
    "R": ("support_reaction_max", "support_reaction_min"),
    "T": ("twist_max", "twist_min"),
}


def check_sweeps(check):
    """Every moving-load sweep a check runs: (deck, train, speeds in m/s) per mass variant,
    track (a deck with torsion loads each in turn) and train."""
    for variant in check.variants:
        decks = variant_deck(check, variant)
        for deck in decks if isinstance(decks, tuple) else (decks,):
            for label in check.train_labels:
                train = check.train(label)
                yield deck, train, kmh_to_ms(check.speeds(deck.bridge, train, "moving"))


def peaks(check, recursion: str, dt: float,
          crossings: bool = True) -> tuple[dict[str, np.ndarray], float]:  # fmt: skip
    """The envelope peaks (group -> flat array over variants, tracks, trains, effects and
    sections) and the kernel's wall time (s, one thread)."""
    out = {g: [] for g in GROUPS}
    elapsed = 0.0
    for deck, train, speeds in check_sweeps(check):
        start = time.perf_counter()
        result = moving_sweep(deck, train, speeds, dt, recursion=recursion, crossings=crossings)
        elapsed += time.perf_counter() - start
        for group, keys in GROUPS.items():
            for key in keys:
                if key in result:
                    values = np.abs(np.asarray(result[key]))
                    out[group].append(values.max(axis=0).reshape(-1))
    return {g: np.concatenate(v) for g, v in out.items() if v}, elapsed


def errors(values: dict, reference: dict) -> dict[str, tuple[float, float]]:
    """Per group: the smallest and largest signed relative error over its effects."""
    found = {}
    for group, ref in reference.items():
        keep = ref > 0.01 * ref.max()
        if not keep.any():
            continue
        err = (values[group][keep] - ref[keep]) / ref[keep]
        found[group] = (float(err.min()), float(err.max()))
    return found


def cell(pair) -> str:
    return f"{100 * pair[0]:+.3f} / {100 * pair[1]:+.3f}" if pair else "—"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--checks", default="liu2009_34m,short_15m,span_7_5m,two_span_2x20,"
                        "two_track_25m")  # fmt: skip
    parser.add_argument("--factors", default="1,2,3", help="steps: the check's x these")
    args = parser.parse_args()
    factors = [float(f) for f in args.factors.split(",")]
    print("errors in % (smallest / largest; < 0 below the reference, the unsafe side);")
    print(f"reference: the exact recursion at the check's step / {REFINE}\n")
    print("| check | step | recursion | kernel s | " + " | ".join(GROUPS) + " |")
    print("|---|---:|---|---:|" + "---|" * len(GROUPS))
    for name in args.checks.split(","):
        check = load_check(ROOT / "config" / "checks" / f"{name}.yaml")
        dt = check.dt
        reference, _ = peaks(check, "exact", dt / REFINE)
        rows = [("newmark", dt / REFINE / 2, True)]
        rows += [("newmark", dt, False), ("exact", dt, False), ("exact", dt, True)]
        rows += [("exact", dt * f, True) for f in factors if f != 1]
        for kind, step, cross in rows:
            values, seconds = peaks(check, kind, step, cross)
            kind = f"{kind}{', crossings' if cross else ''}"
            found = errors(values, reference)
            cells = " | ".join(cell(found.get(g)) for g in GROUPS)
            print(f"| {name} | {1e3 * step:.4g} ms | {kind} | {seconds:.2f} | {cells} |",
                  flush=True)  # fmt: skip


if __name__ == "__main__":
    main()
