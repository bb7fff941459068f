"""How far a line's decision quantities, read on the check's speeds, lie below the same
passages every 0.1 km/h (EN 1991-2 6.4.6.2: smaller steps near resonance). A benchmark,
not a test: it prints the table of docs/performance.md ("Between the speeds").

For every bridge of a line (run `snakemake --cores 2 lines` first, or `trainbridge screen`
with --results: it reads each bridge's envelope files), both mass variants and every train:
every peak of the 1 km/h grid that a check searches (rules.peak_targets: a local maximum
of the deck acceleration, the displacement, a design effect of EN 1991-2 6.4.6.5(3), the
twist or the uplift, at or above its floor) is run again at the check's step every
0.1 km/h (--step) within +-1 km/h, with the envelope's own speeds there (the grid's, and
those its search added where it has `peak_speed`). Printed per bridge and quantity: the
largest shortfall (%, < 0: below the scan, the unsafe side) of the grid's speeds alone and
of the envelope's speeds, each against the largest of all; the largest ratio of the grid's
shortfall to rules.lobe_shortfall at half its step (the bound the search's window rests
on: above 1 the bound was beaten); and the largest share of its threshold (the limit, or
the design value's reference) that a peak the search left (up to 25 % below its floor)
reached in the scan (at 1 or more, a verdict or a design value missed). Then the worst
over the line.

    python benchmarks/bench_speed_grid.py [--line config/lines/example.yaml] [--jobs 2]
        [--bridges B0001,B0002] [--step 0.05] [--results results]
"""

from __future__ import annotations

import multiprocessing
import warnings
from functools import partial
from pathlib import Path

import numpy as np
from _line_bench import line_arguments

#: the targets of rules.peak_targets by group: its columns come in this order
GROUPS = ("a", "design", "twist", "uplift", "u")
SPAN = 1.0  # km/h either side of a peak
STEP = 0.1  # km/h, unless --step
BELOW = 0.25  # the peaks the search leaves, scanned too: within this share below the floor


def bridge_shortfalls(bid: str, line_path: str, results: str, step: float = STEP) -> dict:
    """One bridge: per group, the worst shortfall (%) of the grid and of the envelope's
    speeds against every `step` km/h, how many peaks were compared, the largest ratio of
    the grid's shortfall to rules.lobe_shortfall at half its step, and the largest share
    of its threshold a peak the search left (below its floor, within BELOW) reached."""
    import xarray as xr

    from trainbridge.envelope import moving_sweep
    from trainbridge.eurocode import rules
    from trainbridge.eurocode.jobs import _decision_inputs, peak_search, statics, variant_deck
    from trainbridge.eurocode.line.bridges import check_of
    from trainbridge.eurocode.line.linefile import read_line
    from trainbridge.parameters import kmh_to_ms

    warnings.simplefilter("ignore", RuntimeWarning)
    line = read_line(line_path, quiet=True)
    check = check_of(line, line.row(bid))
    folder = Path(results) / "lines" / line.name / "bridges" / bid
    worst = {g: [0.0, 0.0, "", ""] for g in GROUPS}
    n_peaks, bound, left_best = 0, 0.0, 0.0
    for variant in check.variants:
        deck = variant_deck(check, variant)
        if isinstance(deck, tuple):
            return {"id": bid, "skipped": "a deck with torsion"}
        zeta = float(np.min(deck.basis.zeta))
        for label in check.train_labels:
            train = check.train(label)
            static = statics(check.bridge(variant), train, check)
            targets, _ = peak_search(check, variant, static)
            share_pp, refs, limit, twist, uplift = _decision_inputs(check, variant, static)
            with xr.open_dataset(folder / "envelopes" / variant / f"{label}.nc") as ds:
                ds = ds.sel(model="moving").isel(train=0).load()
            speeds = ds.speed_kmh.values
            found = (ds.peak_speed.values == 1.0) if "peak_speed" in ds else np.zeros(
                speeds.size, bool)  # fmt: skip
            grid = np.flatnonzero(~found)
            out = {k: ds[k].values[grid] for k in ds.data_vars if "speed_kmh" in ds[k].dims}
            out.update({k: ds[k].values for k in ds.data_vars if k.endswith("_static")})
            values, floors = targets(out, speeds[grid])
            floors = floors if floors.ndim == 2 else floors[None, :]
            threshold = rules.peak_targets(out, 0.0, limit, refs, share_pp, twist, uplift)[1]
            groups = _groups(out, values.shape[1], check)
            v = np.where(np.isfinite(values), values, -np.inf)
            left = np.vstack([np.full((1, v.shape[1]), -np.inf), v[:-1]])
            right = np.vstack([v[1:], np.full((1, v.shape[1]), -np.inf)])
            tops = (v >= left) & (v >= right) & (v > 0)
            searched = tops & (v >= floors)
            unsearched = tops & ~searched & (v >= (1.0 - BELOW) * floors)
            centres = speeds[grid][np.unique(np.nonzero(searched | unsearched)[0])]
            if not centres.size:
                continue
            dense = np.unique(np.round(np.concatenate(
                [c + np.arange(-SPAN, SPAN + 1e-9, step) for c in centres]), 6))  # fmt: skip
            dense = dense[(dense >= speeds.min()) & (dense <= speeds.max())]
            near = np.any(np.abs(speeds[:, None] - centres[None, :]) <= SPAN + 1e-9, axis=1)
            mine = np.round(speeds[near], 6)
            every = np.unique(np.concatenate([dense, mine]))
            got = moving_sweep(deck, train, kmh_to_ms(every), check.dt,
                               recursion=rules.CHECK_RECURSION,
                               crossings=rules.CHECK_CROSSINGS)  # fmt: skip
            vals = np.asarray(targets(got, every)[0], float)
            on_grid = np.isin(every, np.round(speeds[~found], 6))
            on_env = np.isin(every, mine)
            steps = rules.grid_steps(speeds[grid])
            for i, t in zip(*np.nonzero(searched | unsearched), strict=True):
                centre = speeds[grid][i]
                window = np.abs(every - centre) <= SPAN + 1e-9
                truth = vals[window, t].max()
                if not truth > 0:
                    continue
                if unsearched[i, t]:
                    if threshold[t] > 0 and np.isfinite(threshold[t]):
                        left_best = max(left_best, truth / threshold[t])
                    continue
                n_peaks += 1
                short = 1.0 - vals[window & on_grid, t].max() / truth
                bound = max(bound, short / rules.lobe_shortfall(0.5 * steps[i], centre, zeta))
                for k, part in ((0, on_grid), (1, on_env)):
                    read = vals[window & part, t].max()
                    err = 100 * (read / truth - 1)
                    g = groups[t]
                    if err < worst[g][k]:
                        worst[g][k] = err
                        worst[g][2 + k] = f"{variant} {label} {centre:g} km/h"
    return {"id": bid, "spans": line.row(bid).spans, "peaks": n_peaks, "worst": worst,
            "bound": bound, "left": left_best}  # fmt: skip


def _groups(out: dict, n: int, check) -> list[str]:
    """The group of each of rules.peak_targets' columns, in its order (its _criteria's,
    then u_max)."""
    from trainbridge.eurocode import rules

    names = ["a"]
    for var in rules.DESIGN_EFFECTS:
        if var in out:
            names += ["design"] * int(np.asarray(out[var]).reshape(
                np.asarray(out["a_deck_max"]).shape[0], -1).shape[1])  # fmt: skip
    rest = n - len(names) - 1
    if "twist_max" in out and check.base_bridge().has_torsion:
        k = int(np.asarray(out["twist_max"]).reshape(len(out["a_deck_max"]), -1).shape[1])
        names += ["twist"] * k
        rest -= k
    names += ["uplift"] * rest + ["u"]
    return names


def main() -> None:
    args, ids = line_arguments(__doc__.splitlines()[0], step=STEP)
    work = partial(bridge_shortfalls, line_path=args.line, results=args.results,
                   step=args.step)  # fmt: skip
    line_worst = {g: [0.0, 0.0, "", ""] for g in GROUPS}
    below = {g: [0, 0] for g in GROUPS}
    total, bound, left = 0, 0.0, 0.0
    with multiprocessing.get_context("spawn").Pool(args.jobs) as pool:
        for row in pool.imap(work, ids):
            if "skipped" in row:
                print(f"{row['id']}: skipped ({row['skipped']})", flush=True)
                continue
            total += row["peaks"]
            bound, left = max(bound, row["bound"]), max(left, row["left"])
            w = row["worst"]
            print(f"{row['id']} spans {row['spans']}: {row['peaks']} peaks; grid / searched: "
                  + ", ".join(f"{g} {w[g][0]:+.2f} / {w[g][1]:+.2f}" for g in GROUPS)
                  + f"; grid / lobe bound {row['bound']:.3f}; left {row['left']:.3f}",
                  flush=True)  # fmt: skip
            for g in GROUPS:
                for k in (0, 1):
                    below[g][k] += w[g][k] < -0.5
                    if w[g][k] < line_worst[g][k]:
                        line_worst[g][k] = w[g][k]
                        line_worst[g][2 + k] = f"{row['id']} {w[g][2 + k]}"
    print(
        f"\n{len(ids)} bridges, {total} peaks compared (the grid's speeds alone / the "
        f"envelope's, against every {args.step:g} km/h within +-1 km/h, at the check's step); "
        f"the grid's shortfall up to {bound:.3f} x rules.lobe_shortfall at half its step; "
        f"the peaks the search left (up to {100 * BELOW:g} % below their floors) reached "
        f"at most {left:.3f} of their thresholds"
    )
    print(
        "| quantity | the grid's speeds: worst | bridges > 0.5 % low | with the search: worst "
        "| bridges > 0.5 % low | where the grid was worst | where the search was |"
    )
    print("|---|---:|---:|---:|---:|---|---|")
    for g in GROUPS:
        print(
            f"| {g} | {line_worst[g][0]:+.2f} % | {below[g][0]} | {line_worst[g][1]:+.2f} % "
            f"| {below[g][1]} | {line_worst[g][2]} | {line_worst[g][3]} |"
        )


if __name__ == "__main__":
    main()
