"""The work of a check: one envelope job per (mass variant, train), the statics of
EN 1991-2 6.4.6.5(3), and the governing passage's full time history."""

from __future__ import annotations

import itertools
import re
from typing import TYPE_CHECKING, Any

import numpy as np

from trainbridge.bridges import BridgeBase
from trainbridge.eurocode import rules as eurocode
from trainbridge.eurocode.checkfile import Check
from trainbridge.trains import AxleTrain, Train

if TYPE_CHECKING:
    import xarray as xr

    from trainbridge.io import Record


def envelope_job(check: Check, variant: str, label: str, threads: int = 1,
                 progress=None) -> Record:  # fmt: skip
    """The envelope of one (mass variant, train), as a Record (what a job writes): the
    moving load on the 1 km/h grid and the vehicle model (if any) on its own speeds, on one
    speed_kmh coordinate (NaN where a model did not run), with the check's statics:
    u_static_full (the static deflection from every mode the bridge offers up to 30), the
    LM71 deflection, Phi and phi'' as attributes."""
    from trainbridge.envelope import envelope_record

    bridge, train = check.bridge(variant), check.train(label)
    static = statics(bridge, train, check)
    models = check.models(train)
    speeds = {m: check.speeds(bridge, train, m) for m in models}
    # eq. (6.13)'s additional damping stands in for interaction: moving loads only
    # (BridgeBase.for_load_model, applied by envelope_record)
    record = envelope_record(bridge, [train], speeds, models, threads=threads,
                             progress=progress, dt=check.dt,
                             recursion=eurocode.CHECK_RECURSION,
                             crossings=eurocode.CHECK_CROSSINGS,
                             refine=decisive(check, variant, static),
                             peaks=peak_search(check, variant, static),
                             load_distribution=check.load_distribution,
                             irregularity=check.irregularity, run_in=check.run_in,
                             deck=variant_deck(check, variant))  # fmt: skip
    record.coords["train"] = (("train",), np.array([label]), {"long_name": "train"})
    record.data["u_static_full"] = (("train",), np.array([static["u_static_full"]]), {
        "units": "m", "positive": "down", "long_name": "maximum static displacement at the "
        "first output point, every mode up to 30"})  # fmt: skip
    if bridge.has_statics:
        _add_lm71_sections(record, bridge, check.classification_factor, check.lm71_sections,
                           variant)  # fmt: skip
        if bridge.has_torsion:
            _add_reference_twist(record, check, variant)
    record.attrs.update({
        "check": check.name, "variant": variant, "mass_factor": check.mass_factor[variant],
        "f1_hz": bridge.f1, "l_phi_m": static["l_phi"], "phi_pp": static["phi_pp"],
        "dynamic_factor": static["dynamic_factor"],
        "reference_u_static_m": static["reference"],
        "reference_u_static_load": static["reference_load"],
        "track_maintenance": check.track_maintenance,
        "classification_factor": check.classification_factor, "dt_s": check.dt,
        **check.national_annex.attrs(),
    })  # fmt: skip
    return record


def variant_deck(check: Check, variant: str):
    """The moving loads' deck of a mass variant (modal basis, sections, the fast path's
    unit tables), made once per check and variant for all its trains; on a deck with
    torsion one per track (a tuple, each loaded in turn; one track: its deck)."""
    from trainbridge.envelope import Deck

    key = ("deck", variant)
    if key not in check.cache:
        bridge = check.bridge(variant)
        if bridge.is_3d:
            decks = tuple(Deck.of(bridge, track=t) for t in bridge.track_keys)
            check.cache[key] = decks if len(decks) > 1 else decks[0]
        else:
            check.cache[key] = Deck.of(bridge)
    return check.cache[key]


#: Points per span of the LM71 x Phi profile along the deck (the section-force figure).
PROFILE_PER_SPAN = 40
#: Grid step (m) of the influence lines LM71 is placed on.
LM71_STEP = 0.01


#: Static reference load models of EN 1991-2 6.4.6.5(3): name -> the prefix of its
#: envelope variables. SW/0 (6.3.3) on continuous decks only.
REFERENCE_MODELS = {"LM71": "lm71", "SW/0": "sw0"}


def reference_models(bridge: BridgeBase) -> tuple[str, ...]:
    """The static load models a deck is held to: LM71, and SW/0 on a continuous deck
    (EN 1991-2 6.3.3: SW/0 for continuous bridges)."""
    return ("LM71", "SW/0") if len(bridge.spans) > 1 else ("LM71",)


def reference_section_forces(bridge: BridgeBase, sections, alpha: float,
                             model: str = "LM71") -> dict[str, np.ndarray]:  # fmt: skip
    """LM71 x alpha (EN 1991-2 6.3.2(3)) or SW/0 x alpha (6.3.3) extremes at `sections`
    (trainbridge.sections.Sections) from the bridge's static influence lines, each
    (n_sec,): bending_moment_max (sagging), bending_moment_min (hogging, negative),
    shear_force_max (positive), shear_force_min (negative)."""
    from trainbridge.sections import SectionModel

    extreme = {"LM71": eurocode.lm71_extreme, "SW/0": eurocode.sw0_extreme}[model]
    sec = SectionModel.static(bridge, sections)
    n = round(bridge.length / LM71_STEP)
    grid = np.linspace(0.0, bridge.length, n + 1)
    m, _ = sec.influence(grid)
    # a shear jumps where the load crosses its section: each grid point takes the more
    # adverse of the load just right and just left of it (an axle right at a support is
    # then at the supremum, not 1 cm off it)
    (_, v_right), (_, v_left) = sec.influence(grid, "right"), sec.influence(grid, "left")
    step = bridge.length / n
    return {
        "bending_moment_max": extreme(m, step, alpha),
        "bending_moment_min": -extreme(-m, step, alpha),
        "shear_force_max": extreme(np.maximum(v_right, v_left), step, alpha),
        "shear_force_min": -extreme(-np.minimum(v_right, v_left), step, alpha),
    }


def reference_reactions(bridge: BridgeBase, alpha: float,
                        model: str = "LM71") -> dict[str, np.ndarray]:  # fmt: skip
    """LM71 x alpha (EN 1991-2 6.3.2(3)) or SW/0 x alpha (6.3.3) extremes of every support
    reaction (N, upward), from the reactions' static influence lines on a 1 cm grid, the
    load placed as for M and V (LM71's distributed load on the adverse parts only):
    support_reaction_max (>= 0) and support_reaction_min (<= 0: the load that lifts the
    deck most there), each (n_supports,)."""
    extreme = {"LM71": eurocode.lm71_extreme, "SW/0": eurocode.sw0_extreme}[model]
    n = round(bridge.length / LM71_STEP)
    reactions, _ = bridge.support_reactions(np.linspace(0.0, bridge.length, n + 1))
    step = bridge.length / n
    return {"support_reaction_max": extreme(reactions, step, alpha),
            "support_reaction_min": -extreme(-reactions, step, alpha)}  # fmt: skip


def reference_forces(bridge: BridgeBase, alpha: float, cache: dict, x: np.ndarray,
                     side: np.ndarray) -> tuple[np.ndarray, dict]:  # fmt: skip
    """The static references of EN 1991-2 6.4.6.5(3) (LM71 x alpha, and SW/0 x alpha on a
    continuous deck): (the profile's x, {model: (the section forces at the sections x,
    side; along the profile; the support reactions)}), cached in `cache`
    (Check.lm71_sections) by the bridge and the sections: the statics of a deck do not
    depend on its mass, so one set serves every variant and train."""
    from trainbridge.sections import Sections

    key = (bridge.describe(), bridge.length, alpha, tuple(x), tuple(side))
    if key not in cache:
        ends = bridge.supports_x
        px = np.unique(np.concatenate([np.linspace(a, b, PROFILE_PER_SPAN + 1)
                                       for a, b in itertools.pairwise(ends)]))  # fmt: skip
        pside = np.where(px >= bridge.length, -1, 1)
        here = Sections(np.asarray(x), np.asarray(side), ("",) * len(x))
        profile = Sections(px, pside, ("",) * px.size)
        cache[key] = (px, {model: (reference_section_forces(bridge, here, alpha, model),
                                   reference_section_forces(bridge, profile, alpha, model),
                                   reference_reactions(bridge, alpha, model))
                           for model in reference_models(bridge)})  # fmt: skip
    return cache[key]


def peak_search(check: Check, variant: str, static: dict[str, float]):
    """Where a check searches the speed between its grid's (envelope.moving_sweep's peaks):
    rules.peak_targets with what `decisive` judges (the deck acceleration's limit, the
    design values' references, phi'', the twist's and the uplift's limits), within
    rules.speed_window of each speed and by rules.speed_levels halvings (rules.speed_search),
    both for the smallest modal damping ratio of the variant's moving-load deck (every
    track's)."""
    share_pp, references, limit, twist, uplift = _decision_inputs(check, variant, static)
    deck = variant_deck(check, variant)
    zeta = min(float(np.min(d.basis.zeta)) for d in (deck if isinstance(deck, tuple)
                                                     else (deck,)))  # fmt: skip
    return eurocode.speed_search(zeta, limit, references, share_pp, twist, uplift)


def _decision_inputs(check: Check, variant: str, static: dict[str, float]) -> tuple:
    """(phi'' share, the design values' references, the deck acceleration's limit, the
    twist's limit or None, the uplift's limits) of one train and variant: what decisive and
    peak_search judge a sweep's values against."""
    share_pp = eurocode.irregularity_share(check.track_maintenance) * static["phi_pp"]
    references = design_references(check, variant, static["dynamic_factor"])
    uplift = uplift_limits(check, references.get("support_reaction_min"))
    twist = None
    if check.bridge(variant).has_torsion:
        annex = check.national_annex
        limit, _ = eurocode.twist_limit(check.line_speed_kmh, annex.twist_limits)
        twist = min(limit, annex.total_twist_limit / 1e3 - check.track_twist)
    limit = check.national_annex.deck_acceleration_limit[check.track]
    return share_pp, references, limit, twist, uplift


def decisive(check: Check, variant: str, static: dict[str, float]):
    """The passages a check runs again at a finer step (envelope.moving_sweep's refine, a
    function of a sweep's output and its step): rules.decisive_passages with the deck
    acceleration's limit, Phi x the static references of the design values at the moving
    loads' sections and supports (design_references), the train's phi'' share, the deck
    twist's limit and the uplift's (uplift_limits), within rules.refinement_window at
    that step; `static`: the train's `statics` (phi'', Phi)."""
    share_pp, references, limit, twist, uplift = _decision_inputs(check, variant, static)

    def passages(out: dict[str, np.ndarray], step: float) -> np.ndarray:
        """At the check's step, every criterion; at a finer one, the verdicts' (the deck
        acceleration, the twist, the uplift) only: the design values read there were
        within the bars (docs/performance.md)."""
        window = eurocode.refinement_window(check.f_max, step)
        design = references if step >= check.dt else None
        return eurocode.decisive_passages(out, window, limit, design, share_pp, twist,
                                          uplift)  # fmt: skip

    return passages


def design_references(check: Check, variant: str, phi: float) -> dict[str, np.ndarray]:
    """phi (the dynamic factor Phi) x alpha x the larger of LM71 and (continuous decks)
    SW/0 of each design effect of EN 1991-2 6.4.6.5(3) (rules.DESIGN_EFFECTS) at the moving
    loads' sections and supports, as magnitudes of the effect's sign (0 where the load
    makes none of it): what the design rows compare a train's design effect with
    (verdicts.reference_of, _reaction_reference). Empty without section forces; made once
    per check and variant."""
    key = ("design references", variant, phi)
    if key in check.cache:
        return check.cache[key]
    bridge = check.bridge(variant)
    deck = variant_deck(check, variant)
    sec = (deck[0] if isinstance(deck, tuple) else deck).sections
    out = {}
    if sec is not None and bridge.has_statics:
        _, forces = reference_forces(bridge, check.classification_factor,
                                     check.lm71_sections, sec.sections.x,
                                     sec.sections.side)  # fmt: skip
        for var in eurocode.DESIGN_EFFECTS:
            sign = -1.0 if var.endswith("_min") else 1.0
            values = [sign * np.asarray((reactions if var.startswith("support") else at)[var])
                      for at, _, reactions in forces.values()]  # fmt: skip
            out[var] = phi * np.maximum(0.0, np.max(values, axis=0))
    check.cache[key] = out
    return out


def uplift_limits(check: Check, phi_lift: np.ndarray | None) -> np.ndarray | None:
    """Per support, the magnitude of (1 + phi''/2) x the smallest dynamic reaction (N) at
    which it lifts off by the uplift's EQU (verdicts.reaction_rows, _uplift_passes:
    gamma_Q x (that + the other tracks' lift) against gamma_G,inf x G): gamma_G,inf G /
    gamma_Q - the other tracks' Phi x alpha x LM71 (SW/0) lift (`phi_lift`, Phi x the
    references' magnitudes; rules.tracks_loaded), with G the favourable own weight's
    reaction (the check file's own_weight.favourable, else m g of the lower mass, as
    verdicts.own_weight); inf at an anchored support. None without section forces; made
    once per check."""
    key = ("uplift limits", None if phi_lift is None else tuple(phi_lift))
    if key in check.cache:
        return check.cache[key]
    check.cache[key] = _uplift_limits(check, phi_lift)
    return check.cache[key]


def _uplift_limits(check: Check, phi_lift: np.ndarray | None) -> np.ndarray | None:
    from trainbridge.sections import SectionModel

    variant = min(check.variants, key=lambda v: check.mass_factor[v])
    deck = variant_deck(check, variant)
    sec = (deck[0] if isinstance(deck, tuple) else deck).sections
    if sec is None or phi_lift is None:
        return None
    if "favourable" in check.own_weight:
        model = SectionModel.static(check.base_bridge(), sec.sections)
        weight = model.uniform_load_effects(check.own_weight["favourable"])["support_reaction"]
    else:
        weight = sec.self_weight_reactions()
    annex = check.national_annex
    extra = eurocode.tracks_loaded(check.tracks) - 1.0
    bound = annex.equ_gamma_g_inf * np.asarray(weight, float) / annex.equ_gamma_q
    bound = bound - extra * np.asarray(phi_lift, float)
    anchored = np.array([j + 1 in check.anchored_supports for j in range(bound.size)])
    return np.where(anchored, np.inf, bound)


def _add_lm71_sections(record: Record, bridge: BridgeBase, alpha: float, cache: dict,
                       variant: str) -> None:  # fmt: skip
    """lm71_* (and, on a continuous deck, sw0_*) on the envelope's sections and on a
    profile along the deck (x_profile). `cache` (Check.lm71_sections): the forces already
    found for (variant, sections) by another train's job of the same check (they depend on
    the bridge and the sections, not on the train)."""
    from trainbridge.sections import VARIABLES

    x = record.coords["section_x"][1]
    side = record.coords["section_side"][1]
    px, forces = reference_forces(bridge, alpha, cache, x, side)
    for model, (at, along, reactions) in forces.items():
        prefix = REFERENCE_MODELS[model]
        clause = "EN 1991-2 6.3.2(3)" if model == "LM71" else "EN 1991-2 6.3.3, Table 6.1"
        for name, (units, long_name) in VARIABLES.items():
            text = f"{long_name} under {model} x alpha ({clause}), static"
            record.data[f"{prefix}_{name}"] = (("section",), at[name], {
                "units": units, "long_name": text})  # fmt: skip
            record.data[f"{prefix}_{name}_profile"] = (("x_profile",), along[name], {
                "units": units, "long_name": text + ", along the deck"})  # fmt: skip
        for name, long_name in (("support_reaction_max", "largest support reaction"),
                                ("support_reaction_min", "smallest support reaction (negative: "
                                 "the load lifts the deck there)")):  # fmt: skip
            record.data[f"{prefix}_{name}"] = (("support",), reactions[name], {
                "units": "N", "long_name": f"{long_name} under {model} x alpha ({clause}), "
                "static, placed on the reaction's influence line"})  # fmt: skip
    record.coords["x_profile"] = (("x_profile",), px, {
        "units": "m", "long_name": "position along the deck (LM71 profile)"})  # fmt: skip


def reference_twist(bridge: BridgeBase, decks, alpha: float,
                    model: str = "LM71") -> dict[str, np.ndarray]:  # fmt: skip
    """LM71 x alpha (or SW/0 x alpha) on each loaded track in turn, placed on the twist's
    influence line at every twist point (as for M and V), the largest and the smallest over
    the tracks: twist_max, twist_min (m over 3 m), each (n_points,). decks: the Deck of
    every track (their TwistModels)."""
    extreme = {"LM71": eurocode.lm71_extreme, "SW/0": eurocode.sw0_extreme}[model]
    n = round(bridge.length / LM71_STEP)
    grid = np.linspace(0.0, bridge.length, n + 1)
    step = bridge.length / n
    hi, lo = [], []
    for deck in decks:
        eta = deck.twist.influence(grid)
        hi.append(extreme(eta, step, alpha))
        lo.append(-extreme(-eta, step, alpha))
    return {"twist_max": np.max(hi, axis=0), "twist_min": np.min(lo, axis=0)}


def _add_reference_twist(record: Record, check: Check, variant: str) -> None:
    """lm71_twist_max / _min (and sw0_ on a continuous deck) on the envelope's twist points,
    each track loaded in turn (found once per check: the statics do not depend on the
    mass)."""
    bridge = check.bridge(variant)
    decks = variant_deck(check, variant)
    decks = decks if isinstance(decks, tuple) else (decks,)
    key = ("twist", bridge.describe(), check.classification_factor)
    if key not in check.cache:
        check.cache[key] = {m: reference_twist(bridge, decks, check.classification_factor, m)
                            for m in reference_models(bridge)}  # fmt: skip
    for model, values in check.cache[key].items():
        clause = "EN 1991-2 6.3.2(3)" if model == "LM71" else "EN 1991-2 6.3.3, Table 6.1"
        for name, value in values.items():
            record.data[f"{REFERENCE_MODELS[model]}_{name}"] = (("twist_point",), value, {
                "units": "m", "long_name": f"deck twist over 3 m at the gauge under {model} x "
                f"alpha ({clause}) on each track in turn, static"})  # fmt: skip


#: Points per span where the LM71 deflection is sought (its largest value in the span)
DEFLECTION_POINTS = 20


def span_deflections(bridge: BridgeBase, alpha: float) -> list[tuple[float, float, str]]:
    """The largest static deflection (m, downward) of each span under LM71 x alpha
    (EN 1991-2 6.3.2(3)) or, on a continuous deck, SW/0 x alpha where it gives more
    (6.3.3), each placed where it gives the most for each of DEFLECTION_POINTS + 1 points of
    the span, from the deflection influence lines of the modes (up to 30): one
    (deflection, x, 'LM71' or 'SW/0') per span."""
    basis = bridge.basis(int(min(30, bridge.max_modes)))
    grid = np.arange(0.0, bridge.length + 0.5 * LM71_STEP, LM71_STEP)
    phi = basis.phi(grid)
    continuous = len(bridge.spans) > 1
    # on a deck with torsion, along each track under its own load: + e^2 theta per torque
    tracks = bridge.tracks if bridge.has_torsion and bridge.has_statics else (0.0,)
    out = []
    for a, b in itertools.pairwise(bridge.supports_x):
        xs = np.linspace(a, b, DEFLECTION_POINTS + 1)[1:-1]
        bend = phi @ (basis.phi(xs) / basis.omega**2).T  # sum_n phi_n(s) phi_n(x) / w_n^2
        twist = bridge.torsion_influence(xs, grid) if any(tracks) else 0.0
        best = None
        for e in tracks:
            values, which = eurocode.reference_extremes(bend + e * e * twist, LM71_STEP, alpha,
                                                        continuous)  # fmt: skip
            i = int(np.argmax(values))
            if best is None or values[i] > best[0]:
                best = (float(values[i]), float(xs[i]), str(which[i]))
        out.append(best)
    return out


def statics(bridge: BridgeBase, train: Train | AxleTrain, check: Check) -> dict[str, float]:
    """Static quantities of EN 1991-2 6.4.6.5(3) for one bridge variant and train: L_Phi,
    Phi (2 or 3), phi'' at the line speed, the reference deflection (LM71 x alpha, or SW/0
    x alpha on a continuous deck where larger) and the train's static deflection at the
    first output point (modes up to 30, or all the bridge offers)."""
    from trainbridge.postprocess import static_deflection

    key = ("statics", bridge.describe(), bridge.f1, bridge.mass)
    if key not in check.cache:  # the same for every train of a variant
        n = int(min(30, bridge.max_modes))
        basis = bridge.basis(n)
        x = float(bridge.outputs[0])
        l_phi = eurocode.determinant_length(bridge.spans)
        reference, which = eurocode.reference_static_deflection(
            basis, x, check.classification_factor, len(bridge.spans) > 1
        )
        check.cache[key] = (basis, x, {
            "l_phi": l_phi,
            "dynamic_factor": eurocode.dynamic_factor(l_phi, check.track_maintenance),
            "phi_pp": eurocode.phi_irregularity(l_phi, bridge.f1, check.line_speed_kmh / 3.6),
            "reference": reference,
            "reference_load": which,
        })  # fmt: skip
    basis, x, out = check.cache[key]
    offsets, loads = np.asarray(train.axle_offsets), np.asarray(train.axle_loads)
    return {**out, "u_static_full": static_deflection(basis, offsets, loads, x)}


def governing_passage(check: Check, row: dict[str, Any]) -> xr.Dataset:
    """The full time history of the passage that governs `row` (its variant, train, model
    and speed), as `simulate` writes it."""
    from trainbridge.parameters import SimulationParameters
    from trainbridge.simulation import run

    params = SimulationParameters(model=row["model"], speed_kmh=float(row["speed_kmh"]),
                                  dt=check.dt)  # fmt: skip
    bridge = check.bridge(row["variant"])
    track = None
    if bridge.is_3d:  # the loaded track the deck row names ("track k loaded")
        found = re.search(r"\(track (\d+) loaded", row["criterion"])
        track = bridge.track_keys[int(found.group(1)) - 1 if found else 0]
    ds = run(
        params,
        train=check.train(row["train"]),
        bridge=bridge,
        load_distribution=check.load_distribution,
        irregularity=check.irregularity,
        run_in=check.run_in,
        track=track,
    )
    # the variant's factor on the bridge file's mass (the simulation's own mass_factor is the
    # vehicles' scale of the paper's studies, 1 here)
    ds.attrs.update({"check": check.name, "variant": row["variant"],
                     "bridge_mass_factor": float(check.mass_factor[row["variant"]]),
                     "governs": row["criterion"]})  # fmt: skip
    if track is not None:
        number = bridge.track_keys.index(track) + 1
        ds.attrs["loaded_track"] = (f"{number} (e = {track:+g} m)" if isinstance(track, float)
                                    else f"{number} ({track})")  # fmt: skip
    return ds
