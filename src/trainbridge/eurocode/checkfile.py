"""The check file: what a Eurocode dynamic check of one bridge asks for.

A check file (YAML, SI units but speeds in km/h):

    bridge: config/bridges/liu2009.yaml
    mass_factor: {lower: 0.9, upper: 1.1}  # EN 1991-2 6.4.6.3.2, on the bridge file's mass
    track: ballasted                        # or direct_fastening (EN 1990 A2.4.4.2.1)
    line_speed_kmh: 300                     # maximum line speed at the site
    trains: [hslm, etr500y]                 # catalogue names, sets, files (default [hslm])
    damping: {en1991-2: prestressed_concrete}   # or a ratio; default: the bridge file's
    vehicle_model: c                        # optional: interaction + comfort, trains with
                                            # vehicle data
    classification_factor: 1.0              # alpha of LM71 (EN 1991-2 6.3.2(3))
    track_maintenance: careful              # careful (Phi2, phi''/2) or standard (Phi3, phi'')
    comfort_level: very_good                # very_good, good or acceptable (Table A2.9)
    load_distribution: {sleeper_spacing: 0.6, ballast_depth: 0.35, sleeper_width: 0.25}
                                            # optional, EN 1991-2 6.3.6 (trainbridge.track)
    irregularity: sine:0.001:20             # optional: the rail profile the vehicle models
                                            # run over (or a CSV file); run_in: 200 (m)
    max_speed_kmh: 420                      # top of the speed scan (default 1.2 x the
                                            # line speed): the permissible line speed is
                                            # sought up to it / 1.2

`load_check` validates it and reads its bridge and trains once; the `Check` it returns
holds them for every job of the check.
"""

from __future__ import annotations

import math
import os
import sys
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import numpy as np

from trainbridge._fields import as_number, load_yaml
from trainbridge.bridges import BridgeBase, load_bridge
from trainbridge.bridges import damping as damping_rules
from trainbridge.errors import InputError
from trainbridge.eurocode import rules as eurocode
from trainbridge.irregularity import Irregularity, run_in_for
from trainbridge.irregularity import is_file_spec as is_irregularity_file
from trainbridge.irregularity import parse as parse_irregularity
from trainbridge.schemas import validate
from trainbridge.track import LoadDistribution
from trainbridge.track import parse as parse_distribution
from trainbridge.trains import AxleTrain, Train, is_file_spec, load_train, names, train_label

#: Speed steps (km/h), the tool's choice: the moving load every 1 km/h; a vehicle model every
#: 5 km/h, and every 1 km/h within +-5 % of each predicted resonance (EN 1991-2 6.4.6.2 asks
#: for a series of speeds with smaller steps near resonance, and gives no step size)
MOVING_STEP, VEHICLE_STEP, FINE_STEP = 1.0, 5.0, 1.0
#: ... within this share of each resonance speed the vehicle models' fine step
FINE_BAND = 0.05


@dataclass(frozen=True)
class Check:
    """A validated check file, with its inputs loaded once: the bridge (with the check's
    damping, if it gives one) and every train."""

    name: str
    path: str
    bridge_file: str
    reference_bridge: BridgeBase  # the bridge file's, with the check's damping
    loaded_trains: dict[str, Train | AxleTrain]  # label -> train
    mass_factor: dict[str, float]  # variant -> factor on the bridge file's mass
    track: str
    line_speed_kmh: float
    trains: tuple[str, ...]  # as read (files resolved against the check file's folder)
    vehicle_model: str | None
    classification_factor: float
    track_maintenance: str
    comfort_level: str
    description: str = ""
    deck_type: str = ""  # EN 1991-2 Table 6.6 type: given, or the damping rule's
    bridge_frequency_range: str = "en1991-2"  # the bridge file's (a check uses en1991-2)
    max_speed_kmh: float = 0.0  # top of the speed scan (0: 1.2 x the line speed)
    load_distribution: LoadDistribution | None = None  # None: point loads
    irregularity: Irregularity | None = None  # the rail profile (vehicle models); None: smooth
    run_in: float = 0.0  # m before the deck (trainbridge.irregularity.run_in_for)
    #: the nationally determined values (EN recommended by default; `national_annex:`)
    national_annex: eurocode.NationalAnnex = field(default_factory=eurocode.NationalAnnex)
    #: what the bridge model assumes (a line's row: supports, uniform section, EI or f1)
    simplifications: tuple[str, ...] = ()
    #: where the user gives the deck type (a check file's field, a line's column)
    deck_type_field: str = "the check file's 'deck_type'"
    #: the permanent load per length given (N/m): 'favourable' and/or 'unfavourable' (the
    #: reactions and reversed effects; where absent, m g of the lower / upper mass)
    own_weight: dict[str, float] = field(default_factory=dict)
    #: supports (1-based) whose bearings hold tension: an uplift there is INFO, not a FAIL
    anchored_supports: tuple[int, ...] = ()
    #: the tracks the deck carries (a 2-D beam: one loaded; with torsion: each in turn)
    tracks: int = 1
    #: what the input's plausibility checks warned (a line inventory's row): WARN rows
    input_warnings: tuple[str, ...] = ()
    #: the track's own twist over 3 m on the deck, unloaded (m; 0: a straight track)
    track_twist: float = 0.0

    @cached_property
    def f_max(self) -> float:
        """The highest frequency (Hz) of the deck acceleration's range, of the lightest
        mass variant (EN 1990 A2.4.4.2.1(4)P: max(30 Hz, 1.5 f1, f3))."""
        return max(self.bridge(v).cutoff_frequency for v in self.variants)

    @cached_property
    def dt(self) -> float:
        """The time step (s) of every passage of the check: 1 ms, finer where the highest
        frequency of the range (f_max of the lightest mass variant) needs it
        (rules.check_time_step)."""
        return eurocode.check_time_step(self.f_max)

    @cached_property
    def lm71_sections(self) -> dict:
        """The LM71 section forces found so far, by (variant, alpha, sections): the same for
        every train of a variant (trainbridge.eurocode.jobs fills it)."""
        return {}

    @cached_property
    def cache(self) -> dict:
        """Work found once per check and shared by its trains (trainbridge.eurocode.jobs
        fills it): each mass variant's bridge, decks and statics."""
        return {}

    @property
    def design_speed_kmh(self) -> float:
        """The maximum design speed, 1.2 x the maximum line speed (EN 1991-2 6.4.6.2(2); the
        National Annex's factor where it sets one)."""
        return self.national_annex.speed_factor * self.line_speed_kmh

    @property
    def scan_top_kmh(self) -> float:
        """The top of the speed scan (km/h): max_speed_kmh, at least the design speed."""
        return max(self.max_speed_kmh, self.design_speed_kmh)

    @property
    def notes(self) -> tuple[str, ...]:
        """What the file asks for and cannot be done, or what may make the check
        unconservative (WARN lines and rows)."""
        notes = []
        if self.vehicle_model and not self.runs_vehicles:
            notes.append(f"vehicle_model '{self.vehicle_model}' asked for, but no train of the "
                         f"check has vehicle data ({', '.join(self.train_labels)} are axle "
                         "loads): the interaction and comfort rows are left out; add a train "
                         "with vehicle data, e.g. etr500y")  # fmt: skip
        notes += self._damping_notes()
        damping = self.reference_bridge.damping
        if damping.structural is not None and len(self.reference_bridge.spans) > 1:
            span = max(self.reference_bridge.spans)
            notes.append(f"the additional damping of EN 1991-2 eq. (6.13) on a continuous "
                         f"deck: Figure 6.15 gives it for simply supported spans, and it was "
                         f"taken at the longest span, L = {span:g} m ({damping.description}); "
                         "it may overstate the damping of the moving-load runs "
                         "(unconservative): justify it or leave 'additional' out")  # fmt: skip
        notes += self._own_weight_notes()
        notes += [f"the inventory warned: {w} (the verdict rests on it)"
                  for w in self.input_warnings]  # fmt: skip
        spans = self.reference_bridge.spans
        short = len(spans) == 1 and spans[0] < eurocode.HSLM_A_MIN_SPAN
        hslm_a = [t for t in self.train_labels if t.startswith("hslm-a")]
        hslm_b = [t for t in self.train_labels if t.startswith("hslm-b")]
        if short and hslm_a:
            notes.append(f"a simply supported span of {spans[0]:g} m: HSLM-A applies from "
                         f"{eurocode.HSLM_A_MIN_SPAN:g} m (EN 1991-2 6.4.6.1.1, Table 6.4); its "
                         "rows lie outside its validity, the HSLM-B and other trains' rows "
                         "are the check")  # fmt: skip
        if hslm_b and not short:
            notes.append("HSLM-B applies to simply supported spans below "
                         f"{eurocode.HSLM_A_MIN_SPAN:g} m (EN 1991-2 6.4.6.1.1, Table 6.4): "
                         f"the rows of {', '.join(hslm_b)} lie outside its validity")  # fmt: skip
        return tuple(notes)

    def _own_weight_notes(self) -> list[str]:
        """WARN where a given own weight errs on the unsafe side of the mass estimates: a
        favourable one above m g of the lower mass (it may overstate what holds a bearing
        down), an unfavourable one below m g of the upper mass (the largest reactions)."""
        from trainbridge.sections import GRAVITY

        bridge = self.reference_bridge
        per_length = bridge.mass * GRAVITY / bridge.length  # N/m, the mean
        out = []
        for key, pick, word in (("favourable", min, "above"), ("unfavourable", max, "below")):
            if key not in self.own_weight:
                continue
            mg = per_length * pick(self.mass_factor.values())
            given = self.own_weight[key]
            if (given > mg * (1 + 1e-9)) if key == "favourable" else (given < mg * (1 - 1e-9)):
                out.append(f"own_weight.{key} = {given / 1e3:g} kN/m is {word} m g of the "
                           f"{'lower' if key == 'favourable' else 'upper'} mass estimate "
                           f"({mg / 1e3:.4g} kN/m, the deck's mean): it may make the "
                           f"{'uplift' if key == 'favourable' else 'largest reactions'} "
                           "unconservative; justify it")  # fmt: skip
        return out

    def _damping_notes(self) -> list[str]:
        """WARN where the damping is above EN 1991-2 Table 6.6's lower limit (6.4.6.3.1),
        or where it cannot be compared with it (no deck type)."""
        damping = self.reference_bridge.damping
        span = max(self.reference_bridge.spans)
        if not self.deck_type:
            if damping.deck_type:
                return []
            return [f"damping not compared with EN 1991-2 Table 6.6 (6.4.6.3.1): give "
                    f"{self.deck_type_field} (steel_composite, prestressed_concrete, "
                    "reinforced_concrete or filler_beam)"]  # fmt: skip
        limit = damping_rules.table_6_6(self.deck_type, span)
        base = damping.structural or damping
        bridge = self.reference_bridge
        zeta = base.ratios(bridge.circular_frequencies(bridge.default_n_modes()))
        if float(np.max(zeta)) <= limit * (1 + 1e-9):
            return []
        return [f"damping {100 * float(np.max(zeta)):.4g} % is above the lower limit "
                f"{100 * limit:.4g} % of EN 1991-2 Table 6.6 (6.4.6.3.1) for {self.deck_type} "
                f"at L = {span:g} m: the accelerations may be underestimated (unconservative); "
                f"use damping: {{en1991-2: {self.deck_type}}} unless the higher value is "
                "justified"]  # fmt: skip

    @property
    def runs_vehicles(self) -> bool:
        """A vehicle model is asked for and some train has the vehicle data it needs."""
        return bool(self.vehicle_model) and any(
            isinstance(t, Train) for t in self.loaded_trains.values()
        )

    @property
    def variants(self) -> tuple[str, ...]:
        return tuple(self.mass_factor)

    def base_bridge(self) -> BridgeBase:
        """The bridge at the bridge file's mass, with the check's damping (read once)."""
        return self.reference_bridge

    def bridge(self, variant: str) -> BridgeBase:
        """The bridge of a mass variant ('lower' or 'upper'), made once."""
        if variant not in self.mass_factor:
            raise InputError(f"check '{self.name}': unknown variant '{variant}' (accepted: "
                             f"{', '.join(self.variants)})")  # fmt: skip
        key = ("bridge", variant)
        if key not in self.cache:
            self.cache[key] = self.base_bridge().with_mass_factor(self.mass_factor[variant])
        return self.cache[key]

    def train(self, label: str) -> Train | AxleTrain:
        if label not in self.train_labels:
            raise InputError(f"check '{self.name}': unknown train '{label}' (accepted: "
                             f"{', '.join(self.train_labels)})")  # fmt: skip
        return self.loaded_trains[label]

    @property
    def train_specs(self) -> dict[str, str]:
        """Train label (catalogue name or file stem) -> what load_train reads."""
        return {train_label(t): t for t in names(",".join(self.trains))}

    @property
    def train_labels(self) -> tuple[str, ...]:
        return tuple(self.loaded_trains)

    def models(self, train: Train | AxleTrain) -> tuple[str, ...]:
        if self.vehicle_model and isinstance(train, Train):
            return ("moving", self.vehicle_model)
        return ("moving",)

    @property
    def speed_steps(self) -> str:
        """How the speeds were chosen, in words (the summary and the report)."""
        step = f"{MOVING_STEP:g} km/h"
        text = (f"every {step} for the moving loads, and more speeds between those near each "
                "peak that could decide a verdict or a design value, halving the "
                f"{step} step down to 1/{2 ** eurocode.SPEED_REFINE_LEVELS:g} of it (to "
                f"1/{2 ** eurocode.SPEED_REFINE_MAX_LEVELS:g} where the deck's smallest damping "
                "ratio allows a sharper resonance lobe); a peak is searched where it lies "
                f"within {100 * eurocode.SPEED_REFINE_WINDOW:g} % below its limit, its train's "
                f"largest or its reference, or within {eurocode.LOBE_MARGIN:g} x the most such "
                f"a lobe can be read low between speeds {step} apart, where that is "
                "more")  # fmt: skip
        if self.vehicle_model:
            text += (f"; every {VEHICLE_STEP:g} km/h for vehicle model {self.vehicle_model} and "
                     f"every {FINE_STEP:g} km/h within +-{100 * FINE_BAND:g} % of each "
                     "resonance speed f_n D / i")  # fmt: skip
        return text + (" (EN 1991-2 6.4.6.2: smaller steps near resonance; the steps are the "
                       "tool's choice)")  # fmt: skip

    def speeds(self, bridge: BridgeBase, train: Train | AxleTrain, model: str) -> np.ndarray:
        """Speeds (km/h): 40 m/s to the top of the scan (1.2 x line speed unless the file
        asks for more); every 1 km/h for the moving load, else every 5 km/h and every 1 km/h
        within +-5 % of f_n D / i (modes up to the cut-off)."""
        annex = self.national_annex
        top = self.scan_top_kmh / annex.speed_factor  # as a line speed
        if model == "moving":
            return eurocode.design_speeds(top, step=MOVING_STEP, annex=annex)
        resonances = eurocode.bridge_resonance_speeds(bridge, train.characteristic_length)
        return eurocode.design_speeds(top, resonances, step=VEHICLE_STEP,
                                      fine_step=FINE_STEP, band=FINE_BAND,
                                      annex=annex)  # fmt: skip


def input_path(spec: str, folder: Path, where: str, field: str) -> str:
    """A file named in a check file: relative to the check file's folder (as a bridge
    file's `file:` is to the bridge file). A path that exists only relative to the current
    folder (how check files were read before) is still taken, with a WARN line."""
    path = Path(str(spec))
    if path.is_absolute():
        return str(path)
    beside = os.path.normpath(folder / path)
    if not Path(beside).exists() and path.exists():
        rel = os.path.relpath(path, folder)
        print(f"trainbridge: WARN: {where}: field '{field}': '{spec}' is read relative to the "
              f"current folder; paths in a check file are relative to the file: write "
              f"'{rel}'", file=sys.stderr)  # fmt: skip
        return str(path)
    return beside


def needs_hslm_b(spans: tuple[float, ...], trains) -> bool:
    """Whether a simply supported span below 7 m has only HSLM-A trains (EN 1991-2
    6.4.6.1.1, Table 6.4 asks for HSLM-B there); `trains`: the train labels."""
    return (len(spans) == 1 and spans[0] < eurocode.HSLM_A_MIN_SPAN
            and all(label.startswith("hslm-a") for label in trains))  # fmt: skip


def refuse_hslm_a_alone(spans: tuple[float, ...], trains, where: str) -> None:
    """InputError where a simply supported span below 7 m has only HSLM-A trains
    (`needs_hslm_b`); `trains`: the train labels."""
    if needs_hslm_b(spans, trains):
        raise InputError(f"{where}: field 'trains': a simply supported span of {spans[0]:g} m "
                         "needs HSLM-B (EN 1991-2 6.4.6.1.1, Table 6.4: N forces of 170 kN at "
                         "a spacing d, from Figure 6.14), whose N and d could not be confirmed "
                         "here: add trains: [hslm-b:N:D] with N and D read from Figure 6.14, "
                         "or an axle-load train file")  # fmt: skip


def own_weight_of(value, where: str) -> dict[str, float]:
    """The check file's `own_weight:` block: {favourable, unfavourable} permanent loads per
    length (N/m, > 0; favourable at most unfavourable); {} where absent."""
    if value is None:
        return {}
    if not isinstance(value, dict) or not value or set(value) - {"favourable", "unfavourable"}:
        raise InputError(f"{where}: field 'own_weight' must be {{favourable: N/m, unfavourable: "
                         f"N/m}} (either or both), got {value!r}")  # fmt: skip
    out = {}
    for key, raw in value.items():
        v = as_number(raw)
        if v is None or not (math.isfinite(v) and 0.0 < v <= 5e6):
            raise InputError(f"{where}: field 'own_weight.{key}' must be a load per length in "
                             f"(0, 5e6] N/m, got {raw!r}")  # fmt: skip
        out[key] = float(v)
    if out.get("favourable", 0.0) > out.get("unfavourable", math.inf):
        raise InputError(f"{where}: field 'own_weight': favourable ({out['favourable']:g} N/m) "
                         f"is above unfavourable ({out['unfavourable']:g} N/m)")  # fmt: skip
    return out


def anchored_supports_of(value, n_supports: int, where: str) -> tuple[int, ...]:
    """The check file's `anchored_supports:` (support numbers 1 .. n_supports)."""
    if value is None:
        return ()
    items = value if isinstance(value, list) else [value]
    out = []
    for raw in items:
        v = as_number(raw)
        if v is None or v != int(v) or not 1 <= v <= n_supports:
            raise InputError(f"{where}: field 'anchored_supports' must list support numbers "
                             f"from 1 to {n_supports} (the bridge's supports), got "
                             f"{value!r}")  # fmt: skip
        out.append(int(v))
    return tuple(sorted(set(out)))


def tracks_of(value, where: str, bridge: BridgeBase | None = None) -> int:
    """The tracks a deck carries: a whole number from 1 to 8 (default 1, or the bridge's
    cross-section's tracks, which a count given must equal)."""
    given = () if bridge is None or bridge.cross_section is None else bridge.cross_section.tracks
    v = (len(given) or 1) if value is None else as_number(value)
    if v is None or v != int(v) or not 1 <= v <= 8:
        raise InputError(f"{where}: field 'tracks' must be the number of tracks on the deck, a "
                         f"whole number from 1 to 8, got {value!r}")  # fmt: skip
    if given and int(v) != len(given):
        listed = ", ".join(f"{e:g}" for e in given)
        raise InputError(f"{where}: field 'tracks' is {int(v)}, but the bridge file's "
                         f"cross_section.tracks has {len(given)} ({listed} m): give one count "
                         "(or leave 'tracks' out)")  # fmt: skip
    return int(v)


def track_twist_of(value, where: str) -> float:
    """The track's own twist over 3 m (mm in the file, m returned), 0 to 20 mm."""
    v = 0.0 if value is None else as_number(value)
    if v is None or not (math.isfinite(v) and 0.0 <= v <= 20.0):
        raise InputError(
            f"{where}: field 'track_twist' must be the track's own twist over 3 m "
            f"when unloaded, 0 to 20 mm (0: a straight track), got {value!r}"
        )
    return float(v) / 1e3


def classification_factor_of(value, where: str) -> float:
    """The factor alpha of LM71, one of EN 1991-2 6.3.2(3)'s values; InputError else."""
    alpha = as_number(value)
    if alpha is None or not any(abs(alpha - a) < 1e-9 for a in eurocode.CLASSIFICATION_FACTORS):
        listed = ", ".join(f"{a:g}" for a in eurocode.CLASSIFICATION_FACTORS)
        raise InputError(f"{where}: field 'classification_factor' must be one of {listed} "
                         f"(EN 1991-2 6.3.2(3)), got {value!r}")  # fmt: skip
    return float(alpha)


def scan_top_of(value, speed_kmh: float, speed_field: str, where: str,
                factor: float = eurocode.SPEED_FACTOR) -> float:  # fmt: skip
    """`max_speed_kmh`, the top of the speed scan (km/h): from 1.2 x the speed checked
    (`speed_field`; `factor`: a National Annex's) to 1000 km/h; None: 1.2 x that speed."""
    design = factor * speed_kmh
    scan = design if value is None else as_number(value)
    if scan is None or not (math.isfinite(scan) and design - 1e-9 <= scan <= 1000):
        raise InputError(f"{where}: field 'max_speed_kmh' must be a speed from {factor:g} x "
                         f"{speed_field} = {design:g} to 1000 km/h (the top of the speed "
                         f"scan), got {value!r}")  # fmt: skip
    return float(scan)


def line_speed_of(value, where: str, annex: eurocode.NationalAnnex, key: str) -> float:
    """A line speed (km/h) whose design speed (factor x it) is above the lowest design
    speed (EN 1991-2 6.4.6.2), at most 1000 km/h; InputError names `key`."""
    low = annex.lowest_speed_kmh / annex.speed_factor
    speed = as_number(value)
    if speed is None or not (math.isfinite(speed) and low < speed <= 1000):
        raise InputError(f"{where}: field '{key}' must be a speed in ({low:g}, 1000] km/h "
                         f"(the design speeds run from {annex.lowest_speed_kmh:g} km/h to "
                         f"{annex.speed_factor:g} x it), got {value!r}")  # fmt: skip
    return float(speed)


def _run_in(irregularity: Irregularity | None, value, where: str) -> float:
    number = None if value is None else as_number(value)
    if value is not None and number is None:
        raise InputError(f"{where}: field 'run_in' must be a length >= 0 (m), got {value!r}")
    try:
        return run_in_for(irregularity, number)
    except InputError as exc:
        raise InputError(f"{where}: field {exc}") from None


def load_check(path: str | Path) -> Check:
    """Read and validate a check file; InputError names the field and the accepted values."""
    data = load_yaml(path, "check")
    where = f"check file '{path}'"
    validate(data, "check", where)  # fields, kinds, accepted values (schemas/check)
    folder = Path(path).parent
    bridge_file = input_path(data["bridge"], folder, where, "bridge")
    bridge = load_bridge(bridge_file)  # errors name the bridge file
    masses = data["mass_factor"]
    if not isinstance(masses, dict) or set(masses) != {"lower", "upper"}:
        raise InputError(f"{where}: field 'mass_factor' must be {{lower: F, upper: F}}, factors "
                         "on the bridge file's mass (EN 1991-2 6.4.6.3.2)")  # fmt: skip
    factors = {k: as_number(masses[k]) for k in ("lower", "upper")}
    for key, value in factors.items():
        if value is None or not (math.isfinite(value) and value > 0):
            raise InputError(f"{where}: field 'mass_factor.{key}' must be a number > 0, got "
                             f"{masses[key]!r}")  # fmt: skip
    if factors["lower"] > factors["upper"]:
        raise InputError(f"{where}: field 'mass_factor': lower ({factors['lower']:g}) is above "
                         f"upper ({factors['upper']:g})")  # fmt: skip
    if factors["lower"] == factors["upper"]:
        factors = {"nominal": factors["lower"]}
    track = data["track"]
    annex = eurocode.national_annex_of(data.get("national_annex"), where)
    line_speed = line_speed_of(data["line_speed_kmh"], where, annex, "line_speed_kmh")
    trains = data.get("trains", ["hslm"])
    if isinstance(trains, str):
        trains = [trains]
    if not isinstance(trains, list) or not trains or not all(isinstance(t, str) for t in trains):
        raise InputError(f"{where}: field 'trains' must list train names or files "
                         "(e.g. [hslm, etr500y])")  # fmt: skip
    # files relative to the check file; every train read once (unknown names list the known)
    trains = [input_path(t, folder, where, "trains") if is_file_spec(t) else t for t in trains]
    loaded = {train_label(spec): load_train(spec) for spec in names(",".join(trains))}
    refuse_hslm_a_alone(bridge.spans, loaded, where)
    if data.get("damping", "bridge") != "bridge":
        bridge = bridge.with_damping(damping_rules.parse(data["damping"], where, max(bridge.spans)))
    deck_type = str(data.get("deck_type", bridge.damping.deck_type))
    if bridge.damping.deck_type and deck_type != bridge.damping.deck_type:
        raise InputError(f"{where}: field 'deck_type' is {deck_type!r}, but the damping rule "
                         f"is Table 6.6 for {bridge.damping.deck_type!r}: give one deck "
                         "type")  # fmt: skip
    # EN 1990 A2.4.4.2.1(4)P's frequency range, whatever the bridge file's (its 'liu2009'
    # reading serves the paper's studies)
    bridge_range = bridge.frequency_range
    if bridge_range != "en1991-2":
        bridge = bridge._replace(frequency_range="en1991-2")
    model = data.get("vehicle_model")
    alpha = classification_factor_of(data.get("classification_factor", 1.0), where)
    scan = scan_top_of(data.get("max_speed_kmh"), line_speed, "line_speed_kmh", where,
                       annex.speed_factor)  # fmt: skip
    irregularity = None
    if data.get("irregularity") is not None:
        spec = str(data["irregularity"])
        if is_irregularity_file(spec):  # a spectrum or a sine is no file
            spec = input_path(spec, folder, where, "irregularity")
        try:
            irregularity = parse_irregularity(spec)
        except InputError as exc:
            raise InputError(f"{where}: field 'irregularity': {exc}") from None
    maintenance = data.get("track_maintenance", "careful")
    comfort = data.get("comfort_level", "very_good")
    return Check(
        name=str(data.get("name", Path(path).stem)),
        path=str(path),
        bridge_file=bridge_file,
        reference_bridge=bridge,
        loaded_trains=loaded,
        mass_factor=factors,
        track=track,
        line_speed_kmh=float(line_speed),
        trains=tuple(trains),
        vehicle_model=model,
        classification_factor=alpha,
        track_maintenance=maintenance,
        comfort_level=comfort,
        description=str(data.get("description", "")),
        deck_type=deck_type,
        bridge_frequency_range=bridge_range,
        max_speed_kmh=scan,
        load_distribution=parse_distribution(data.get("load_distribution"), where),
        irregularity=irregularity,
        run_in=_run_in(irregularity, data.get("run_in"), where),
        national_annex=annex,
        own_weight=own_weight_of(data.get("own_weight"), where),
        anchored_supports=anchored_supports_of(
            data.get("anchored_supports"), len(bridge.supports_x), where
        ),
        tracks=tracks_of(data.get("tracks"), where, bridge),
        track_twist=track_twist_of(data.get("track_twist"), where),
    )
