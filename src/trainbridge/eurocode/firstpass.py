"""A first pass by DER or LIR (trainbridge.signatures): a simply supported bridge whose
estimated peak deck acceleration is clearly below or clearly above the limit is decided
without a time integration; near the limit (within the stated margin) the time
integration decides (docs/checks.md, "Simplified methods").

Clear pass: estimate <= (1 - margin) x limit; clear fail: estimate >= (1 + margin) x
limit; near: between. The margin covers the estimates' error measured against the time
integration over the example line (benchmarks/bench_estimates.py): DER and LIR give the
first mode's free vibration after the train, and can be low where the forced response
during the passage, or the higher modes, govern.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

from trainbridge.errors import InputError
from trainbridge.eurocode.checkfile import Check

if TYPE_CHECKING:
    import xarray as xr

#: The first pass's methods and its default margin (the tool's choice, from the measured
#: accuracy: docs/checks.md "Simplified methods")
METHODS = ("lir", "der")
DEFAULT_MARGIN = 0.3
OUTCOMES = ("clear pass", "clear fail", "near the limit")


def applies(check: Check) -> bool:
    """DER and LIR estimate a simply supported uniform span only."""
    from trainbridge.envelope import estimates_apply

    return estimates_apply(check.base_bridge())


def margin_of(value: Any, where: str) -> float:
    """The line file's `first_pass_margin`, a share in (0, 1)."""
    from trainbridge._fields import as_number

    v = DEFAULT_MARGIN if value is None else as_number(value)
    if v is None or not (math.isfinite(v) and 0.0 < v < 1.0):
        raise InputError(f"{where}: field 'first_pass_margin' must be a share in (0, 1) (the "
                         f"estimate's margin to the limit), got {value!r}")  # fmt: skip
    return float(v)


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


def classify(check: Check, envelopes, margin: float) -> dict[str, Any]:
    """The first pass's outcome: the largest estimate at the design speeds against the
    limit: 'clear pass', 'clear fail' or 'near the limit', with value, limit and where."""
    from trainbridge.eurocode.verdicts import _worst, at_design_speeds

    limit = check.national_annex.deck_acceleration_limit[check.track]
    worst = _worst(at_design_speeds(check, envelopes), "a_deck_max", "moving", {"limit": limit})
    value, variant, train, speed = (-math.inf, "", "", math.nan) if worst is None else (
        worst["value"], worst["variant"], worst["train"], worst["speed_kmh"])  # fmt: skip
    if value <= (1.0 - margin) * limit:
        outcome = "clear pass"
    elif value >= (1.0 + margin) * limit:
        outcome = "clear fail"
    else:  # NaN too (no estimate at a design speed): the time integration decides
        outcome = "near the limit"
    return {"outcome": outcome, "value": value, "limit": limit, "variant": variant,
            "train": train, "speed_kmh": speed, "margin": margin}  # fmt: skip


def speed_basis(method: str, margin: float) -> tuple[float, str]:
    """What an estimate's permissible line speed is read against, (1 - margin) x the limit
    (the safe reading of an estimate): (that share, its name in the criterion)."""
    scale = 1.0 - margin
    return scale, f"{method.upper()} first pass, against {scale:g} x the limit"


def first_pass_rows(check: Check, envelopes, method: str, result: dict[str, Any]
                    ) -> list[dict[str, Any]]:  # fmt: skip
    """The summary of a bridge the first pass decides: the Figure 6.9 decision, the deck
    acceleration by the estimate (PASS or FAIL by the margin), L / 600, what the first pass
    leaves unchecked (design values, reactions, comfort), the WARN and NOT CHECKED rows,
    and the permissible line speed by the estimate against (1 - margin) x the limit (the
    safe reading of an estimate)."""
    from trainbridge.eurocode import verdicts as v

    m = result["margin"]
    name = method.upper()
    verdict = "PASS" if result["outcome"] == "clear pass" else "FAIL"
    rows = v.decision_rows(check) + v.annex_rows(check)
    deck = v._row(dict(criterion=f"peak deck acceleration, {check.track.replace('_', ' ')} "
                                 f"track, by the {name} estimate (first pass: {result['outcome']} "
                                 f"at a margin of {100 * m:g} % to the limit; the first mode, "
                                 "no time integration)",
                       clause=v.DECK_CLAUSE, limit=result["limit"], unit="m s-2"),
                  result["value"], result["variant"], result["train"], method,
                  result["speed_kmh"], False)  # fmt: skip
    rows.append({**deck, "verdict": verdict})
    rows += v.deflection_rows(check, envelopes)
    rows.append({**v.warn_row(f"design values of the load effects and the support reactions: "
                              f"not checked (the {name} first pass gives no section forces; a "
                              "time integration does: give the line method: time)"),
                 "clause": "EN 1991-2 6.4.6.5(3)", "verdict": v.NOT_CHECKED})  # fmt: skip
    rows += [v.warn_row(note) for note in check.notes] + v.not_checked_rows(check)
    scale, by = speed_basis(method, m)
    return rows + v.permissible_rows(check, envelopes, rows, limit_scale=scale, by=by)


def near_row(method: str, result: dict[str, Any]) -> dict[str, Any]:
    """The INFO row of a bridge the first pass left to the time integration."""
    from trainbridge.eurocode import verdicts as v

    return {**v.warn_row(f"first pass by {method.upper()}: estimate {result['value']:.3g} m/s² "
                         f"against the limit {result['limit']:g} m/s², near the limit (within "
                         f"{100 * result['margin']:g} %): decided by the time integration"),
            "clause": v.DECK_CLAUSE, "verdict": "INFO", "train": result["train"],
            "variant": result["variant"]}  # fmt: skip
