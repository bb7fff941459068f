"""A first pass by DER or LIR (trainbridge.signatures): a simply supported bridge whose
estimated peak deck acceleration is clearly below or clearly above the limit is decided
without a time integration; near the limit the time integration decides (docs/checks.md,
"Simplified methods").

Clear pass: estimate <= (1 - M_pass) x limit; clear fail: estimate >= (1 + M_fail) x
limit; near: between. The margins come from a calibration (`CALIBRATION`,
benchmarks/bench_first_pass.py) on a broad generated set of simply supported spans that is
not the example line: per method the worst bridge-level ratio estimate / time integration
(low: what a clear pass must survive; high: a clear fail), plus `RESERVE`. DER and LIR give
the first mode's free vibration after the train, and are low where the forced response
during the passage or the higher modes govern. A method whose pass margin would exceed
`USEFUL_PASS` decides clear fails only (DER).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

from trainbridge.errors import InputError
from trainbridge.eurocode.checkfile import Check

if TYPE_CHECKING:
    import xarray as xr

#: The first pass's methods
METHODS = ("lir", "der")
OUTCOMES = ("clear pass", "clear fail", "near the limit")
#: The calibration set (benchmarks/bench_first_pass.py --n 240 --seed 35, 2026-12-25: the
#: time integration as a check reads its largest, the exact recursion with the peaks
#: searched between the 1 km/h grid's speeds and run again at finer steps; 2026-12-20 on
#: the grid at the check's step gave LIR 0.725 .. 1.070 and DER 0.663 .. 1.172, and
#: Newmark's of 2026-12-19 LIR 0.726 .. 1.070 and DER 0.660 .. 1.167: the same margins)
CALIBRATION_SET = ("240 generated simply supported spans: L 7-50 m, f1 0.7 x the lower to "
                   "1.3 x the upper limit of Figure 6.10, damping 0.5-3 %, 3-30 t/m, target "
                   "speeds 160-350 km/h, the ten HSLM-A and five real trains, both mass "
                   "variants")  # fmt: skip
#: Per method, the smallest and the largest bridge-level ratio estimate / time integration
#: over the calibration set
CALIBRATION = {"lir": (0.723, 1.067), "der": (0.660, 1.171)}
#: The reserve added to each margin the calibration asks for (the tool's choice: the set's
#: worst bridge is not the worst bridge there is)
RESERVE = 0.10
#: A clear pass needing an estimate below (1 - USEFUL_PASS) of the limit decides too few
#: bridges to be worth the risk: such a method decides clear fails only (the tool's choice)
USEFUL_PASS = 0.40


def _up(value: float) -> float:
    """`value` rounded up to a multiple of 0.05."""
    return math.ceil(round(value * 20, 9)) / 20


def calibrated_margins(method: str) -> dict[str, Any]:
    """The default margins of a method from its calibration: `pass` (None where the method
    decides clear fails only), `fail`, `speed` (the share 1 - M_pass of the limit an
    estimate's permissible line speed is read against, even where clear passes are not
    decided), `given` False, and `basis`, the calibration in words."""
    low, high = CALIBRATION[method]
    need = _up(1.0 - low + RESERVE)
    fail = _up(high - 1.0 + RESERVE)
    basis = (f"calibrated: the worst bridge-level ratio estimate / time integration {low:.3g} "
             f"(highest {high:.3g}) over {CALIBRATION_SET}, + {100 * RESERVE:g} % reserve "
             "(benchmarks/bench_first_pass.py)")  # fmt: skip
    return {"pass": need if need <= USEFUL_PASS else None, "fail": fail, "speed": 1.0 - need,
            "need": need, "given": False, "basis": basis}  # fmt: skip


def applies(check: Check) -> bool:
    """DER and LIR estimate a simply supported uniform span only."""
    from trainbridge.envelope import estimates_apply

    return estimates_apply(check.base_bridge())


def margin_of(value: Any, where: str, method: str = "lir") -> dict[str, Any]:
    """The margins of a line's first pass (`calibrated_margins`); the line file's
    `first_pass_margin`, a share in (0, 1), sets the pass and the fail margins both (a
    method that decides clear fails only keeps doing so), `given` True."""
    from trainbridge._fields import as_number

    margins = calibrated_margins(method if method in METHODS else "lir")
    if value is None:
        return margins
    v = as_number(value)
    if v is None or not (math.isfinite(v) and 0.0 < v < 1.0):
        raise InputError(f"{where}: field 'first_pass_margin' must be a share in (0, 1) (the "
                         f"estimate's margin to the limit), got {value!r}")  # fmt: skip
    return {**margins, "pass": None if margins["pass"] is None else float(v),
            "fail": float(v), "given": True}  # fmt: skip


def describe(method: str, margins: dict[str, Any]) -> str:
    """The first pass's rule in words, for its rows."""
    passing = (
        "decides clear fails only (a clear pass would need the estimate below "
        f"{100 * (1 - margins['need']):g} % of the limit)"
        if margins["pass"] is None
        else f"clear pass at most {100 * (1 - margins['pass']):g} % of the limit"
    )
    given = "the line file's first_pass_margin; " if margins["given"] else ""
    return (f"{method.upper()} {passing}, clear fail from {100 * (1 + margins['fail']):g} %; "
            f"{given}{margins['basis']}")  # fmt: skip


def estimate_envelopes(check: Check, method: str) -> dict[tuple[str, str], xr.Dataset]:
    """The estimate's envelope of every (mass variant, train) at the check's moving-load
    speeds, with the statics a summary reads (Phi, phi'', L_Phi) as attributes."""
    from trainbridge.envelope import estimate_record
    from trainbridge.eurocode.jobs import statics
    from trainbridge.io import to_dataset

    out = {}
    for variant in check.variants:
        bridge = check.bridge(variant)
        for label in check.train_labels:
            train = check.train(label)
            record = estimate_record(
                bridge, [(label, train)], check.speeds(bridge, train, "moving"), method
            )
            s = statics(bridge, train, check)
            record.attrs.update({"check": check.name, "variant": variant, "f1_hz": bridge.f1,
                                 "l_phi_m": s["l_phi"], "phi_pp": s["phi_pp"],
                                 "dynamic_factor": s["dynamic_factor"],
                                 **check.national_annex.attrs()})  # fmt: skip
            out[(variant, label)] = to_dataset(record)
    return out


def classify(check: Check, envelopes, margins: dict[str, Any]) -> dict[str, Any]:
    """The first pass's outcome: the largest estimate at the design speeds against the
    limit: 'clear pass' (where the method decides passes), 'clear fail' or 'near the
    limit', with value, limit, where, and the margins."""
    from trainbridge.eurocode.verdicts import _worst, at_design_speeds

    limit = check.national_annex.deck_acceleration_limit[check.track]
    worst = _worst(at_design_speeds(check, envelopes), "a_deck_max", "moving", {"limit": limit})
    value, variant, train, speed = (-math.inf, "", "", math.nan) if worst is None else (
        worst["value"], worst["variant"], worst["train"], worst["speed_kmh"])  # fmt: skip
    if margins["pass"] is not None and value <= (1.0 - margins["pass"]) * limit:
        outcome = "clear pass"
    elif value >= (1.0 + margins["fail"]) * limit:
        outcome = "clear fail"
    else:  # NaN too (no estimate at a design speed): the time integration decides
        outcome = "near the limit"
    return {"outcome": outcome, "value": value, "limit": limit, "variant": variant,
            "train": train, "speed_kmh": speed, "margins": margins}  # fmt: skip


def speed_basis(method: str, margins: dict[str, Any]) -> tuple[float, str]:
    """What an estimate's permissible line speed is read against, (1 - M_pass) x the
    limit, the calibrated pass margin (the safe reading of an estimate): (that share, its
    name in the criterion)."""
    scale = margins["speed"] if margins["pass"] is None else 1.0 - margins["pass"]
    return scale, f"{method.upper()} first pass, against {scale:g} x the limit"


def first_pass_rows(check: Check, envelopes, method: str, result: dict[str, Any]
                    ) -> list[dict[str, Any]]:  # fmt: skip
    """The summary of a bridge the first pass decides: the Figure 6.9 decision, the deck
    acceleration by the estimate (PASS or FAIL by the margin), L / 600, what the first pass
    leaves unchecked (design values, reactions, comfort), the WARN and NOT CHECKED rows,
    and the permissible line speed by the estimate against (1 - margin) x the limit (the
    safe reading of an estimate)."""
    from trainbridge.eurocode import verdicts as v

    margins = result["margins"]
    name = method.upper()
    verdict = "PASS" if result["outcome"] == "clear pass" else "FAIL"
    rows = v.decision_rows(check) + v.annex_rows(check)
    deck = v._row(dict(criterion=f"peak deck acceleration, {check.track.replace('_', ' ')} "
                                 f"track, by the {name} estimate (first pass: {result['outcome']}; "
                                 f"{describe(method, margins)}; the first mode, no time "
                                 "integration)",
                       clause=v.DECK_CLAUSE, limit=result["limit"], unit="m s-2"),
                  result["value"], result["variant"], result["train"], method,
                  result["speed_kmh"], False)  # fmt: skip
    rows.append({**deck, "verdict": verdict})
    rows += margin_rows(method, margins)
    rows += v.deflection_rows(check, envelopes)
    rows.append({**v.warn_row(f"design values of the load effects and the support reactions, "
                              f"the uplift among them: not checked (the {name} first pass gives "
                              "no section forces; a time integration does: give the line "
                              "method: time)"),
                 "clause": "EN 1991-2 6.4.6.5(3)", "verdict": v.NOT_CHECKED})  # fmt: skip
    rows += v.exemption_rows(check, rows) + v.scope_rows(check)
    rows += [v.warn_row(note) for note in check.notes] + v.not_checked_rows(check)
    scale, by = speed_basis(method, margins)
    return rows + v.permissible_rows(check, envelopes, rows, limit_scale=scale, by=by)


def margin_rows(method: str, margins: dict[str, Any]) -> list[dict[str, Any]]:
    """A WARN row where the line file's first_pass_margin is below the calibrated one (a
    clear pass or fail may then be wrong)."""
    from trainbridge.eurocode import verdicts as v

    base = calibrated_margins(method)
    low = [(f"the pass margin {100 * margins[k]:g} % is below the calibrated "
            f"{100 * base[k]:g} % (a clear pass up to {100 * (1 - margins[k]):g} % of the limit "
            f"instead of {100 * (1 - base[k]):g} %)") if k == "pass" else
           (f"the fail margin {100 * margins[k]:g} % is below the calibrated {100 * base[k]:g} "
            f"% (a clear fail from {100 * (1 + margins[k]):g} % of the limit instead of "
            f"{100 * (1 + base[k]):g} %)")
           for k in ("pass", "fail") if margins[k] is not None and base[k] is not None
           and margins[k] < base[k] - 1e-12]  # fmt: skip
    if not low:
        return []
    return [
        {
            **v.warn_row(
                f"first_pass_margin: {'; '.join(low)} ({base['basis']}): a clear "
                "verdict of the first pass may be wrong"
            ),
            "clause": v.DECK_CLAUSE,
        }
    ]


def near_row(method: str, result: dict[str, Any]) -> dict[str, Any]:
    """The INFO row of a bridge the first pass left to the time integration."""
    from trainbridge.eurocode import verdicts as v

    return {**v.warn_row(f"first pass by {method.upper()}: estimate {result['value']:.3g} m/s² "
                         f"against the limit {result['limit']:g} m/s², near the limit "
                         f"({describe(method, result['margins'])}): decided by the time "
                         "integration"),
            "clause": v.DECK_CLAUSE, "verdict": "INFO", "train": result["train"],
            "variant": result["variant"]}  # fmt: skip
