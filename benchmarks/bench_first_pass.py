"""The first pass's calibration (issue 35): DER and LIR against the time integration on a
broad generated set of simply supported spans that is not the example line, bridge by
bridge (the largest estimate over trains, mass variants and design speeds against the
largest time-integrated deck acceleration), and the margins a first pass needs so that no
bridge the time integration fails is called a clear pass (and none that passes a clear
fail). Prints the table of docs/checks.md ("Simplified methods"). A benchmark, not a test.

The set (numpy default_rng(seed)): spans log-uniform 7-50 m; f1 log-uniform from 0.7 x
the lower to 1.3 x the upper limit of EN 1991-2 Figure 6.10 at the span (across the band
and beyond it); damping uniform 0.5-3 % (every mode); target speeds uniform 160-350 km/h
(design speeds 144 km/h to 1.2 x it, 1 km/h steps); mass variants 0.9 / 1.1; the ten
HSLM-A trains and every real train of the library (ice2, talgo350, ave, ice3, etr500y).

Mass. For moving loads on a linear span whose f1 is held, every acceleration, estimated
or integrated, is proportional to 1 / m (EI scales with m): the ratio estimate / time
integration does not depend on the mass. Each bridge is therefore run at 10 t/m and its
mass then chosen so that its time-integrated peak lies at u x the limit, u uniform
0.6-1.4 (many bridges near the limit), clipped to 3-30 t/m; the benchmark reruns the first
`--verify` bridges at that mass and asserts the scaling (1e-9).

    python benchmarks/bench_first_pass.py [--n 240] [--seed 35] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path

import numpy as np

#: The set's ranges (docs/checks.md, "Simplified methods")
SPANS = (7.0, 50.0)  # m, log-uniform
BAND = (0.7, 1.3)  # x Figure 6.10's lower and upper limits
DAMPING = (0.005, 0.03)
TARGETS = (160.0, 350.0)  # km/h
MASSES = (3e3, 30e3)  # kg/m
NEAR = (0.6, 1.4)  # the time integration's peak / limit the mass is chosen for
BASE_MASS = 10e3
MASS_FACTOR = {"lower": 0.9, "upper": 1.1}
METHODS = ("lir", "der")


def draw(n: int, seed: int) -> list[dict]:
    """The bridges of the set: span, f1 (Hz), damping ratio, target speed (km/h), u."""
    from trainbridge.eurocode.rules import frequency_limits

    rng = np.random.default_rng(seed)
    out = []
    for i in range(n):
        span = float(np.exp(rng.uniform(*np.log(SPANS))))
        low, high = frequency_limits(span)
        f1 = float(np.exp(rng.uniform(np.log(BAND[0] * low), np.log(BAND[1] * high))))
        out.append({"id": f"G{i + 1:04d}", "span": round(span, 2), "f1": round(f1, 3),
                    "zeta": round(float(rng.uniform(*DAMPING)), 5),
                    "target": float(round(rng.uniform(*TARGETS))),
                    "u": float(rng.uniform(*NEAR)), "band": (low, high)})  # fmt: skip
    return out


def check_for(b: dict, mass: float):
    """The check of one bridge of the set, as a line row would give it (analytic span,
    ballasted track, EI from f1 and m)."""
    from trainbridge.eurocode.checkfile import Check
    from trainbridge.eurocode.line.bridges import bridge_of
    from trainbridge.eurocode.line.inventory import BridgeRow
    from trainbridge.trains import load_train, names, train_label

    row = BridgeRow(b["id"], 0, 0.0, (b["span"],), "simply_supported", mass, None, b["f1"],
                    f"{100 * b['zeta']:g}", "ballasted")  # fmt: skip
    trains = {train_label(t): load_train(t) for t in names("hslm,real")}
    return Check(name=b["id"], path="", bridge_file="", reference_bridge=bridge_of(row),
                 loaded_trains=trains, mass_factor=dict(MASS_FACTOR), track="ballasted",
                 line_speed_kmh=b["target"], trains=("hslm", "real"), vehicle_model=None,
                 classification_factor=1.0, track_maintenance="careful",
                 comfort_level="very_good")  # fmt: skip


def peaks(check) -> dict[str, float]:
    """The bridge's largest deck acceleration at the design speeds by the time integration
    (the fast path, every mode to f_max, the deck maximum) and by each estimate, with the
    train and variant of the time integration's."""
    from trainbridge.envelope import envelope_record
    from trainbridge.eurocode import firstpass, rules
    from trainbridge.eurocode.verdicts import _worst, at_design_speeds
    from trainbridge.io import to_dataset

    envelopes = {}
    trains = list(check.loaded_trains.items())
    for variant in check.variants:
        bridge = check.bridge(variant)
        speeds = check.speeds(bridge, trains[0][1], "moving")
        zeta = float(bridge.basis(bridge.default_n_modes()).zeta.min())
        # as a check reads its largest: the peaks searched between the speeds (the window
        # and the halvings of the deck's damping), and those within the refinement's window
        # of the train's largest run at finer steps
        ds = to_dataset(envelope_record(bridge, [t for _, t in trains], speeds,
                                        sections=False, threads=2, dt=check.dt,
                                        recursion=rules.CHECK_RECURSION,
                                        refine=_near_largest(check),
                                        peaks=rules.speed_search(zeta)))  # fmt: skip
        for t, (label, _) in enumerate(trains):
            envelopes[(variant, label)] = ds.isel(train=[t]).assign_coords(train=[label])
    limit = {"limit": 1.0}
    ti = _worst(at_design_speeds(check, envelopes), "a_deck_max", "moving", limit)
    out = {"ti": ti["value"], "ti_train": ti["train"], "ti_variant": ti["variant"],
           "ti_speed": ti["speed_kmh"], "f1_lower": check.bridge("lower").f1}  # fmt: skip
    for m in METHODS:
        est = firstpass.estimate_envelopes(check, m)
        worst = _worst(at_design_speeds(check, est), "a_deck_max", "moving", limit)
        out[m] = worst["value"] if worst else math.nan
        out[f"{m}_train"] = worst["train"] if worst else ""
    return out


def _near_largest(check):
    """A check's refine for the largest deck acceleration of each train: the passages
    within rules.refinement_window of it, again at each finer step (what a check runs again
    where it could decide; here the largest itself is what the calibration compares)."""
    from trainbridge.eurocode.rules import refinement_window

    def pick(out, step):
        a = np.asarray(out["a_deck_max"], float)
        return a >= (1.0 - refinement_window(check.f_max, step)) * np.nanmax(a)

    return pick


def margins(bridges: list[dict], m: str) -> dict[str, float]:
    """What the set asks of a first pass by method m: the bridge-level ratios estimate /
    time integration and the margins with no false clear pass / clear fail."""
    r = np.array([b[m] / b["ti"] for b in bridges])
    return {"median": float(np.median(r)), "p1": float(np.percentile(r, 1)),
            "p5": float(np.percentile(r, 5)), "min": float(r.min()), "max": float(r.max()),
            "pass": 1.0 - float(r.min()), "fail": float(r.max()) - 1.0,
            "worst": bridges[int(np.argmin(r))]}  # fmt: skip


def main() -> None:
    from trainbridge.eurocode import firstpass, rules

    parser = argparse.ArgumentParser()
    parser.add_argument("--n", type=int, default=240, help="bridges in the set")
    parser.add_argument("--seed", type=int, default=35)
    parser.add_argument("--verify", type=int, default=3, help="bridges rerun at their mass")
    parser.add_argument("--json", help="write every bridge's peaks here")
    args = parser.parse_args()
    limit = rules.DECK_ACCELERATION_LIMIT["ballasted"]
    start = time.perf_counter()
    bridges = []
    for k, b in enumerate(draw(args.n, args.seed)):
        found = peaks(check_for(b, BASE_MASS))
        mass = float(np.clip(BASE_MASS * found["ti"] / (b["u"] * limit), *MASSES))
        scale = BASE_MASS / mass
        one = {**{k_: v for k_, v in b.items() if k_ != "band"}, "mass": mass,
               "limit": limit, **found, "ti": found["ti"] * scale,
               **{m: found[m] * scale for m in METHODS}}  # fmt: skip
        if k < args.verify:  # the 1 / m scaling, checked
            again = peaks(check_for(b, mass))
            for key in ("ti", *METHODS):
                assert abs(again[key] / one[key] - 1.0) < 1e-9, (b["id"], key, again, one)
        bridges.append(one)
        print(f"{b['id']}: L = {b['span']:5.2f} m, f1 = {b['f1']:6.3f} Hz, zeta = "
              f"{100 * b['zeta']:.2f} %, V = {b['target']:3.0f} km/h, m = {mass / 1e3:5.2f} t/m:"
              f" time integration {one['ti']:6.3f} ({one['ti_train']}), LIR {one['lir']:6.3f}, "
              f"DER {one['der']:6.3f} m/s2", flush=True)  # fmt: skip
    elapsed = time.perf_counter() - start
    fails = [b for b in bridges if b["ti"] > b["limit"]]
    print(f"\n{len(bridges)} simply supported spans ({len(fails)} fail by time integration), "
          f"15 trains, 2 mass variants, in {elapsed:.0f} s")  # fmt: skip
    print(f"{'method':6} {'median':>7} {'1 %':>7} {'5 %':>7} {'min':>7} {'max':>7}  "
          "M_pass > | M_fail >  worst unconservative bridge")  # fmt: skip
    for m in METHODS:
        s = margins(bridges, m)
        w = s["worst"]
        print(f"{m.upper():6} {s['median']:7.3f} {s['p1']:7.3f} {s['p5']:7.3f} {s['min']:7.3f} "
              f"{s['max']:7.3f}  {s['pass']:8.3f} | {s['fail']:8.3f}  {w['id']}: L = "
              f"{w['span']:g} m, f1 = {w['f1']:g} Hz, zeta = {100 * w['zeta']:.2f} %, "
              f"V = {w['target']:g} km/h, {w['ti_train']}")  # fmt: skip
    print("\nfirst pass at margin M (clear pass: estimate <= (1 - M) limit; clear fail: >= "
          "(1 + M) limit):")  # fmt: skip
    for m in METHODS:
        for margin in (0.3, 0.4, 0.5, 0.6, 0.7):
            cp = [b for b in bridges if b[m] <= (1 - margin) * b["limit"]]
            cf = [b for b in bridges if b[m] >= (1 + margin) * b["limit"]]
            print(f"  {m.upper()} M = {margin:.1f}: clear pass {len(cp):3d} (of them failing "
                  f"{sum(b['ti'] > b['limit'] for b in cp)}), clear fail {len(cf):3d} (of them "
                  f"passing {sum(b['ti'] <= b['limit'] for b in cf)}), near "
                  f"{len(bridges) - len(cp) - len(cf)}")  # fmt: skip
    print("\nthe tool's calibration (trainbridge.eurocode.firstpass.CALIBRATION) and the "
          "margins it derives:")  # fmt: skip
    for m in METHODS:
        low, high = firstpass.CALIBRATION[m]
        s = margins(bridges, m)
        d = firstpass.calibrated_margins(m)
        stale = " (this run found a lower ratio: update CALIBRATION)" if s["min"] < low else ""
        print(f"  {m.upper()}: ratios {low:.3f} .. {high:.3f}{stale}; clear pass "
              + ("not decided" if d["pass"] is None else f"<= {1 - d['pass']:.2f} x the limit")
              + f", clear fail >= {1 + d['fail']:.2f} x the limit")  # fmt: skip
    if args.json:
        Path(args.json).write_text(json.dumps(bridges, indent=1))


if __name__ == "__main__":
    main()
