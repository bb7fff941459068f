"""How far a line's decision quantities, read on the check's speeds, lie below the same
passages every 0.1 km/h (EN 1991-2 6.4.6.2: smaller steps near resonance). A benchmark,
not a test: it prints the table of docs/performance.md ("Between the speeds").

For every bridge of a line (run `snakemake --cores 2 lines` first: it reads each bridge's
envelope files), both mass variants and every train: every peak of the 1 km/h grid that a
check searches (rules.peak_targets: a local maximum of the deck acceleration, the
displacement, a design effect of EN 1991-2 6.4.6.5(3), the twist or the uplift, at or
above its floor) is run again at the check's step every 0.1 km/h within +-1 km/h, with
the envelope's own speeds there (the grid's, and those its search added where it has
`peak_speed`). Printed per bridge and quantity: the largest shortfall (%, < 0: below the
0.1 km/h scan, the unsafe side) of the grid's speeds alone and of the envelope's speeds,
each against the largest of all; then the worst over the line.

    python benchmarks/bench_speed_grid.py [--line config/lines/example.yaml] [--jobs 2]
        [--bridges B0001,B0002]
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
STEP = 0.1  # km/h


def bridge_shortfalls(bid: str, line_path: str, results: str) -> dict:
    """One bridge: per group, the worst shortfall (%) of the grid and of the envelope's
    speeds against every 0.1 km/h, and how many peaks were compared."""
    import xarray as xr

    from trainbridge.envelope import moving_sweep
    from trainbridge.eurocode import rules
    from trainbridge.eurocode.jobs import peak_search, statics, variant_deck
    from trainbridge.eurocode.line.bridges import check_of
    from trainbridge.eurocode.line.linefile import read_line
    from trainbridge.parameters import kmh_to_ms

    warnings.simplefilter("ignore", RuntimeWarning)
    line = read_line(line_path, quiet=True)
    check = check_of(line, line.row(bid))
    folder = Path(results) / "lines" / line.name / "bridges" / bid
    worst = {g: [0.0, 0.0, ""] for g in GROUPS}
    n_peaks = 0
    for variant in check.variants:
        deck = variant_deck(check, variant)
        if isinstance(deck, tuple):
            return {"id": bid, "skipped": "a deck with torsion"}
        for label in check.train_labels:
            train = check.train(label)
            static = statics(check.bridge(variant), train, check)
            targets, _ = peak_search(check, variant, static)
            with xr.open_dataset(folder / "envelopes" / variant / f"{label}.nc") as ds:
                ds = ds.sel(model="moving").isel(train=0).load()
            speeds = ds.speed_kmh.values
            found = (ds.peak_speed.values == 1.0) if "peak_speed" in ds else np.zeros(
                speeds.size, bool)  # fmt: skip
            out = {k: ds[k].values for k in ds.data_vars if "speed_kmh" in ds[k].dims}
            out.update({k: ds[k].values for k in ds.data_vars if k.endswith("_static")})
            values, floors = targets(out)
            groups = _groups(out, values.shape[1], check)
            grid = np.flatnonzero(~found)
            v = np.where(np.isfinite(values[grid]), values[grid], -np.inf)
            left = np.vstack([np.full((1, v.shape[1]), -np.inf), v[:-1]])
            right = np.vstack([v[1:], np.full((1, v.shape[1]), -np.inf)])
            peaks = (v >= left) & (v >= right) & (v > 0) & (v >= floors[None, :])
            centres = speeds[grid][np.unique(np.nonzero(peaks)[0])]
            if not centres.size:
                continue
            dense = np.unique(np.round(np.concatenate(
                [c + np.arange(-SPAN, SPAN + 1e-9, STEP) for c in centres]), 6))  # fmt: skip
            dense = dense[(dense >= speeds.min()) & (dense <= speeds.max())]
            near = np.any(np.abs(speeds[:, None] - centres[None, :]) <= SPAN + 1e-9, axis=1)
            mine = np.round(speeds[near], 6)
            every = np.unique(np.concatenate([dense, mine]))
            got = moving_sweep(deck, train, kmh_to_ms(every), check.dt,
                               recursion=rules.CHECK_RECURSION,
                               crossings=rules.CHECK_CROSSINGS)  # fmt: skip
            vals = np.asarray(targets(got)[0], float)
            on_grid = np.isin(every, np.round(speeds[~found], 6))
            on_env = np.isin(every, mine)
            for i, t in zip(*np.nonzero(peaks), strict=True):
                centre = speeds[grid][i]
                window = np.abs(every - centre) <= SPAN + 1e-9
                truth = vals[window, t].max()
                if not truth > 0:
                    continue
                n_peaks += 1
                for k, part in ((0, on_grid), (1, on_env)):
                    read = vals[window & part, t].max()
                    err = 100 * (read / truth - 1)
                    g = groups[t]
                    if err < worst[g][k]:
                        worst[g][k] = err
                        if k == 0:
                            worst[g][2] = f"{variant} {label} {centre:g} km/h"
    return {"id": bid, "spans": line.row(bid).spans, "peaks": n_peaks, "worst": worst}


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
    args, ids = line_arguments(__doc__.splitlines()[0])
    work = partial(bridge_shortfalls, line_path=args.line, results=args.results)
    line_worst = {g: [0.0, 0.0, ""] for g in GROUPS}
    below = {g: [0, 0] for g in GROUPS}
    total = 0
    with multiprocessing.get_context("spawn").Pool(args.jobs) as pool:
        for row in pool.imap(work, ids):
            if "skipped" in row:
                print(f"{row['id']}: skipped ({row['skipped']})", flush=True)
                continue
            total += row["peaks"]
            w = row["worst"]
            print(f"{row['id']} spans {row['spans']}: {row['peaks']} peaks; grid / searched: "
                  + ", ".join(f"{g} {w[g][0]:+.2f} / {w[g][1]:+.2f}" for g in GROUPS),
                  flush=True)  # fmt: skip
            for g in GROUPS:
                for k in (0, 1):
                    below[g][k] += w[g][k] < -0.5
                    if w[g][k] < line_worst[g][k]:
                        line_worst[g][k] = w[g][k]
                        if k == 0:
                            line_worst[g][2] = f"{row['id']} {w[g][2]}"
    print(
        f"\n{len(ids)} bridges, {total} peaks compared (the grid's speeds alone / the "
        "envelope's, against every 0.1 km/h within +-1 km/h, at the check's step)"
    )
    print(
        "| quantity | the grid's speeds: worst | bridges > 0.5 % low | with the search: worst "
        "| bridges > 0.5 % low | where the grid was worst |"
    )
    print("|---|---:|---:|---:|---:|---|")
    for g in GROUPS:
        print(
            f"| {g} | {line_worst[g][0]:+.2f} % | {below[g][0]} | {line_worst[g][1]:+.2f} % "
            f"| {below[g][1]} | {line_worst[g][2]} |"
        )


if __name__ == "__main__":
    main()
