"""How far a line's envelope peaks, at the check's step, are from the same passages at a
quarter of it (issue 37's accuracy bars on decks beyond the example checks). A benchmark,
not a test: it prints the tables of docs/performance.md ("The example line's peaks against
a quarter of the step").

For every bridge of a line (run `snakemake --cores 2 lines` first: it reads each bridge's
envelope files), both mass variants and every train: the speeds where any effect of the
train peaks (u, the deck acceleration, each section's moment and shear, each support's
reaction) and every speed whose deck acceleration lies within 2 % of the limit are run
again with the exact recursion and the crossings at a quarter of the check's step (the
reference). Printed: per bridge, the largest shortfall of each group (signed, %, < 0 below
the reference: the unsafe side; effects under 1 % of their largest left out); the same by
the step's samples per period of f_max; every speed whose deck-acceleration verdict
differs from the reference's; and whether any permissible speed by the deck acceleration
(EN 1991-2 6.4.6.2 read backwards) moves with them.

    python benchmarks/bench_line_accuracy.py [--line config/lines/example.yaml] [--jobs 2]
"""

from __future__ import annotations

import argparse
import multiprocessing
import os
import warnings
from functools import partial
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
GROUPS = {
    "u": ("u_max",),
    "a": ("a_deck_max",),
    "M": ("bending_moment_max", "bending_moment_min"),
    "V": ("shear_force_max", "shear_force_min", "support_reaction_max", "support_reaction_min"),
}
#: the lower edges of the bins of samples per period of f_max
EDGES = (10, 12, 15, 20, 25, 30)
NEAR = 0.02  # deck accelerations within 2 % of the limit are run again


def bridge_errors(bid: str, line_path: str, results: str) -> dict:
    """One bridge: its f_max, step, each group's largest shortfall (%), the deck
    acceleration's verdicts that differ from the reference's and the permissible speed by
    the deck acceleration with and without them (km/h)."""
    import pandas as pd
    import xarray as xr

    from trainbridge.envelope import moving_sweep
    from trainbridge.eurocode import rules
    from trainbridge.eurocode.jobs import variant_deck
    from trainbridge.eurocode.line.bridges import check_of
    from trainbridge.eurocode.line.linefile import read_line
    from trainbridge.parameters import kmh_to_ms

    warnings.simplefilter("ignore", RuntimeWarning)
    line = read_line(line_path, quiet=True)
    check = check_of(line, line.row(bid))
    folder = Path(results) / "lines" / line.name / "bridges" / bid
    summary = pd.read_csv(folder / "summary.csv")
    deck_row = summary[summary.criterion.str.startswith("peak deck acceleration, ")]
    limit = float(deck_row.limit.iloc[0])
    worst = dict.fromkeys(GROUPS, 0.0)
    flips, permissible, permissible_ref = [], [], []
    for variant in check.variants:
        deck = variant_deck(check, variant)
        if isinstance(deck, tuple):  # a deck with torsion: each track in turn, not read here
            return {"id": bid, "skipped": "a deck with torsion"}
        for label in check.train_labels:
            with xr.open_dataset(folder / "envelopes" / variant / f"{label}.nc") as ds:
                ds = ds.sel(model="moving").isel(train=0).load()
            speeds = ds.speed_kmh.values
            values = {}
            pick = set()
            for keys in GROUPS.values():
                for key in keys:
                    if key in ds:
                        v = np.abs(ds[key].values).reshape(len(speeds), -1)
                        values[key] = v
                        pick.update(int(i) for i in np.argmax(v, axis=0))
            a = values["a_deck_max"][:, 0]
            pick.update(int(i) for i in np.flatnonzero(np.abs(a / limit - 1) < NEAR))
            pick = sorted(pick)
            ref = moving_sweep(deck, check.train(label), kmh_to_ms(speeds[pick]), check.dt / 4,
                               recursion="exact", crossings=True)  # fmt: skip
            for group, keys in GROUPS.items():
                for key in keys:
                    if key not in values:
                        continue
                    r = np.abs(np.asarray(ref[key])).reshape(len(pick), -1)
                    keep = r > 0.01 * values[key].max()
                    if keep.any():
                        err = (values[key][pick][keep] - r[keep]) / r[keep]
                        worst[group] = min(worst[group], 100 * float(err.min()))
            a_ref = np.abs(np.asarray(ref["a_deck_max"])).reshape(len(pick), -1)[:, 0]
            passes, passes_ref = a < limit, (a < limit).copy()
            for j, i in enumerate(pick):
                passes_ref[i] = a_ref[j] < limit
                if passes[i] != passes_ref[i]:
                    flips.append(f"{variant} {label} {speeds[i]:g} km/h: {a[i]:.4f} "
                                 f"against {a_ref[j]:.4f} m/s2")  # fmt: skip
            permissible.append(rules.permissible_line_speed(speeds, passes))
            permissible_ref.append(rules.permissible_line_speed(speeds, passes_ref))
    f_max = max(check.bridge(v).cutoff_frequency for v in check.variants)
    return {"id": bid, "spans": line.row(bid).spans, "f_max": f_max, "dt": check.dt,
            "samples": 1.0 / (f_max * check.dt), **worst, "flips": flips,
            "permissible": min(permissible), "permissible_ref": min(permissible_ref)}  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--line", default=str(ROOT / "config" / "lines" / "example.yaml"))
    parser.add_argument("--results", default=str(ROOT / "results"))
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--bridges", default="", help="ids, comma-separated (default: all)")
    args = parser.parse_args()
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    from trainbridge.eurocode.line.linefile import read_line

    ids = args.bridges.split(",") if args.bridges else [r.id for r in read_line(
        args.line, quiet=True).rows]  # fmt: skip
    work = partial(bridge_errors, line_path=args.line, results=args.results)
    with multiprocessing.get_context("spawn").Pool(args.jobs) as pool:
        rows = []
        for row in pool.imap(work, ids):
            rows.append(row)
            if "skipped" in row:
                print(f"{row['id']}: skipped ({row['skipped']})", flush=True)
                continue
            print(f"{row['id']} spans {row['spans']} f_max {row['f_max']:.1f} Hz, "
                  f"dt {1e3 * row['dt']:.3g} ms ({row['samples']:.1f} a period): "
                  + " ".join(f"{g} {row[g]:+.2f}" for g in GROUPS)
                  + (f"; verdicts differ: {'; '.join(row['flips'])}" if row["flips"] else ""),
                  flush=True)  # fmt: skip
    rows = [r for r in rows if "skipped" not in r]
    print(f"\n{len(rows)} decks; beyond the bars (u 0.2 %, a, M, V 0.5 %): "
          + ", ".join(f"{g} {sum(r[g] < -(0.2 if g == 'u' else 0.5) for r in rows)}"
                      for g in GROUPS))  # fmt: skip
    print("\n| samples a period of f_max | decks | " + " | ".join(GROUPS) + " |")
    print("|---|---:|" + "---:|" * len(GROUPS))
    bounds = [*EDGES[1:], np.inf]
    for lo, hi in zip(EDGES, bounds, strict=True):
        sel = [r for r in rows if lo <= r["samples"] < hi]
        if sel:
            cells = " | ".join(f"{min(r[g] for r in sel):+.2f}" for g in GROUPS)
            print(f"| {lo} to {hi:g} | {len(sel)} | {cells} |")
    print("\nthe same, every deck with at least as many samples (the bound for that many):")
    for lo in EDGES:
        sel = [r for r in rows if r["samples"] >= lo]
        if sel:
            print(f"  >= {lo}: " + ", ".join(f"{g} {min(r[g] for r in sel):+.2f}" for g in GROUPS))
    flips = sum(len(r["flips"]) for r in rows)
    moved = [r for r in rows if not (r["permissible"] == r["permissible_ref"] or (
        np.isnan(r["permissible"]) and np.isnan(r["permissible_ref"])))]  # fmt: skip
    print(f"\ndeck-acceleration verdicts that differ from the reference: {flips} speeds on "
          f"{sum(bool(r['flips']) for r in rows)} decks; permissible speeds by the deck "
          f"acceleration that move with them: {len(moved)}")  # fmt: skip
    for r in moved:
        print(f"  {r['id']}: {r['permissible']} -> {r['permissible_ref']} km/h")


if __name__ == "__main__":
    main()
