"""How far a line's envelope peaks, at the check's step, are from the same passages at a
quarter of it (issue 37's accuracy bars on decks beyond the example checks). A benchmark,
not a test: it prints the tables of docs/performance.md ("The example line's peaks against
a quarter of the step").

For every bridge of a line (run `snakemake --cores 2 lines` first: it reads each bridge's
envelope files), both mass variants and every train: the speeds where any effect of the
train peaks (u, the deck acceleration, each section's moment and shear, each support's
reaction) and every speed whose deck acceleration lies within 2 % of the limit are run
again with the exact recursion and the crossings at a quarter of the check's step (the
reference), or at a quarter of the finer step the check ran the passage again at
(`passage_dt`). Printed: per bridge, the largest shortfall of each group (signed, %, < 0
below the reference: the unsafe side; effects under 1 % of their largest left out), of the
passages read at the check's step and, apart, of those it ran again; the same by the
step's samples per period of f_max; each train's design values of EN 1991-2 6.4.6.5(3)
that its dynamic effect governs (at or above Phi x alpha x LM71 or SW/0; the largest over
the speeds run again) against the reference's, and those read more than 0.5 % low; every
speed whose deck-acceleration verdict differs from the reference's; and whether any
permissible speed by the deck acceleration (EN 1991-2 6.4.6.2 read backwards) moves with them.

    python benchmarks/bench_line_accuracy.py [--line config/lines/example.yaml] [--jobs 2]
"""

from __future__ import annotations

import multiprocessing
import warnings
from functools import partial
from pathlib import Path

import numpy as np
from _line_bench import line_arguments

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

    from trainbridge.envelope import REFINE_STEPS, moving_sweep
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
    worst_fine = dict.fromkeys(GROUPS, 0.0)
    flips, permissible, permissible_ref, missed = [], [], [], []
    n_fine = n_design = 0
    design_low = 0.0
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
            pick = np.array(sorted(pick))
            # each passage against a step REFINE_STEPS times finer than its own: a quarter
            # of the check's, or of the finer step it ran at again (`passage_dt`)
            own = (ds.passage_dt.values[pick] if "passage_dt" in ds
                   else np.full(pick.size, check.dt))  # fmt: skip
            fine = own < check.dt
            n_fine += int(fine.sum())
            ref = {}
            for step in np.unique(own):
                part = own == step
                got = moving_sweep(deck, check.train(label), kmh_to_ms(speeds[pick[part]]),
                                   step / REFINE_STEPS, recursion="exact",
                                   crossings=True)  # fmt: skip
                for key, v in got.items():
                    if key.endswith("_static"):  # the train's, not per speed
                        continue
                    full = ref.setdefault(key, np.zeros((pick.size, *np.shape(v)[1:])))
                    full[part] = v
            static_share = rules.irregularity_share(ds.attrs["track_maintenance"]) * ds.attrs[
                "phi_pp"]  # fmt: skip
            for group, keys in GROUPS.items():
                for key in keys:
                    if key not in values:
                        continue
                    r = np.abs(np.asarray(ref[key])).reshape(len(pick), -1)
                    keep = r > 0.01 * values[key].max()
                    err = np.where(keep, (values[key][pick] - r) / np.where(keep, r, 1.0), 0.0)
                    for part, into in ((~fine, worst), (fine, worst_fine)):
                        if (keep & part[:, None]).any():
                            into[group] = min(into[group], 100 * float(err[part].min()))
                    if group in ("M", "V"):  # a design value read low where it governs
                        sign = -1.0 if key.endswith("_min") else 1.0
                        got, low, count = _missed(ds, key, label, variant,
                                                  sign * np.asarray(ref[key]).reshape(
                                                      len(pick), -1), static_share)  # fmt: skip
                        missed.extend(got)
                        design_low = min(design_low, low)
                        n_design += count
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
            "samples": 1.0 / (f_max * check.dt), **worst,
            **{f"{g}_fine": v for g, v in worst_fine.items()}, "n_fine": n_fine,
            "flips": flips, "missed": missed, "design_low": design_low, "n_design": n_design,
            "permissible": min(permissible),
            "permissible_ref": min(permissible_ref)}  # fmt: skip


def _missed(ds, key: str, label: str, variant: str, ref: np.ndarray,
            share_pp: float) -> tuple[list[str], float, int]:  # fmt: skip
    """The train's design values of EN 1991-2 6.4.6.5(3) for effect `key` (the dynamic
    extreme over the speeds + share_pp x the static one; the uplift's (1 + share_pp) x the
    dynamic one) that the reference says its dynamic effect governs (its largest over the
    speeds run again, `ref`, at or above Phi x alpha x LM71 or SW/0): those the check read
    more than 0.5 % below it, the largest shortfall (%, < 0) and how many there are."""
    sign = -1.0 if key.endswith("_min") else 1.0
    refs = [sign * ds[f"{m}_{key}"].values for m in ("lm71", "sw0") if f"{m}_{key}" in ds]
    if not refs:
        return [], 0.0, 0
    phi_ref = ds.attrs["dynamic_factor"] * np.maximum(0.0, np.max(refs, axis=0))
    statics = np.maximum(0.0, sign * ds[f"{key}_static"].values.ravel())
    file_values = sign * ds[key].values.reshape(ds.speed_kmh.size, -1)

    def design(v: np.ndarray) -> np.ndarray:
        if key == "support_reaction_min":
            return (1.0 + share_pp) * v
        return v + share_pp * statics[None, :]

    read = np.nanmax(design(file_values), axis=0)
    truth = np.max(design(ref), axis=0)
    governs = (truth >= phi_ref) & (truth > 0.0)
    err = np.where(governs, (read - truth) / np.where(truth > 0, truth, 1.0), 0.0)
    out = [f"{variant} {label} {key}[{c}] {100 * err[c]:+.2f} %"
           for c in np.flatnonzero(governs & (err < -0.005))]  # fmt: skip
    return out, 100 * float(err.min(initial=0.0)), int(governs.sum())


def main() -> None:
    args, ids = line_arguments(__doc__.splitlines()[0])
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
                  + f"; {row['n_fine']} run again: "
                  + " ".join(f"{g} {row[g + '_fine']:+.2f}" for g in GROUPS)
                  + (f"; verdicts differ: {'; '.join(row['flips'])}" if row["flips"] else "")
                  + (f"; design values missed: {'; '.join(row['missed'])}" if row["missed"]
                     else ""), flush=True)  # fmt: skip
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
    print("\nthe passages the check ran again (at dt / 4, 16 or 64), each against a quarter of "
          "its own step: "
          + ", ".join(f"{g} {min(r[g + '_fine'] for r in rows):+.2f}" for g in GROUPS)
          + f" ({sum(r['n_fine'] for r in rows)} passages)")  # fmt: skip
    missed = [m for r in rows for m in r["missed"]]
    print(f"design values of 6.4.6.5(3) the trains' dynamic effect governs: "
          f"{sum(r['n_design'] for r in rows)} (train, variant, effect, section); read up to "
          f"{min(r['design_low'] for r in rows):+.2f} % against the reference; more than "
          f"0.5 % low: {len(missed)}")  # fmt: skip
    for m in missed[:20]:
        print(f"  {m}")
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
