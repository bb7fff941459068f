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
#: how the WARN rows of what an exempt deck's analysis found begin (exemption_rows: at the
#: check's design speeds; exempt_speed_rows: below a permissible speed note (6) sets)
EXEMPT_FAILS = "exempt, yet the dynamic analysis fails"
EXEMPT_SPEED = "permissible speed by exemption only"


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
    rows = [r for r in rows if r is not None]
    _locate_on_deck(rows, envelopes)
    rows += deflection_rows(check, envelopes) + twist_rows(check, envelopes)
    rows += section_rows(check, envelopes) + reaction_rows(check, envelopes)
    rows += exemption_rows(check, rows) + scope_rows(check)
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
     "a 2-D beam on one line: no torsion and no level difference between the rails; give "
     "the bridge file a torsion: block"),
    ("rotations at the deck ends", "EN 1990 A2.4.4.2.3(2)",
     "the limits are set nationally (no EN value was found), and the bearings are not "
     "modelled"),
    ("transverse deformation and vibration (Table A2.8: horizontal rotation and radius; "
     "first lateral frequency >= 1.2 Hz)", "EN 1990 A2.4.4.2.4",
     "a vertical 2-D beam: no lateral behaviour"),
    ("vertical deflection for passenger comfort, L / delta of Figure A2.3",
     "EN 1990 A2.4.4.3.2, Figure A2.3",
     "Figure A2.3's curves could not be confirmed from a public source"),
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
    n0 = {v: check.bridge(v).f1 for v in check.variants}
    length = eurocode.determinant_length(check.base_bridge().spans)
    required, reason = decision(check)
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


def decision(check: Check) -> tuple[bool | None, str]:
    """EN 1991-2 Figure 6.9 for the check (rules.dynamic_analysis_decision, with the
    National Annex's `figure_6_9_exemption`): (required, reason)."""
    bridge = check.base_bridge()
    n_torsion = None
    if bridge.has_torsion:  # each mass variant's, as its n0 (the ratio n_T / n0 per variant)
        modes = [check.bridge(v).deck_modes() for v in check.variants]
        if all(m.torsional.any() for m in modes):
            n_torsion = [float(m.frequencies[m.torsional][0]) for m in modes]
    return eurocode.dynamic_analysis_decision(
        check.line_speed_kmh, [check.bridge(v).f1 for v in check.variants],
        eurocode.determinant_length(bridge.spans), len(bridge.spans) == 1,
        check.national_annex.figure_6_9_exemption, n_torsion)  # fmt: skip


def exemption_rows(check: Check, rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Where EN 1991-2 Figure 6.9 note (6) exempts the deck from a dynamic analysis, a WARN
    row for every dynamic criterion (a limit at the design speeds) that the analysis run
    anyway fails: its value, limit and ratio, train, speed and mass variant. The code's
    answer (no dynamic analysis) stands and decides the verdict; nobody should sign it
    without reading what the analysis found."""
    if decision(check)[0] is not False:
        return []
    out = []
    for r in rows:
        if r["verdict"] != "FAIL" or r["model"] == "static":
            continue
        ratio = r["value"] / r["limit"]
        where = ", ".join(
            p
            for p in (
                r["train"],
                f"{r['speed_kmh']:g} km/h" if math.isfinite(r["speed_kmh"]) else "",
                f"mass {r['variant']}" if r["variant"] else "",
            )
            if p
        )
        what = r["criterion"].split(": ")[0].split(" (")[0]
        out.append({**r, "criterion": f"{EXEMPT_FAILS}: {what} "
                                      f"{ratio:.2f} x the limit within the design speeds "
                                      f"({where}); {EXEMPTION} requires no dynamic analysis, "
                                      "so the code's answer stands: read this before signing",
                    "clause": f"{EXEMPTION}; {r['clause']}", "verdict": "WARN"})  # fmt: skip
    return out


def scope_rows(check: Check) -> list[dict[str, Any]]:
    """What the check covers of the deck and its traffic: how many tracks the deck carries
    and that one was loaded (INFO for one track, WARN for more: the design values lack the
    other tracks' traffic)."""
    n = check.tracks
    bridge = check.base_bridge()
    clause = "EN 1991-2 6.8.1, Table 6.11 (tracks loaded; read in a secondary source)"
    loaded = eurocode.tracks_loaded(n)
    design = (
        ""
        if n == 1
        else f"; the design values of M, V and the reactions hold {loaded:g} "
        "tracks' Phi x alpha x LM71 (SW/0): the dynamic value of one track + the others' "
        "static (Table 6.11: two tracks at 1.0, gr21-gr24; 0.75 on every track, gr31)"
    )
    if bridge.has_torsion:
        tracks = ", ".join(f"{e:+g} m" for e in bridge.tracks)
        lines = ", ".join(f"{name} {y:+g} m" for name, y in bridge.output_lines)
        return [_text_row(f"the deck carries {n} track{'s' if n > 1 else ''} (at {tracks} from "
                          f"its axis; {bridge.torsion.describe()}): each loaded in turn for the "
                          "deck acceleration (read on every line: "
                          f"{lines}), the deflection and the twist (one track loaded, the "
                          f"ENV 1991-3 6.8.1(6)P wording; the EN's not confirmed){design}",
                          clause)]  # fmt: skip
    if n == 1:
        return [_text_row("the deck carries 1 track, loaded by every train (a 2-D beam under "
                          "one centred track; torsion not modelled)", clause)]  # fmt: skip
    return [{**warn_row(f"the deck carries {n} tracks, modelled as a 2-D beam under one "
                        "centred track: torsion not modelled, so an eccentric track's "
                        "torsion, the acceleration at the deck's edges and the deck twist are "
                        "not evaluated (unconservative where the deck twists: give the bridge "
                        "file torsion: and cross_section:)"
                        f"{design}"), "clause": clause}]  # fmt: skip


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
        along = (" along the loaded track (w + e theta, each track in turn)"
                 if bridge.has_torsion else "")  # fmt: skip
        row = dict(criterion=f"vertical deflection, span {i + 1} (L = {spans[i]:g} m, largest "
                             f"at x = {x:.3g} m), {name} x alpha x {load}{along} ({name} = "
                             f"{phi:.3f}, alpha = {alpha:g}) against L / 600",
                   clause="EN 1990 A2.4.4.2.3(1)", limit=limit, unit="m")  # fmt: skip
        rows.append(_row(row, phi * delta, "", load, "static", math.nan, False))
    return rows


def _locate_on_deck(rows: list[dict[str, Any]], envelopes) -> None:
    """On a deck with torsion, the deck-acceleration rows name the loaded track and the line
    across the deck where the maximum occurs (the envelopes' a_deck_max_line)."""
    for r in rows:
        if r["clause"] != DECK_CLAUSE or not r["variant"]:
            continue
        ds = envelopes.get((r["variant"], r["train"]))
        if ds is None or "a_deck_max_line" not in ds or r["model"] != "moving":
            continue
        at = ds.a_deck_max_line.sel(model="moving", train=r["train"],
                                    speed_kmh=r["speed_kmh"]).values  # fmt: skip
        if at.ndim == 1:  # one loaded track
            at = at[None, :]
        k, line = np.unravel_index(int(np.nanargmax(at)), at.shape)
        name, y = str(ds.line.values[line]), float(ds.line_y.values[line])
        e = float(ds.track_e.values[k]) if "track_e" in ds.coords else float(
            ds.attrs.get("loaded_track_m", 0.0))  # fmt: skip
        r["criterion"] += (f" (track {k + 1} loaded, e = {e:+g} m; largest on {name}, y = "
                           f"{y:+g} m)")  # fmt: skip


def reference_twists(ds) -> list[tuple[str, np.ndarray]]:
    """The static reference of the deck twist in an envelope file: (load, |twist| at each
    twist point (m)) of LM71 x alpha (and SW/0 x alpha on a continuous deck), each sign in
    turn, each track in turn; times Phi (the file's dynamic_factor) it is what the twist
    row judges and the twist figure draws."""
    out = []
    for model, load in (("lm71", "LM71"), ("sw0", "SW/0")):
        for var in ("twist_max", "twist_min"):
            if f"{model}_{var}" in ds:
                out.append((load, np.abs(ds[f"{model}_{var}"].values)))
    return out


def dynamic_twists(check: Check, envelopes):
    """The trains' dynamic deck twist at the design speeds, per envelope with twist:
    (variant, train, ds, the larger sign's twist (speeds, twist points; m), the factor
    1 + phi''/2 (or phi'') on it): what the twist row judges and the twist figure draws."""
    share = eurocode.irregularity_share(check.track_maintenance)
    for (variant, train), ds in at_design_speeds(check, envelopes).items():
        if "twist_max" in ds:
            values = np.fmax(ds.twist_max.sel(model="moving", train=train).values,
                             -ds.twist_min.sel(model="moving", train=train).values)  # fmt: skip
            yield variant, train, ds, values, 1.0 + share * ds.attrs["phi_pp"]


def twist_rows(check: Check, envelopes) -> list[dict[str, Any]]:
    """EN 1990 A2.4.4.2.2 on a deck with torsion (PASS/FAIL): the largest deck twist over 3 m
    at the track gauge, t = s (theta(x) - theta(x + 3 m)), each track loaded in turn,
    against Table A2.7's t1, t2 or t3 by the line speed: under Phi x alpha x LM71 (SW/0 on a
    continuous deck where larger), placed on the twist's influence line (static); under the
    trains' dynamic response (moving loads, design speeds, x (1 + phi''/2) as for a load
    effect: the tool's choice, the safe side); and the total twist t_T with the track's own
    twist (check file `track_twist`, default 0: a straight track)."""
    first = next(iter(envelopes.values()), None)
    if first is None or "lm71_twist_max" not in first:
        return []
    annex = check.national_annex
    limit, band = eurocode.twist_limit(check.line_speed_kmh, annex.twist_limits)
    _, pp, phi = _maintenance_terms(check)
    factor = first.attrs["dynamic_factor"]
    speed_text = {"t1": "V <= 120 km/h", "t2": "120 < V <= 200 km/h", "t3": "V > 200 km/h"}
    clause = TWIST_CLAUSE
    # static: Phi x alpha x LM71 (SW/0), the most adverse point and sign
    best = (0.0, "LM71", 0.0)
    for model, values in reference_twists(first):
        i = int(np.argmax(values))
        if factor * values[i] > best[0]:
            best = (factor * float(values[i]), model, float(first.twist_point.values[i]))
    static, load, x = best
    rows = [_row(dict(criterion=f"deck twist over 3 m at the gauge, {phi} x alpha x {load} on "
                                f"each track in turn ({phi} = {factor:.3f}; largest from x = "
                                f"{x:g} m) against {band} ({speed_text[band]}, line speed "
                                f"{check.line_speed_kmh:g} km/h)",
                      clause=clause, limit=limit, unit="m"), static, "", load, "static",
                 math.nan, False)]  # fmt: skip
    # dynamic: the trains, at the design speeds
    dyn = None
    for variant, train, ds, values, on_dynamic in dynamic_twists(check, envelopes):
        if not np.isfinite(values).any():
            continue
        i, k = np.unravel_index(int(np.nanargmax(values)), values.shape)
        value = on_dynamic * float(values[i, k])
        if dyn is None or value > dyn[0]:
            dyn = (value, variant, train, float(ds.speed_kmh.values[i]),
                   float(ds.twist_point.values[k]))  # fmt: skip
    if dyn is not None:
        value, variant, train, speed, x = dyn
        rows.append(_row(dict(criterion=f"deck twist over 3 m at the gauge, the trains' dynamic "
                                        f"response x (1 + {pp}) (moving loads; each track in "
                                        f"turn; largest from x = {x:g} m) against {band}",
                              clause=clause, limit=limit, unit="m"), value, variant, train,
                         "moving", speed, False))  # fmt: skip
    worst = max(rows, key=lambda r: r["value"])
    total = check.track_twist + worst["value"]
    own = (f"the track's own twist {1e3 * check.track_twist:g} mm (track_twist)"
           if check.track_twist else "the track's own twist 0 (a straight track: give "
           "track_twist in a transition curve)")  # fmt: skip
    rows.append(_row(dict(criterion=f"total deck twist t_T: {own} + the deck's largest twist "
                                    f"{1e3 * worst['value']:.3f} mm against t_T",
                          clause=TOTAL_TWIST_CLAUSE, limit=annex.total_twist_limit / 1e3,
                          unit="m"), total, worst["variant"], worst["train"], worst["model"],
                     worst["speed_kmh"], False))  # fmt: skip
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
    where = "span 1, on the deck axis" if check.base_bridge().has_torsion else "span 1"
    row = dict(criterion=f"mid-span displacement ({where}): (1 + phi'_dyn + {pp}) x train "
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
    favourable = own_weight(check, envelopes, favourable=True)
    extra, others = _other_tracks(check), _other_tracks_text(check, phi)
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
            # the other loaded tracks' Phi x alpha x LM71 (SW/0), EN 1991-2 Table 6.11
            value, limit = value + extra * limit, (1.0 + extra) * limit
            unit = "N" if kind == "shear" else "N m"
            clause = f"EN 1991-2 6.4.6.5(3), eq. ({'6.15' if careful else '6.16'})"
            if reference <= NEGLIGIBLE * biggest[kind]:
                if value <= NEGLIGIBLE * biggest[kind] or (kind == "shear" and end[s]):
                    continue  # an end support's reversed shear is its reaction's row
                # the reference, where it is not nothing but below NEGLIGIBLE: the larger
                # of it and the dynamic value
                scale, u = (1e-3, "kN") if kind == "shear" else (1e-3, "kN m")
                if limit > value:
                    value, variant, train, speed = limit, "", "", math.nan
                if reference > 0.0:
                    source = (f"{phi} x alpha x {load} gives only {scale * limit:.0f} {u} there, "
                              f"below {100 * NEGLIGIBLE:g} % of the deck's largest {kind} "
                              "(no design row of its own); the larger of it and the train's "
                              "dynamic effect")  # fmt: skip
                else:
                    source = ("LM71 and the train's static load make none there; the train's "
                              "effect alone")  # fmt: skip
                # with the least favourable own weight (the lower mass, or the one given)
                dead = sign * float(favourable[var.rsplit("_", 1)[0]][s])
                total = value + dead
                keeps = total <= 0.0
                row = dict(criterion=f"reversed effect: {what}, {label}, from the dynamic "
                                     f"response ({source}): "
                                     + (f"the favourable own weight ({favourable['source']}) "
                                        f"keeps the total's sign there ({scale * -total:.0f} "
                                        f"{u} short of reversing): for fatigue and "
                                        "decompression" if keeps else
                                        f"with the favourable own weight ({favourable['source']}) "
                                        f"the total REVERSES: the value (the traffic's "
                                        f"effect) exceeds the own weight's "
                                        f"{scale * abs(dead):.0f} {u} by {scale * total:.0f} "
                                        f"{u}, both unfactored; design the section for the "
                                        "reversed sign with the value, the own weight "
                                        "favourable, in the designer's EN 1990 combination "
                                        "(A2.3.1, Table A2.4(B), STR)"),
                           clause=clause, limit=math.nan, unit=unit)  # fmt: skip
                rows.append({**_row(row, value, variant, train,
                                    "moving" if variant else "static", speed, True),
                             "verdict": "INFO" if keeps else "WARN", "margin": math.nan,
                             "section": s, "effect": var})  # fmt: skip
                continue
            governs = "dynamic analysis" if value > limit else f"{phi} x alpha x {load}"
            row = dict(criterion=f"design {what}, {label}: (1 + phi'_dyn + {pp}) x train "
                                 f"against {phi} x alpha x {load}{others}; governs: {governs}",
                       clause=clause, limit=limit, unit=unit)  # fmt: skip
            rows.append({**_row(row, value, variant, train, "moving", speed, True),
                         "section": s, "effect": var})  # fmt: skip
    return rows


def _other_tracks(check: Check) -> float:
    """How many tracks' Phi x alpha x LM71 (SW/0) a design value holds besides the one
    track's dynamic value (EN 1991-2 Table 6.11 as read, rules.tracks_loaded): 0 for one."""
    return eurocode.tracks_loaded(check.tracks) - 1.0


def _other_tracks_text(check: Check, phi: str) -> str:
    """What a design value holds of the other tracks of a deck carrying several (EN 1991-2
    Table 6.11 as read, rules.tracks_loaded), '' for one track."""
    extra = _other_tracks(check)
    if extra <= 0:
        return ""
    return (f", + {extra:g} x {phi} x alpha x LM71 (SW/0) of the other tracks ({check.tracks} "
            f"tracks: EN 1991-2 Table 6.11, {eurocode.tracks_loaded(check.tracks):g} tracks "
            "loaded, as read)")  # fmt: skip


def own_weight(check: Check, envelopes, favourable: bool) -> dict[str, Any]:
    """The deck's permanent load effects for the reactions and the reversed effects:
    `support_reaction` (N, per support), `bending_moment` (N m) and `shear_force` (N, per
    section), and `source`, what they are. The favourable one (the smallest: uplift,
    reversals) is the check file's own_weight.favourable (uniform, N/m) where given, else
    m g of the lower mass estimate (the smallest mass factor: EN 1991-2 6.4.6.3.2's lower
    estimate, which a favourable permanent load should not exceed); the unfavourable one
    own_weight.unfavourable or m g of the upper estimate."""
    from trainbridge.sections import SectionModel, Sections

    key = "favourable" if favourable else "unfavourable"
    first = next(iter(envelopes.values()))
    if key in check.own_weight:
        load = check.own_weight[key]
        bridge = check.base_bridge()
        sections = Sections(first.section_x.values, first.section_side.values,
                            tuple(first.section_label.values))  # fmt: skip
        model = SectionModel.static(bridge, sections)
        return {
            **model.uniform_load_effects(load),
            "source": f"the check file's own_weight.{key}, {load / 1e3:g} kN/m",
        }
    pick = min if favourable else max
    variant = pick(check.variants, key=lambda v: check.mass_factor[v])
    ds = next(d for (v, _), d in envelopes.items() if v == variant)
    return {"support_reaction": ds.support_reaction_self_weight.values,
            "bending_moment": ds.bending_moment_self_weight.values,
            "shear_force": ds.shear_force_self_weight.values,
            "source": f"m g of the {variant} mass, {check.mass_factor[variant]:g} x the "
                      "bridge file's"}  # fmt: skip


#: The clauses of the uplift row: EN 1990's static equilibrium (EQU) with the design values
#: of Table A2.4(A) (docs/checks.md 3)
UPLIFT_CLAUSE = "EN 1990 6.4.1(1)a, A2.3.1 Table A2.4(A) (EQU); EN 1991-2 6.4.6.5(3)"


def _reaction_reference(check: Check, ds, j: int, var: str) -> tuple[float, str]:
    """Phi x alpha x the larger of LM71 and (continuous decks) SW/0 of a support reaction's
    extreme `var` (support_reaction_max: the largest; _min: the most negative), signed,
    with the load's name ('LM71' or 'SW/0'); (0, 'LM71') where the envelope has none."""
    from trainbridge.eurocode.jobs import REFERENCE_MODELS, reference_models

    sign = -1.0 if var.endswith("_min") else 1.0
    best = (0.0, "LM71")
    for model in reference_models(check.base_bridge()):
        name = f"{REFERENCE_MODELS[model]}_{var}"
        if name in ds and sign * float(ds[name][j]) > sign * best[0]:
            best = (float(ds[name][j]), model)
    return ds.attrs["dynamic_factor"] * best[0], best[1]


def reaction_rows(check: Check, envelopes) -> list[dict[str, Any]]:
    """The design support reactions of EN 1991-2 6.4.6.5(3), two rows per support
    (characteristic values), the traffic's part the more unfavourable of the dynamic value
    and Phi x alpha x (LM71, or SW/0 on a continuous deck where it gives more) placed on
    the reaction's influence line:

    - **uplift** (PASS/FAIL): the traffic's smallest design reaction T (the most negative
      over trains, mass variants and speeds of (1 + phi''/2) x the smallest dynamic
      reaction [+ phi'' standard maintenance], the tool's choice on the safe side; or
      -Phi x alpha x LM71/SW/0 on the relieving parts) against the favourable own weight
      G (`own_weight`), as a static equilibrium (EQU) with the design values of EN 1990
      Table A2.4(A): value gamma_Q |T|, limit gamma_G,inf G (the National Annex's
      factors); the row gives the characteristic smallest reaction G + T too. FAIL where
      the bearing would have to hold tension, INFO where the check file declares the
      support anchored;
    - **largest** (INFO, for the bearings): G_unfavourable + the larger of (1 + phi'_dyn
      + phi''/2) x the train's (its largest dynamic reaction + phi''/2 x its static one)
      and Phi x alpha x LM71/SW/0.
    """
    first = next(iter(envelopes.values()), None)
    if first is None or "support_reaction_min" not in first:
        return []
    share, pp, phi = _maintenance_terms(check)
    careful = check.track_maintenance == "careful"
    annex = check.national_annex
    g_inf, g_q = annex.equ_gamma_g_inf, annex.equ_gamma_q
    fav, unfav = own_weight(check, envelopes, True), own_weight(check, envelopes, False)
    extra, others = _other_tracks(check), _other_tracks_text(check, phi)
    # each envelope's moving-load reactions as (support, speed) arrays, read once
    moving = [(variant, train, ds.attrs["phi_pp"], ds.speed_kmh.values,
               *(ds[name].sel(model="moving", train=train).transpose("support", "speed_kmh")
                 .values for name in ("support_reaction_min", "support_reaction_max")),
               ds.support_reaction_max_static.sel(train=train).values)
              for (variant, train), ds in envelopes.items()]  # fmt: skip
    rows = []
    for j, x in enumerate(first.support_x.values):
        low = high = None
        for variant, train, pp_, speeds, r_mins, r_maxs, statics in moving:
            r_min, r_max = r_mins[j], r_maxs[j]
            if not np.isfinite(r_min).any():
                continue
            i = int(np.argmin(np.where(np.isnan(r_min), np.inf, r_min)))
            value = (1.0 + share * pp_) * min(0.0, float(r_min[i]))
            if low is None or value < low[0]:
                low = (value, variant, train, float(speeds[i]))
            static = float(statics[j])
            k = int(np.argmax(np.where(np.isnan(r_max), -np.inf, r_max)))
            value = float(r_max[k]) + share * pp_ * max(0.0, static)
            if high is None or value > high[0]:
                high = (value, variant, train, float(speeds[k]))
        if low is None:
            continue
        where = f"support {j + 1} (x = {x:g} m)"
        # the smallest: the dynamic analysis or Phi x alpha x LM71/SW/0, the more negative
        ref, load = _reaction_reference(check, first, j, "support_reaction_min")
        dyn, variant, train, speed = low
        static_governs = ref < dyn
        traffic = (ref if static_governs else dyn) + extra * ref  # + the other tracks
        governs = f"{phi} x alpha x {load}" if static_governs else "dynamic analysis"
        g = float(fav["support_reaction"][j])
        smallest = g + traffic
        value, limit = g_q * -traffic, g_inf * g
        lifts = value > limit
        anchored = (j + 1) in check.anchored_supports
        tension = max(0.0, value - limit)
        placed = (f" = {extra * ref / 1e3:.1f} kN, each placed where it lifts the support"
                  if extra > 0 else "")  # fmt: skip
        said = (f"the traffic's smallest design reaction {traffic / 1e3:.1f} kN (governs: "
                f"{governs}; the dynamic analysis {dyn / 1e3:.1f} kN, {phi} x alpha x {load} "
                f"{ref / 1e3:.1f} kN; (1 + {pp}) on the dynamic{others}{placed}) against the "
                f"favourable own weight {g / 1e3:.1f} kN ({fav['source']}): EQU {g_q:g} x "
                f"{-traffic / 1e3:.1f} against {g_inf:g} x {g / 1e3:.1f} kN; characteristic "
                "smallest reaction "
                f"{smallest / 1e3:.1f} kN")  # fmt: skip
        if lifts and anchored:
            head = (
                f"uplift at {where}, anchored (the check file's anchored_supports): the "
                f"anchorage must hold {tension / 1e3:.1f} kN in tension (EQU design value; "
                "design the anchorage for it)"
            )
        elif lifts:
            head = (f"UPLIFT at {where}: the bearing must hold {tension / 1e3:.1f} kN in "
                    "tension (EQU design value), or the support be anchored")  # fmt: skip
        else:
            head = f"no uplift at {where}"
        row = dict(criterion=f"{head}: {said}", clause=UPLIFT_CLAUSE, limit=limit, unit="N")
        row = _row(row, value, variant if not static_governs else "",
                   train if not static_governs else "", "moving" if not static_governs
                   else "static", speed if not static_governs else math.nan, False)  # fmt: skip
        if anchored:  # informs: the anchorage's design is the designer's
            row.update(verdict="INFO", margin=math.nan)
        rows.append({**row, "support": j})
        # the largest, for the bearings
        ref, load = _reaction_reference(check, first, j, "support_reaction_max")
        dyn, variant, train, speed = high
        static_governs = ref >= dyn
        traffic = (ref if static_governs else dyn) + extra * ref
        governs = f"{phi} x alpha x {load}" if static_governs else "dynamic analysis"
        g = float(unfav["support_reaction"][j])
        row = dict(criterion=f"largest design reaction, {where}: the unfavourable own weight "
                             f"{g / 1e3:.1f} kN ({unfav['source']}) + the traffic's "
                             f"{traffic / 1e3:.1f} kN, (1 + phi'_dyn + {pp}) x train against "
                             f"{phi} x alpha x {load} ({ref / 1e3:.1f} kN){others}; governs: "
                             f"{governs} "
                             "(6.4.6.5(3)'s design value, characteristic: no partial factors; "
                             "for the bearings)",
                   clause=f"EN 1991-2 6.4.6.5(3), eq. ({'6.15' if careful else '6.16'})",
                   limit=math.nan, unit="N")  # fmt: skip
        rows.append({**_row(row, g + traffic, variant if not static_governs else "",
                            train if not static_governs else "",
                            "moving" if not static_governs else "static",
                            speed if not static_governs else math.nan, True),
                     "margin": math.nan, "support": j})  # fmt: skip
    return rows


def not_checked_rows(check: Check) -> list[dict[str, Any]]:
    """One NOT CHECKED row per criterion of EN 1990 A2.4.4 and EN 1991-2 6.4.6 / 6.5.4 the
    tool does not evaluate, with the reason (NEVER_CHECKED); the car-body comfort too where
    no vehicle model runs."""
    items = list(NEVER_CHECKED)
    if check.base_bridge().has_torsion and check.base_bridge().has_statics:
        items = [i for i in items if not i[1].startswith("EN 1990 A2.4.4.2.2")]  # its rows
    exempt = decision(check)[0] is False
    at = next(i for i, item in enumerate(items) if item[1].startswith("EN 1991-2 6.5.4"))
    items.insert(at, (
        "fatigue, with Phi (no dynamic analysis required)" if exempt else
        "fatigue where a dynamic analysis is required",
        "EN 1991-2 6.4.5 (Phi), Annex D" if exempt else "EN 1991-2 6.4.6.6",
        "not in scope: needs the stress ranges and the detail categories of the material "
        "codes (the design values above are its starting point)"))  # fmt: skip
    real = real_train_scope(check)
    if real is not None:
        items.insert(0, real)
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


def real_train_scope(check: Check) -> tuple[str, str, str] | None:
    """Where no real train ran (only HSLM): the NOT CHECKED item (what, clause, why) of EN
    1991-2 6.4.6.1.1's real trains, naming the library's real trains whose DER signature
    exceeds the HSLM-A envelope at this deck's wavelengths lambda = v / n0 (design speeds,
    every mass variant's n0, the first mode's damping) with the ratio; None where a real
    train ran."""
    from trainbridge.signatures import hslm_exceedances
    from trainbridge.trains import load_train, names

    if any(not label.startswith("hslm") for label in check.train_labels):
        return None
    what = "real trains (only HSLM trains ran)"
    clause = "EN 1991-2 6.4.6.1.1"
    bridge = check.base_bridge()
    if len(bridge.spans) == 1 and bridge.spans[0] < eurocode.HSLM_A_MIN_SPAN:
        return what, clause, ("the real trains that run or will run on the line are to be "
                              "checked too; give them in 'trains' (e.g. trains: [hslm-b:N:D, "
                              "real])")  # fmt: skip
    n0 = [check.bridge(v).f1 for v in check.variants]
    low = check.national_annex.lowest_speed_kmh / 3.6 / max(n0)
    high = check.design_speed_kmh / 3.6 / min(n0)
    lam = np.arange(math.floor(100 * low) / 100, high + 0.005, 0.01)
    zeta = float(bridge.basis(1).zeta[0])
    library = [(n, load_train(n)) for n in names("real")]
    found = hslm_exceedances(library, lam, zeta)
    over = [c for c in found if not c["covered"]]
    span = (
        f"at this deck's wavelengths lambda = v / n0 = {low:.3g} to {high:.3g} m (design "
        f"speeds, n0 of every mass variant; DER signature, zeta = {100 * zeta:.3g} %)"
    )
    if over:
        listed = ", ".join(f"{c['train']} {c['ratio']:.2f} x (at {c['wavelength_m']:.3g} m)"
                           for c in over)  # fmt: skip
        said = (
            f"the library's real trains whose signature exceeds the HSLM-A envelope {span}: "
            f"{listed}; give trains: [hslm, real] (or the line's own trains) to run them"
        )
    else:
        said = (f"none of the library's real trains exceeds the HSLM-A envelope {span}; a "
                "train that is not in the library may: give the line's trains")  # fmt: skip
    return what, clause, said


def annex_rows(check: Check) -> list[dict[str, Any]]:
    """An INFO row per nationally determined value that differs from the EN recommended
    one (the check file's `national_annex:`)."""
    clauses = {
        "deck_acceleration_limit": DECK_CLAUSE,
        "comfort_levels": COMFORT_CLAUSE,
        "speed_factor": "EN 1991-2 6.4.6.2",
        "lowest_speed_kmh": "EN 1991-2 6.4.6.2",
        "figure_6_9_exemption": "EN 1991-2 6.4.4, Figure 6.9",
        "equ_gamma_g_inf": "EN 1990 Table A2.4(A)",
        "equ_gamma_q": "EN 1990 Table A2.4(A)",
        "twist_limits": "EN 1990 A2.4.4.2.2, Table A2.7",
        "total_twist_limit": "EN 1990 A2.4.4.2.2(3)",
    }
    annex = check.national_annex
    shown = eurocode.shown
    return [_text_row(f"National Annex value ({annex.name or 'national_annex'}): {key} = "
                      f"{shown(key, value)} instead of the EN recommended {shown(key, en)}",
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
    factor, and what it reads: quantity (the envelope's variable), model, limit (None: the
    uplift's EQU) and the limit's clause. limit_scale, by: an estimate's (a first pass)
    against limit_scale x the limit, named in the criterion."""
    annex = check.national_annex
    criteria = [
        (
            "peak deck acceleration" + (f" ({by})" if by else ""),
            "a_deck_max",
            "moving",
            limit_scale * annex.deck_acceleration_limit[check.track],
            annex.speed_factor,
            DECK_CLAUSE,
        )
    ]
    if check.runs_vehicles:
        criteria.append(("car-body vertical acceleration", "car_body_acc_max",
                         check.vehicle_model, annex.comfort_levels[check.comfort_level],
                         1.0, COMFORT_CLAUSE))  # fmt: skip
    first = next(iter(envelopes.values()), None)
    free = [j for j in range(first.sizes.get("support", 0)) if j + 1 not in
            check.anchored_supports] if first is not None else []  # fmt: skip
    if first is not None and "support_reaction_min" in first and free:
        criteria.append(("uplift (EQU)", "support_reaction_min", "moving", None,
                         annex.speed_factor, UPLIFT_CLAUSE))  # fmt: skip
        weight = np.asarray(own_weight(check, envelopes, True)["support_reaction"], float)
        # the other loaded tracks' Phi x alpha x LM71 (SW/0) where it lifts (Table 6.11)
        extra = _other_tracks(check)
        lifted = np.array([extra * _reaction_reference(check, first, j, "support_reaction_min")[0]
                           for j in free])  # fmt: skip
    out = []
    for criterion, var, model, limit, factor, clause in criteria:
        found = []
        for (variant, train), ds in envelopes.items():
            if model not in ds.model.values:
                continue
            if limit is None:  # the uplift: every free support's EQU, per speed
                passes = _uplift_passes(check, ds, train, weight[free], free, lifted)
            else:
                values = ds[var].sel(model=model, train=train).values
                passes = np.where(np.isfinite(values), values <= limit, np.nan)
            keep = np.isfinite(passes)
            if not keep.any():
                continue
            v = eurocode.permissible_line_speed(ds.speed_kmh.values[keep],
                                                passes[keep] > 0.5, factor)  # fmt: skip
            found.append((v, train, variant))
            out.append({"criterion": criterion, "train": train, "variant": variant,
                        "v_permissible_kmh": v, "factor": factor, "quantity": var,
                        "model": model, "limit": limit, "clause": clause})  # fmt: skip
        if found:
            v, train, variant = lowest_speed(found, lambda f: f[0])
            out.append({"criterion": criterion, "train": "all", "variant": "all",
                        "v_permissible_kmh": v, "factor": factor, "by_train": train,
                        "by_variant": variant, "quantity": var, "model": model,
                        "limit": limit, "clause": clause})  # fmt: skip
    return out


def _uplift_passes(check: Check, ds, train: str, g: np.ndarray, free: list[int],
                   lifted: np.ndarray) -> np.ndarray:  # fmt: skip
    """Per speed of `ds`: 1 where no free (not anchored) support lifts off under the
    train's dynamic reactions by the EQU of `reaction_rows` (gamma_Q x ((1 + phi''/2) x the
    smallest dynamic reaction + `lifted`, the other tracks' share, <= 0) against
    gamma_G,inf x g, the favourable own weight's reactions at the supports `free`), 0
    where one does, NaN where the train did not run."""
    annex = check.national_annex
    share = eurocode.irregularity_share(check.track_maintenance)
    r = ds.support_reaction_min.sel(model="moving", train=train).values[:, free]
    traffic = (1.0 + share * ds.attrs["phi_pp"]) * np.minimum(0.0, r) + lifted[None, :]
    lift = annex.equ_gamma_q * -traffic
    ok = (lift <= annex.equ_gamma_g_inf * g[None, :]).all(axis=1).astype(float)
    return np.where(np.isfinite(r).all(axis=1), ok, np.nan)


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


#: The twist rows judged against Table A2.7's bands, and the total twist's (twist_rows)
TWIST_CLAUSE = "EN 1990 A2.4.4.2.2(2), Table A2.7"
TOTAL_TWIST_CLAUSE = "EN 1990 A2.4.4.2.2(3)"


def permissible_line_speed(check: Check, rows: list[dict[str, Any]],
                           speeds: list[dict[str, Any]]) -> dict[str, Any]:  # fmt: skip
    """The one answer to "how fast may trains run over this bridge?" (km/h): the lowest
    over every judged criterion (`_permissible`), capped by the deck twist where one is
    checked: Table A2.7's limit depends on the line speed, so a twist above t3 allows at
    most 200 km/h where it is within t2, 120 km/h within t1, none above (the largest twist
    over every design speed, the safe reading)."""
    answer = _permissible(check, rows, speeds)
    twist = [r for r in rows if r["clause"] == TWIST_CLAUSE]
    if not twist or math.isnan(answer["v_kmh"]):
        return answer
    worst = max(twist, key=lambda r: r["value"])
    limits = check.national_annex.twist_limits
    bands = [(math.inf, "t3"), (eurocode.TWIST_SPEEDS[1], "t2"), (eurocode.TWIST_SPEEDS[0], "t1")]
    cap, band = math.nan, ""
    for speed, name in bands:
        if worst["value"] <= limits[name] / 1e3 * (1 + 1e-12):
            cap, band = speed, name
            break
    reached = answer["v_kmh"] if answer["bound"] == "value" else math.inf
    if not math.isnan(cap) and not (cap < reached):
        return answer
    twist_by = (f"deck twist {1e3 * worst['value']:.3g} mm over 3 m ("
                + (f"within {band} = {limits[band]:g} mm: V <= {cap:g} km/h" if band else
                   f"above t1 = {limits['t1']:g} mm") + ", EN 1990 Table A2.7)")  # fmt: skip
    if math.isnan(cap):
        return {
            **answer,
            "v_kmh": math.nan,
            "bound": "none",
            "text": "none (deck twist)",
            "reason": f"the {twist_by}",
            "by": "deck twist (EN 1990 Table A2.7)",
        }
    return {**answer, "v_kmh": cap, "bound": "value", "text": f"{cap:g} km/h (deck twist)",
            "reason": f"the {twist_by}; without it: {answer['text']}",
            "by": "deck twist (EN 1990 Table A2.7)"}  # fmt: skip


def _permissible(check: Check, rows: list[dict[str, Any]],
                 speeds: list[dict[str, Any]]) -> dict[str, Any]:  # fmt: skip
    """The lowest permissible speed over every judged criterion but the twist's bands. A
    speed-independent criterion that fails (L / 600, an uplift by LM71, the total twist)
    allows no speed; the dynamic criteria give their permissible speeds
    (`permissible_speeds`); and where EN 1991-2 Figure 6.9 note (6) exempts the deck from a
    dynamic analysis up to 200 km/h (rules.exempt_up_to), no lower speed than that is asked
    of it, the dynamic analysis's own speed being information. Returns v_kmh (inf: a lower
    bound, the scan's top / factor; NaN: none), bound ('value', 'at least' or 'none'),
    text, reason, and what set it (`by`, in a few words; criterion, train, variant)."""
    static_fail = [r for r in rows if r["verdict"] == "FAIL" and r["unit"] != "km h-1"
                   and r["clause"] != TWIST_CLAUSE
                   and (r["model"] == "static" or r["clause"] == TOTAL_TWIST_CLAUSE)]  # fmt: skip
    overall = [p for p in speeds if p["train"] == "all"]
    bridge = check.base_bridge()
    exempt = eurocode.exempt_up_to([check.bridge(v).f1 for v in check.variants],
                                   eurocode.determinant_length(bridge.spans),
                                   len(bridge.spans) == 1,
                                   check.national_annex.figure_6_9_exemption)  # fmt: skip
    out = {"criterion": "", "train": "", "variant": "", "reason": "", "by": ""}
    if static_fail:
        first = static_fail[0]["criterion"].split(" (")[0].split(": ")[0]
        label = {UPLIFT_CLAUSE: "uplift (EQU)", TOTAL_TWIST_CLAUSE: "total twist"}.get(
            static_fail[0]["clause"], "L / 600")  # fmt: skip
        return {
            **out,
            "v_kmh": math.nan,
            "bound": "none",
            "criterion": first,
            "text": f"none ({label})",
            "reason": f"{first} fails, whatever the speed",
            "by": f"{label} ({first})",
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
                          f"allows {dyn_text}, set by the {by}: for information"}  # fmt: skip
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
        who = f"{p['by_train']}, mass {p['by_variant']}"
        if math.isnan(v):  # one reading: where it fails, and under what
            low = check.national_annex.lowest_speed_kmh
            reading = f"none (fails at the lowest design speed, {low:g} km/h; {who})"
        elif math.isinf(v):
            reading = f"{permissible_text(check, v, factor)}: every scanned speed passes"
        else:
            reading = (f"{v:g} km/h (every design speed up to {upto} passes, the next fails; "
                       f"{who})")  # fmt: skip
        row = {"criterion": f"{PERMISSIBLE} by the {p['criterion']}: {reading}",
               "clause": "EN 1991-2 6.4.6.2 (read backwards)", "value": value,
               "limit": check.line_speed_kmh, "unit": "km h-1",
               "margin": 1.0 - check.line_speed_kmh / value if value > 0 else math.nan,
               "verdict": "INFO", "train": p["by_train"], "variant": p["by_variant"],
               "model": "", "speed_kmh": math.nan}  # fmt: skip
        out.append(row)
    best = permissible_line_speed(check, rows, speeds)
    v = best["v_kmh"]
    out = exempt_speed_rows(check, envelopes, speeds, best) + out
    out.append({"criterion": f"{PERMISSIBLE}, every criterion: {best['text']} "
                             f"({best['reason']})",
                "clause": "EN 1991-2 6.4.6.2 (read backwards), Figure 6.9", "value": v,
                "limit": check.line_speed_kmh, "unit": "km h-1",
                "margin": 1.0 - check.line_speed_kmh / v if v > 0 else math.nan,
                "verdict": "INFO", **_set_by(best), "model": "",
                "speed_kmh": math.nan})  # fmt: skip
    return out


def _set_by(best: dict[str, Any]) -> dict[str, str]:
    """The train and variant the permissible speed's row names: none where Figure 6.9
    note (6) sets it (no train does; the criterion names the dynamic analysis's)."""
    if best.get("by") == EXEMPTION:
        return {"train": "", "variant": ""}
    return {"train": best["train"], "variant": best["variant"]}


def exempt_speed_rows(check: Check, envelopes, speeds: list[dict[str, Any]],
                      best: dict[str, Any]) -> list[dict[str, Any]]:  # fmt: skip
    """Where the permissible line speed rests on EN 1991-2 Figure 6.9 note (6) alone (the
    dynamic analysis, run anyway, allows less: `_permissible`), a WARN row per dynamic
    criterion that allows less than it: its largest value within the design speeds of that
    speed (up to factor x it, the largest over trains and mass variants, with its ratio to
    the limit, train, speed and variant; 'at least' where the scan stops below; the
    uplift's EQU by its own permissible speed), beside what that criterion allows. The
    code's answer stands; nobody should sign the speed, or raise the line to it, without
    reading what the analysis found. Where the check's own line speed is exempt
    (`exemption_rows` then say what the analysis found at its design speeds): nothing where
    those reach as far, and one row where the scan went no further than them but stops
    below that speed's design speeds."""
    if best.get("by") != EXEMPTION:
        return []
    exempt = best["v_kmh"]
    # the criteria that allow less (NaN, none, among them)
    short = [p for p in speeds if p["train"] == "all"
             and not p["v_permissible_kmh"] >= exempt - 1e-9]  # fmt: skip
    if not short:
        return []
    factor = check.national_annex.speed_factor

    def reach(speed_factor: float) -> str:  # the top design speed of the exempt speed
        return f"{speed_factor:g} x {exempt:g} = {speed_factor * exempt:g} km/h"

    stands = (f"{EXEMPTION} requires no dynamic analysis up to {exempt:g} km/h, so the "
              "code's answer stands")  # fmt: skip
    if decision(check)[0] is False:  # exemption_rows read the check's own design speeds
        if check.design_speed_kmh >= factor * exempt - 1e-9:
            return []
        if check.scan_top_kmh <= check.design_speed_kmh + 1e-9:  # and nothing beyond them
            lowest = lowest_speed(short)
            allows = permissible_text(check, lowest["v_permissible_kmh"], lowest["factor"])
            return [{**warn_row(
                f"{EXEMPT_SPEED}, its design speeds scanned in part: "
                f"those of {exempt:g} km/h reach {reach(factor)}, the scan stops at "
                f"{check.scan_top_kmh:g} km/h (the "
                "rows 'exempt, yet the dynamic analysis fails' above say what it found "
                f"there; the {lowest['criterion']} alone allows {allows}); {stands}: give "
                f"the check file max_speed_kmh: {factor * exempt:g} and read what the rest "
                "finds before signing the speed or raising the line to it"),
                "clause": f"{EXEMPTION}; EN 1991-2 6.4.6.2(2)"}]  # fmt: skip
    out = []
    for p in short:
        name, _, qualifier = p["criterion"].partition(" (")
        top = p["factor"] * exempt
        allows = permissible_text(check, p["v_permissible_kmh"], p["factor"])
        tail = (f"this criterion alone allows {allows}; {stands}: read this before signing "
                "the speed or raising the line to it")  # fmt: skip
        clause = p["clause"]
        row = None
        if p["limit"] is not None:
            row = _worst(envelopes, p["quantity"], p["model"],
                         dict(criterion="", clause=clause, limit=p["limit"],
                              unit="m s-2"), max_speed=top + 1e-9)  # fmt: skip
        if row is None:  # the uplift: what its EQU allows
            out.append({**warn_row(f"{EXEMPT_SPEED}: {p['criterion']} "
                                   f"allows less than {exempt:g} km/h ({p['by_train']}, "
                                   f"mass {p['by_variant']}; {tail})"),
                        "clause": f"{EXEMPTION}; {clause}"})  # fmt: skip
            continue
        ratio = row["value"] / row["limit"]
        where = f"{row['train']}, {row['speed_kmh']:g} km/h, mass {row['variant']}"
        scope = f"{qualifier.rstrip(')')}; " if qualifier else ""
        # an estimate's (a first pass) is read against a share of the limit: say which
        against = f"the {row['limit']:.3g} m/s² it is read against" if qualifier else "the limit"
        upto = reach(p["factor"])
        least = ""
        if check.scan_top_kmh < top - 1e-9:  # say what was computed
            least = "at least "
            upto = (f"the scan's top, {check.scan_top_kmh:g} km/h (those up to {upto} were "
                    "not scanned: give the check file max_speed_kmh)")  # fmt: skip
        out.append({**row, "verdict": "WARN", "clause": f"{EXEMPTION}; {clause}",
                    "criterion": f"{EXEMPT_SPEED}: {name} {least}"
                                 f"{ratio:.2f} x {against} ({scope}the largest within the "
                                 f"design speeds up to {upto}: {where}; {tail})"})  # fmt: skip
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
