"""The verdicts of a check: its envelopes turned into criteria rows (clause, value, limit,
unit, margin, governing train, speed and variant, verdict).

Row order: the Figure 6.9 decision (is a dynamic analysis required?), the limit criteria at
the design speeds (up to 1.2 x the line speed, whatever the scan), the deflection, the
design values per section, WARN rows, and last the maximum permissible line speeds."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from trainbridge.errors import InputError
from trainbridge.eurocode import rules as eurocode
from trainbridge.eurocode.checkfile import Check
from trainbridge.trains import Train

if TYPE_CHECKING:
    import xarray as xr

# what sets a permissible speed where Figure 6.9 note (6) exempts the deck (rules.exempt_up_to)
EXEMPTION = "EN 1991-2 Figure 6.9 note (6)"


def summary(check: Check, envelopes: dict[tuple[str, str], xr.Dataset]) -> list[dict[str, Any]]:
    """The criteria rows of a check from its envelopes {(variant, train): Dataset}.

    Each row: criterion, clause, value, limit, unit, margin (1 - value / limit), governing
    (variant, train, model, speed_kmh), verdict: PASS/FAIL (a criterion judged), INFO
    (informs only), WARN (read it: it may make the check unconservative) or NOT CHECKED (a
    criterion of EN 1990 A2.4.4 or EN 1991-2 6.4.6 the tool does not evaluate, and why).
    """
    full, envelopes = envelopes, at_design_speeds(check, envelopes)
    annex = check.national_annex
    rows = decision_rows(check) + annex_rows(check)
    limit = annex.deck_acceleration_limit[check.track]
    rows.append(_worst(envelopes, "a_deck_max", "moving", dict(
        criterion=f"peak deck acceleration, {check.track.replace('_', ' ')} track",
        clause=DECK_CLAUSE, limit=limit, unit="m s-2")))  # fmt: skip
    real = [t for t in check.train_labels if not t.startswith("hslm")]
    if real and len(real) < len(check.train_labels):  # HSLM and real trains: name the real one
        rows.append(_worst({k: v for k, v in envelopes.items() if k[1] in real}, "a_deck_max",
                           "moving", dict(criterion="peak deck acceleration of the real trains "
                                          f"({', '.join(real)}; the row above holds every "
                                          "train)", clause=f"{DECK_CLAUSE} (information; EN "
                                          "1991-2 6.4.6.1.1: real trains)", limit=limit,
                                          unit="m s-2"), info=True))  # fmt: skip
    if check.runs_vehicles:
        with_vehicles = [t for t, v in check.loaded_trains.items() if isinstance(v, Train)]
        moving = _worst({k: v for k, v in envelopes.items() if k[1] in with_vehicles},
                        "a_deck_max", "moving", dict(limit=limit))  # fmt: skip
        as_moving = "" if moving is None else f": {moving['value']:.3g} m/s² as moving loads"
        rows.append(_worst(envelopes, "a_deck_max", check.vehicle_model, dict(
            criterion=f"peak deck acceleration with interaction (vehicle model "
                      f"{check.vehicle_model}) of {', '.join(with_vehicles)} only, the trains "
                      f"with vehicle data{as_moving} (the verdict row: every train as moving "
                      "loads)",
            clause=f"{DECK_CLAUSE} (information)", limit=limit, unit="m s-2"),
            info=True))  # fmt: skip
    rows.append(_enhancement(check, envelopes))
    if check.runs_vehicles:
        level = check.comfort_level
        line = check.line_speed_kmh
        rows.append(_worst(envelopes, "car_body_acc_max", check.vehicle_model, dict(
            criterion=f"car-body vertical acceleration, comfort '{level.replace('_', ' ')}' "
                      f"(speeds up to the line speed {line:g} km/h)",
            clause=COMFORT_CLAUSE, limit=annex.comfort_levels[level],
            unit="m s-2"), max_speed=line))  # fmt: skip
    rows = [r for r in rows if r is not None] + deflection_rows(check, envelopes)
    rows += section_rows(check, envelopes) + reaction_rows(check, envelopes)
    rows += [warn_row(note) for note in check.notes] + not_checked_rows(check)
    return rows + permissible_rows(check, full, rows)


DECK_CLAUSE = "EN 1990 A2.4.4.2.1(4)P"
COMFORT_CLAUSE = "EN 1990 A2.4.4.3.1, Table A2.9"
#: criterion of the permissible-speed rows
PERMISSIBLE = "maximum permissible line speed"
#: the verdict of a criterion the tool does not evaluate
NOT_CHECKED = "NOT CHECKED"
#: The criteria of EN 1990 A2.4.4 and EN 1991-2 6.4.6 / 6.5.4 that the tool never
#: evaluates: (criterion, clause, why), one NOT CHECKED row each (docs/checks.md 3)
NEVER_CHECKED = (
    ("deck twist (Table A2.7: t over 3 m; total twist t_T)", "EN 1990 A2.4.4.2.2",
     "a 2-D beam on one line: no torsion and no level difference between the rails"),
    ("rotations at the deck ends", "EN 1990 A2.4.4.2.3(2)",
     "the limits are set nationally (no EN value was found), and the bearings are not "
     "modelled"),
    ("transverse deformation and vibration (Table A2.8: horizontal rotation and radius; "
     "first lateral frequency >= 1.2 Hz)", "EN 1990 A2.4.4.2.4",
     "a vertical 2-D beam: no lateral behaviour"),
    ("vertical deflection for passenger comfort, L / delta of Figure A2.3",
     "EN 1990 A2.4.4.3.2, Figure A2.3",
     "Figure A2.3's curves could not be confirmed from a public source"),
    ("fatigue where a dynamic analysis is required", "EN 1991-2 6.4.6.6",
     "not in scope: needs the stress ranges and the detail categories of the material "
     "codes (the design values below are its starting point)"),
    ("combined response of structure and track: rail stresses, deck-end displacements",
     "EN 1991-2 6.5.4", "not in scope: needs a track-bridge interaction model (rails, "
     "bearings, traction and braking)"),
    ("resistance of the structure (ultimate limit states)", "EN 1990 6.4; EN 1992-1994",
     "not in scope: the tool gives the design load effects of EN 1991-2 6.4.6.5(3) for "
     "the designer's resistance check"),
)  # fmt: skip


def deck_row(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """The peak deck acceleration row (moving loads): the one the governing passage and the
    acceleration figure show."""
    return next(r for r in rows if r["clause"] == DECK_CLAUSE)


def at_design_speeds(check: Check, envelopes):
    """The envelopes at the design speeds only (up to 1.2 x the line speed, 6.4.6.2): a
    wider scan serves the permissible line speed, not the verdicts."""
    top = check.design_speed_kmh + 1e-9
    return {key: ds.sel(speed_kmh=ds.speed_kmh[ds.speed_kmh <= top])
            for key, ds in envelopes.items()}  # fmt: skip


def decision_rows(check: Check) -> list[dict[str, Any]]:
    """EN 1991-2 6.4.4, Figures 6.9 and 6.10 (INFO rows, first in the summary): n0 of every
    mass variant against the upper and lower limits of Figure 6.10 (L = L_Phi, the span of
    a simply supported deck), whether Phi (6.4.5) is valid, and whether a dynamic analysis
    is required, with the reason (rules.dynamic_analysis_decision)."""
    bridge = check.base_bridge()
    n0 = {v: check.bridge(v).f1 for v in check.variants}
    length = eurocode.determinant_length(bridge.spans)
    simple = len(bridge.spans) == 1
    required, reason = eurocode.dynamic_analysis_decision(
        check.line_speed_kmh, list(n0.values()), length, simple
    )
    rows = []
    try:
        lower, upper = eurocode.frequency_limits(length)
    except InputError:
        lower = upper = math.nan
    if math.isfinite(upper):
        hi_variant, hi = max(n0.items(), key=lambda kv: kv[1])
        lo_variant, lo = min(n0.items(), key=lambda kv: kv[1])
        formula = "80 / L" if length <= 20.0 else "23.58 L^-0.592"
        rows.append(_limit_row(f"first natural frequency n0 against the upper limit of Figure "
                               f"6.10, 94.76 L^-0.748 (L = {length:g} m)", "EN 1991-2 6.4.4, "
                               "Figure 6.10", hi, upper, "Hz", hi_variant))  # fmt: skip
        rows.append(_limit_row(f"first natural frequency n0 against the lower limit of Figure "
                               f"6.10, {formula} (L = {length:g} m)", "EN 1991-2 6.4.4, "
                               "Figure 6.10", lo, lower, "Hz", lo_variant,
                               lower_limit=True))  # fmt: skip
        valid = lower <= lo and hi <= upper
        rows.append(_text_row(
            f"static dynamic factor Phi: {'valid' if valid else 'not valid'} (n0 "
            f"{'within' if valid else 'outside'} the limits of Figure 6.10)",
            "EN 1991-2 6.4.5, Figure 6.10"))  # fmt: skip
    answer = {True: "yes", False: "no", None: "yes (not decided: the safe answer)"}[required]
    rows.insert(0, _text_row(f"dynamic analysis required: {answer}; {reason}",
                             "EN 1991-2 6.4.4, Figure 6.9"))  # fmt: skip
    return rows


def _limit_row(criterion, clause, value, limit, unit, variant, lower_limit=False):
    """An INFO row of a value against a limit; margin 1 - value / limit (upper limit) or
    1 - limit / value (lower limit): > 0 where the value is on the allowed side."""
    margin = (1.0 - limit / value) if lower_limit else (1.0 - value / limit)
    return {"criterion": criterion, "clause": clause, "value": value, "limit": limit,
            "unit": unit, "margin": margin, "verdict": "INFO", "train": "",
            "variant": variant, "model": "", "speed_kmh": math.nan}  # fmt: skip


def _text_row(criterion: str, clause: str) -> dict[str, Any]:
    """An INFO row that is a statement (no value)."""
    return {**warn_row(criterion), "clause": clause, "verdict": "INFO"}


def _maintenance_terms(check: Check) -> tuple[float, str, str]:
    """EN 1991-2 6.4.6.5(3) by the track maintenance: the share of phi'' in eq. (6.15) /
    (6.16), its name, and the dynamic factor's name (Phi2 careful, Phi3 standard)."""
    careful = check.track_maintenance == "careful"
    return (eurocode.irregularity_share(check.track_maintenance),
            "phi''/2" if careful else "phi''", "Phi2" if careful else "Phi3")  # fmt: skip


def deflection_rows(check: Check, envelopes) -> list[dict[str, Any]]:
    """EN 1990 A2.4.4.2.3(1): per span, the largest total vertical deflection under
    Phi x alpha x LM71 (EN 1991-2 6.3.2, 6.4.5), or SW/0 on a continuous deck where it
    gives more (6.3.3), against L / 600 (PASS/FAIL). Phi is included: public sources
    disagree whether A2.4.4.2.3(1) asks for it, and with it the deflection errs high (the
    safe side)."""
    from trainbridge.eurocode.jobs import span_deflections

    first = next(iter(envelopes.values()), None)
    if first is None:
        return []
    phi = first.attrs["dynamic_factor"]
    name = _maintenance_terms(check)[2]
    bridge = check.base_bridge()
    rows = []
    spans = bridge.spans
    alpha = check.classification_factor
    for i, (delta, x, load) in enumerate(span_deflections(bridge, alpha)):
        limit = spans[i] / eurocode.DEFLECTION_RATIO
        row = dict(criterion=f"vertical deflection, span {i + 1} (L = {spans[i]:g} m, largest "
                             f"at x = {x:.3g} m), {name} x alpha x {load} ({name} = {phi:.3f}, "
                             f"alpha = {alpha:g}) against L / 600",
                   clause="EN 1990 A2.4.4.2.3(1)", limit=limit, unit="m")  # fmt: skip
        rows.append(_row(row, phi * delta, "", load, "static", math.nan, False))
    return rows


def warn_row(note: str) -> dict[str, Any]:
    """A row for something the check file asked for that could not be checked (WARN)."""
    nan = math.nan
    return {"criterion": note, "clause": "—", "value": nan, "limit": nan, "unit": "",
            "margin": nan, "verdict": "WARN", "train": "", "variant": "", "model": "",
            "speed_kmh": nan}  # fmt: skip


def _worst(envelopes, var, model, row, info=False, max_speed=math.inf):
    best = None
    for (variant, label), ds in envelopes.items():
        if model not in ds.model.values:
            continue
        values = ds[var].sel(model=model, train=label)
        values = values.where(values.speed_kmh <= max_speed + 1e-9)
        if not np.isfinite(values).any():
            continue
        i = int(np.argmax(values.fillna(-np.inf).values))
        value = float(values[i])
        if best is None or value > best[0]:
            best = (value, variant, label, float(values.speed_kmh[i]))
    if best is None:
        return None
    value, variant, label, speed = best
    return _row(row, value, variant, label, model, speed, info)


def _enhancement(check: Check, envelopes) -> dict[str, Any]:
    """EN 1991-2 6.4.6.5(3): max over trains, variants and speeds of
    (1 + phi'_dyn + phi''/2) y_stat(train) against Phi x alpha x y_stat(LM71)."""
    best = None
    for (variant, label), ds in envelopes.items():
        phi_dyn = ds.phi_dyn.sel(model="moving", train=label)
        factor = eurocode.enhancement_factor(0.0, ds.attrs["phi_pp"], check.track_maintenance)
        y_stat = float(ds.u_static_full.sel(train=label))
        i = int(np.argmax(phi_dyn.fillna(-np.inf).values))
        value = (factor + float(phi_dyn[i])) * y_stat
        limit = ds.attrs["dynamic_factor"] * ds.attrs["reference_u_static_m"]
        if best is None or value / limit > best[0] / best[1]:
            best = (value, limit, variant, label, float(phi_dyn.speed_kmh[i]), ds.attrs)
    value, limit, variant, label, speed, attrs = best
    _, pp, phi = _maintenance_terms(check)
    load = attrs["reference_u_static_load"]
    row = dict(criterion=f"mid-span displacement (span 1): (1 + phi'_dyn + {pp}) x train "
                         f"against {phi} x alpha x {load} ({phi} = {attrs['dynamic_factor']:.3f}, "
                         f"phi'' = {attrs['phi_pp']:.4f}, L_Phi = {attrs['l_phi_m']:g} m)",
               clause="EN 1991-2 6.4.6.5(3)", limit=limit, unit="m")  # fmt: skip
    # eqs. (6.15)/(6.16) choose the design value (the more unfavourable); they set no limit
    return _row(row, value, variant, label, "moving", speed, True)


#: (envelope variable, what it is, sign of the effect, kind) of the design-value rows
EFFECTS = (("bending_moment_max", "bending moment, sagging", 1.0, "bending"),
           ("bending_moment_min", "bending moment, hogging", -1.0, "bending"),
           ("shear_force_max", "shear force, positive", 1.0, "shear"),
           ("shear_force_min", "shear force, negative", -1.0, "shear"))  # fmt: skip
#: An effect whose reference (LM71 or SW/0) is below this share of the largest of its kind
#: (moment or shear) over all sections and both signs gets no design row (e.g. the moment
#: at a pinned end support); where the dynamic response makes it all the same (a
#: reversal), it gets a WARN row.
NEGLIGIBLE = 0.05


def reference_of(check: Check, ds: xr.Dataset, var: str, s: int) -> tuple[float, str]:
    """The static reference of EN 1991-2 6.4.6.5(3) for one effect (`var`, sign included)
    at section s, as a magnitude: alpha x the larger of LM71 and, on a continuous deck,
    SW/0 (EN 1991-2 6.3.3), with which of the two it is."""
    from trainbridge.eurocode.jobs import REFERENCE_MODELS, reference_models

    sign = -1.0 if var.endswith("_min") else 1.0
    best = (0.0, "LM71")
    for model in reference_models(check.base_bridge()):
        name = f"{REFERENCE_MODELS[model]}_{var}"
        if name in ds:
            value = sign * float(ds[name][s])
            if value > best[0]:
                best = (value, model)
    return best


def section_rows(check: Check, envelopes) -> list[dict[str, Any]]:
    """EN 1991-2 6.4.6.5(3), eqs. (6.15)/(6.16), per section and effect, both signs
    (INFO rows: design values, no limit): the largest over trains, mass variants and
    speeds of (1 + phi'_dyn + phi''/2) x the train's static effect [careful maintenance;
    + phi'' standard], i.e. the dynamic extreme of that sign + phi''/2 x the static one
    (phi'_dyn = dynamic / static - 1 of the moving load), against Phi x alpha x the
    reference (LM71, or SW/0 on a continuous deck where larger) of the same sign at that
    section; `margin` = 1 - dynamic / (Phi x reference): > 0 where Phi x reference governs,
    < 0 where the dynamic analysis does. Where the reference makes no effect of that sign
    but the dynamic response does (a reversal, e.g. hogging at a simple span's mid-span as
    the deck rebounds at resonance), a WARN row with its value, train and speed; at an end
    support the shear is the support's reaction, whose row (`reaction_rows`, with the deck's
    own weight) says it instead."""
    first = next(iter(envelopes.values()), None)
    if first is None or "lm71_bending_moment_max" not in first:
        return []
    careful = check.track_maintenance == "careful"
    share, pp, phi = _maintenance_terms(check)
    n_sec = first.section_label.size
    ref = {(var, s): reference_of(check, first, var, s) for var, *_ in EFFECTS
           for s in range(n_sec)}  # fmt: skip
    biggest = {kind: max(ref[(v, s)][0] for v, _, _, k in EFFECTS if k == kind
                         for s in range(n_sec)) for kind in ("bending", "shear")}  # fmt: skip
    length = check.base_bridge().length
    x = first.section_x.values
    end = (np.abs(x) < 1e-9) | (np.abs(x - length) < 1e-9)  # V there is a support reaction
    # each envelope's arrays read once: (speeds, sections) of the moving load, the statics
    arrays = {key: {var: (ds[var].sel(model="moving", train=key[1]).values,
                          ds[f"{var}_static"].sel(train=key[1]).values) for var, *_ in EFFECTS}
              for key, ds in envelopes.items()}  # fmt: skip
    speeds = {key: ds.speed_kmh.values for key, ds in envelopes.items()}
    rows = []
    for s, label in enumerate(first.section_label.values):
        for var, what, sign, kind in EFFECTS:
            reference, load = ref[(var, s)]
            best = None
            for (variant, train), ds in envelopes.items():
                values, statics_ = arrays[(variant, train)][var]
                dyn = sign * values[:, s]
                static = max(0.0, sign * float(statics_[s]))
                if not np.isfinite(dyn).any():
                    continue
                i = int(np.argmax(np.where(np.isnan(dyn), -np.inf, dyn)))
                if float(dyn[i]) <= 0.0:
                    continue  # the effect never takes this sign
                # (1 + phi'_dyn + phi''/2) x static, phi'_dyn = dynamic / static - 1
                value = float(dyn[i]) + share * ds.attrs["phi_pp"] * static
                if best is None or value > best[0]:
                    best = (value, ds.attrs["dynamic_factor"] * reference, variant, train,
                            float(speeds[(variant, train)][i]))  # fmt: skip
            if best is None:
                continue
            value, limit, variant, train, speed = best
            unit = "N" if kind == "shear" else "N m"
            clause = f"EN 1991-2 6.4.6.5(3), eq. ({'6.15' if careful else '6.16'})"
            if reference <= NEGLIGIBLE * biggest[kind]:
                if value <= NEGLIGIBLE * biggest[kind] or (kind == "shear" and end[s]):
                    continue  # an end support's reversed shear is its reaction's row
                # with the deck's own weight (the variant's: the lower mass weighs least)
                own = envelopes[(variant, train)]
                dead = sign * float(own[f"{var.rsplit('_', 1)[0]}_self_weight"][s]) if (
                    f"{var.rsplit('_', 1)[0]}_self_weight" in own) else 0.0  # fmt: skip
                total = value + dead
                keeps = total <= 0.0
                scale, u = (1e-3, "kN") if kind == "shear" else (1e-3, "kN m")
                row = dict(criterion=f"reversed effect: {what}, {label}, from the dynamic "
                                     "response only (LM71 and the train's static load make "
                                     "none there; the train's effect alone): "
                                     + (f"the deck's own weight keeps the total's sign there "
                                        f"({scale * -total:.0f} {u} short of reversing): "
                                        "for fatigue and decompression" if keeps else
                                        f"with the deck's own weight the total REVERSES "
                                        f"({scale * total:.0f} {u}): design the section for "
                                        "it"),
                           clause=clause, limit=math.nan, unit=unit)  # fmt: skip
                rows.append({**_row(row, value, variant, train, "moving", speed, True),
                             "verdict": "INFO" if keeps else "WARN", "margin": math.nan,
                             "section": s, "effect": var})  # fmt: skip
                continue
            governs = "dynamic analysis" if value > limit else f"{phi} x alpha x {load}"
            row = dict(criterion=f"design {what}, {label}: (1 + phi'_dyn + {pp}) x train "
                                 f"against {phi} x alpha x {load}; governs: {governs}",
                       clause=clause, limit=limit, unit=unit)  # fmt: skip
            rows.append({**_row(row, value, variant, train, "moving", speed, True),
                         "section": s, "effect": var})  # fmt: skip
    return rows


def reaction_rows(check: Check, envelopes) -> list[dict[str, Any]]:
    """The smallest reaction of every support with the deck's own weight (characteristic
    values, no partial factors): R_G + (1 + phi''/2) x the smallest reaction of the trains
    under moving loads [+ phi'' standard maintenance], over trains, mass variants (each
    with its own self-weight: the lower mass is the unfavourable one) and speeds; INFO, or
    WARN where it is negative (the deck lifts off that support). No clause gives the
    design value of a reversed effect: scaling the uplift by the irregularity allowance is
    the tool's choice, on the safe side."""
    first = next(iter(envelopes.values()), None)
    if first is None or "support_reaction_min" not in first:
        return []
    share, pp, _ = _maintenance_terms(check)
    rows = []
    for j, x in enumerate(first.support_x.values):
        best = None
        for (variant, train), ds in envelopes.items():
            low = ds.support_reaction_min.sel(model="moving", train=train).isel(support=j)
            if not np.isfinite(low).any():
                continue
            i = int(np.argmin(low.fillna(np.inf).values))
            dead = float(ds.support_reaction_self_weight[j])
            dyn = min(0.0, float(low[i]))
            value = dead + (1.0 + share * ds.attrs["phi_pp"]) * dyn
            if best is None or value < best[0]:
                best = (value, dead, dyn, variant, train, float(low.speed_kmh[i]))
        if best is None:
            continue
        value, dead, dyn, variant, train, speed = best
        lift = value < 0.0
        row = dict(criterion=("UPLIFT: " if lift else "")
                             + f"smallest reaction, support {j + 1} (x = {x:g} m): the deck's "
                             f"own weight {dead / 1e3:.1f} kN + (1 + {pp}) x the train's "
                             f"smallest dynamic reaction {dyn / 1e3:.1f} kN"
                             + (": the deck lifts off this support" if lift else ""),
                   clause="EN 1991-2 6.4.6.5 (uplift: the tool's check, no clause found)",
                   limit=math.nan, unit="N")  # fmt: skip
        rows.append({**_row(row, value, variant, train, "moving", speed, True),
                     "margin": math.nan, "verdict": "WARN" if lift else "INFO"})  # fmt: skip
    return rows


def not_checked_rows(check: Check) -> list[dict[str, Any]]:
    """One NOT CHECKED row per criterion of EN 1990 A2.4.4 and EN 1991-2 6.4.6 / 6.5.4 the
    tool does not evaluate, with the reason (NEVER_CHECKED); the car-body comfort too where
    no vehicle model runs."""
    items = list(NEVER_CHECKED)
    if not check.runs_vehicles:
        why = ("no vehicle model: a moving load has no car body (give vehicle_model and a "
               "train with vehicle data, e.g. etr500y)" if not check.vehicle_model else
               "the vehicle model asked for has no train with vehicle data to run")  # fmt: skip
        items.insert(
            3,
            (
                f"car-body vertical acceleration, comfort "
                f"'{check.comfort_level.replace('_', ' ')}'",
                COMFORT_CLAUSE,
                why,
            ),
        )
    return [{**warn_row(f"{what}: not checked ({why})"), "clause": clause,
             "verdict": NOT_CHECKED} for what, clause, why in items]  # fmt: skip


def annex_rows(check: Check) -> list[dict[str, Any]]:
    """An INFO row per nationally determined value that differs from the EN recommended
    one (the check file's `national_annex:`)."""
    clauses = {
        "deck_acceleration_limit": DECK_CLAUSE,
        "comfort_levels": COMFORT_CLAUSE,
        "speed_factor": "EN 1991-2 6.4.6.2",
        "lowest_speed_kmh": "EN 1991-2 6.4.6.2",
    }
    annex = check.national_annex
    return [_text_row(f"National Annex value ({annex.name or 'national_annex'}): {key} = "
                      f"{value:g} instead of the EN recommended {en:g}",
                      f"{clauses[key.split('.')[0]]} (National Annex)")
            for key, value, en in annex.differences()]  # fmt: skip


def _row(row, value, variant, label, model, speed, info):
    margin = 1.0 - value / row["limit"]
    verdict = "INFO" if info else ("PASS" if value <= row["limit"] else "FAIL")
    return {**row, "value": value, "margin": margin, "variant": variant, "train": label,
            "model": model, "speed_kmh": speed, "verdict": verdict}  # fmt: skip


def permissible_speeds(check: Check, envelopes, limit_scale: float = 1.0,
                       by: str = "") -> list[dict[str, Any]]:  # fmt: skip
    """The maximum permissible line speed by the dynamic analysis
    (rules.permissible_line_speed) per limit criterion, train and mass variant, and over
    all of them (train and variant 'all': the lowest, with the train and variant that set
    it as `by_train`, `by_variant`): the peak deck acceleration of the moving loads
    (design speeds up to 1.2 V) and, with a vehicle model, the car-body acceleration (up to
    V). Each: criterion, train, variant, v_permissible_kmh (inf: every scanned speed
    passes, scan_top_kmh / factor is a lower bound; NaN: the lowest design speed fails),
    factor. limit_scale, by: an estimate's (a first pass) against limit_scale x the limit,
    named in the criterion."""
    annex = check.national_annex
    criteria = [
        (
            "peak deck acceleration" + (f" ({by})" if by else ""),
            "a_deck_max",
            "moving",
            limit_scale * annex.deck_acceleration_limit[check.track],
            annex.speed_factor,
        )
    ]
    if check.runs_vehicles:
        criteria.append(("car-body vertical acceleration", "car_body_acc_max",
                         check.vehicle_model, annex.comfort_levels[check.comfort_level],
                         1.0))  # fmt: skip
    out = []
    for criterion, var, model, limit, factor in criteria:
        found = []
        for (variant, train), ds in envelopes.items():
            if model not in ds.model.values:
                continue
            values = ds[var].sel(model=model, train=train)
            keep = np.isfinite(values.values)
            if not keep.any():
                continue
            v = eurocode.permissible_line_speed(ds.speed_kmh.values[keep],
                                                values.values[keep] <= limit, factor)  # fmt: skip
            found.append((v, train, variant))
            out.append({"criterion": criterion, "train": train, "variant": variant,
                        "v_permissible_kmh": v, "factor": factor})  # fmt: skip
        if found:
            v, train, variant = lowest_speed(found, lambda f: f[0])
            out.append({"criterion": criterion, "train": "all", "variant": "all",
                        "v_permissible_kmh": v, "factor": factor, "by_train": train,
                        "by_variant": variant})  # fmt: skip
    return out


def lowest_speed(items, speed=lambda p: p["v_permissible_kmh"]):
    """The item of `items` with the lowest permissible speed (km/h, `speed` of it), a NaN
    speed (none: the lowest design speed fails) below every other; the first of equals."""
    return min(items, key=lambda p: -math.inf if math.isnan(speed(p)) else speed(p))


def speed_bound(check: Check, v: float, factor: float) -> tuple[float, str]:
    """A permissible speed of `permissible_speeds` (km/h) as a number and its kind: every
    scanned speed passing (inf), the scan's top / factor in whole km/h, 'at least'; none
    (NaN), 'none'; else the speed, 'value'."""
    if math.isinf(v):
        return math.floor(check.scan_top_kmh / factor + 1e-9), "at least"
    if math.isnan(v):
        return math.nan, "none"
    return v, "value"


def permissible_text(check: Check, v: float, factor: float) -> str:
    """A permissible line speed as a reader wants it: a value, a lower bound or 'none'."""
    if math.isinf(v):
        return f">= {speed_bound(check, v, factor)[0]:g} km/h (the top of the scan)"
    if math.isnan(v):
        low = check.national_annex.lowest_speed_kmh
        return f"none (fails at the lowest design speed, {low:g} km/h)"
    return f"{v:g} km/h"


def permissible_line_speed(check: Check, rows: list[dict[str, Any]],
                           speeds: list[dict[str, Any]]) -> dict[str, Any]:  # fmt: skip
    """The one answer to "how fast may trains run over this bridge?" (km/h): the lowest
    over every judged criterion. A speed-independent criterion that fails (L / 600) allows
    no speed; the dynamic criteria give their permissible speeds (`permissible_speeds`);
    and where EN 1991-2 Figure 6.9 note (6) exempts the deck from a dynamic analysis up to
    200 km/h (rules.exempt_up_to), no lower speed than that is asked of it, the dynamic
    analysis's own speed being information. Returns v_kmh (inf: a lower bound, the scan's
    top / factor; NaN: none), bound ('value', 'at least' or 'none'), text, reason, and
    what set it (`by`, in a few words; criterion, train, variant)."""
    static_fail = [r for r in rows if r["verdict"] == "FAIL" and r["model"] == "static"]
    overall = [p for p in speeds if p["train"] == "all"]
    bridge = check.base_bridge()
    exempt = eurocode.exempt_up_to([check.bridge(v).f1 for v in check.variants],
                                   eurocode.determinant_length(bridge.spans),
                                   len(bridge.spans) == 1)  # fmt: skip
    out = {"criterion": "", "train": "", "variant": "", "reason": "", "by": ""}
    if static_fail:
        first = static_fail[0]["criterion"].split(" (")[0]
        return {
            **out,
            "v_kmh": math.nan,
            "bound": "none",
            "criterion": first,
            "text": "none (L / 600)",
            "reason": f"{first} fails, whatever the speed",
            "by": f"L / 600 ({first})",
        }
    if not overall:
        return {
            **out,
            "v_kmh": math.nan,
            "bound": "none",
            "text": "none (not evaluated)",
            "reason": "no dynamic criterion was evaluated",
            "by": "nothing evaluated",
        }
    worst = lowest_speed(overall)
    v, factor = worst["v_permissible_kmh"], worst["factor"]
    found = {
        **out,
        "criterion": worst["criterion"],
        "train": worst.get("by_train", ""),
        "variant": worst.get("by_variant", ""),
        "by": worst["criterion"],
    }
    dyn_text = permissible_text(check, v, factor)
    by = f"{worst['criterion']}, {found['train']}, mass {found['variant']}"
    # the dynamic analysis's speed, a lower bound where every scanned speed passes
    reached = check.scan_top_kmh / factor if math.isinf(v) else v
    if math.isfinite(exempt) and not (reached >= exempt):  # NaN (none) is below too
        return {**found, "v_kmh": exempt, "bound": "value", "by": EXEMPTION,
                "text": f"{exempt:g} km/h: by EN 1991-2 Figure 6.9 note (6), no dynamic "
                        f"analysis required up to {exempt:g} km/h",
                "reason": f"the dynamic analysis, not required up to {exempt:g} km/h, "
                          f"allows {dyn_text} ({by}): for information"}  # fmt: skip
    value, bound = speed_bound(check, v, factor)
    reason = f"set by the {by}"
    if math.isfinite(exempt):
        reason += (f"; EN 1991-2 Figure 6.9 note (6) exempts it from a dynamic analysis up "
                   f"to {exempt:g} km/h only")  # fmt: skip
    return {
        **found,
        "v_kmh": value,
        "bound": bound,
        "text": dyn_text,
        "reason": reason,
    }


def permissible_rows(check: Check, envelopes, rows: list[dict[str, Any]],
                     limit_scale: float = 1.0, by: str = "") -> list[dict[str, Any]]:  # fmt: skip
    """The permissible line speed of each dynamic criterion (INFO rows), then the one
    answer over every criterion (`permissible_line_speed`, INFO, last): value V (km/h;
    the scan's top / factor where every speed passes; NaN: none), limit the line speed,
    margin 1 - line speed / V (> 0 where trains could run faster than today)."""
    out = []
    speeds = permissible_speeds(check, envelopes, limit_scale, by)
    for p in speeds:
        if p["train"] != "all":
            continue
        v, factor = p["v_permissible_kmh"], p["factor"]
        value = check.scan_top_kmh / factor if math.isinf(v) else v
        upto = f"{factor:g} V" if factor != 1.0 else "V"
        row = {"criterion": f"{PERMISSIBLE} by the {p['criterion']}: "
                            f"{permissible_text(check, v, factor)} (every design speed up to "
                            f"{upto} passes; {p['by_train']}, mass {p['by_variant']})",
               "clause": "EN 1991-2 6.4.6.2 (read backwards)", "value": value,
               "limit": check.line_speed_kmh, "unit": "km h-1",
               "margin": 1.0 - check.line_speed_kmh / value if value > 0 else math.nan,
               "verdict": "INFO", "train": p["by_train"], "variant": p["by_variant"],
               "model": "", "speed_kmh": math.nan}  # fmt: skip
        out.append(row)
    best = permissible_line_speed(check, rows, speeds)
    v = best["v_kmh"]
    out.append({"criterion": f"{PERMISSIBLE}, every criterion: {best['text']} "
                             f"({best['reason']})",
                "clause": "EN 1991-2 6.4.6.2 (read backwards), Figure 6.9", "value": v,
                "limit": check.line_speed_kmh, "unit": "km h-1",
                "margin": 1.0 - check.line_speed_kmh / v if v > 0 else math.nan,
                "verdict": "INFO", "train": best["train"], "variant": best["variant"],
                "model": "", "speed_kmh": math.nan})  # fmt: skip
    return out


def overall_row(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """The last row: the permissible line speed over every criterion."""
    return next(r for r in reversed(rows)
                if r["criterion"].startswith(f"{PERMISSIBLE}, every criterion"))  # fmt: skip


def verdict_of(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """The one verdict of a check from its rows (shared by the summary, the line and the
    report): `verdict` PASS or FAIL; where EN 1991-2 Figure 6.9 exempts the deck, only the
    criteria that need no dynamic analysis (the static L / 600) decide it, and the dynamic
    analysis's own verdict is `information`. Counts recomputed from the rows: checked
    (PASS/FAIL rows), failed, not_checked (NOT CHECKED rows), warnings (WARN rows), and
    `headline`, the line a summary starts with."""
    judged = [r for r in rows if r["verdict"] in ("PASS", "FAIL")]
    exempt = any(r["criterion"].startswith("dynamic analysis required: no") for r in rows)
    deciding = [r for r in judged if r["model"] == "static"] if exempt else judged
    failed = [r for r in deciding if r["verdict"] == "FAIL"]
    dynamic = [r for r in judged if r["model"] != "static"]
    dynamic_failed = [r for r in dynamic if r["verdict"] == "FAIL"]
    not_checked = [r for r in rows if r["verdict"] == NOT_CHECKED]
    warnings = [r for r in rows if r["verdict"] == "WARN"]
    verdict = "FAIL" if failed else "PASS"
    counts = (
        f"on {len(deciding)} criteri{'on' if len(deciding) == 1 else 'a'} checked"
        + (f", {len(failed)} failed" if failed else "")
        + f"; {len(not_checked)} not checked: see below"
    )
    if warnings:
        counts += f"; {len(warnings)} warning{'s' if len(warnings) != 1 else ''}"
    information = ""
    if exempt:
        information = (f"{'FAIL' if dynamic_failed else 'PASS'} ({len(dynamic_failed)} of "
                       f"{len(dynamic)} dynamic criteri{'on' if len(dynamic) == 1 else 'a'} "
                       "failed)")  # fmt: skip
        headline = (
            f"{verdict} ({counts}); EN 1991-2 Figure 6.9 requires no dynamic "
            f"analysis: the dynamic analysis, for information: {information}"
        )
    else:
        headline = f"{verdict} ({counts})"
    return {"verdict": verdict, "checked": len(deciding), "failed": len(failed),
            "not_checked": len(not_checked), "warnings": len(warnings), "exempt": exempt,
            "information": information, "headline": headline}  # fmt: skip
