"""The Eurocode dynamic check of a railway bridge, from a check file to a pass/fail table.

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

One job per (mass variant, train) computes the speed envelope (`envelope_job`); `summary`
turns the envelopes into the criteria rows: clause, value, limit, margin, governing train,
speed and variant, verdict.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from trainbridge import damping as damping_rules
from trainbridge import eurocode
from trainbridge._fields import as_number, load_yaml
from trainbridge.bridge import BridgeBase, load_bridge
from trainbridge.catalogue import AxleTrain, load_train, names, train_label
from trainbridge.errors import InputError
from trainbridge.loadmodels import MODELS
from trainbridge.train import Train

if TYPE_CHECKING:
    import xarray as xr

    from trainbridge.io import Record

FIELDS = {
    "name", "description", "bridge", "mass_factor", "track", "line_speed_kmh", "trains",
    "damping", "vehicle_model", "classification_factor", "track_maintenance", "comfort_level",
}  # fmt: skip
REQUIRED = ("bridge", "mass_factor", "track", "line_speed_kmh")
#: Speed steps (km/h): the moving load every 1 km/h; a vehicle model every 5 km/h, and every
#: 1 km/h within +-5 % of each predicted resonance (EN 1991-2 6.4.6.5 asks <= 5 and <= 1)
MOVING_STEP, VEHICLE_STEP, FINE_STEP = 1.0, 5.0, 1.0


@dataclass(frozen=True)
class Check:
    """A validated check file."""

    name: str
    path: str
    bridge_file: str
    mass_factor: dict[str, float]  # variant -> factor on the bridge file's mass
    track: str
    line_speed_kmh: float
    trains: tuple[str, ...]
    damping: damping_rules.Damping | None
    vehicle_model: str | None
    classification_factor: float
    track_maintenance: str
    comfort_level: str
    description: str = ""

    @property
    def variants(self) -> tuple[str, ...]:
        return tuple(self.mass_factor)

    def base_bridge(self) -> BridgeBase:
        bridge = load_bridge(self.bridge_file)
        if self.damping is not None:
            bridge = dataclasses.replace(bridge, damping=self.damping)
        return bridge

    def bridge(self, variant: str) -> BridgeBase:
        """The bridge of a mass variant ('lower' or 'upper')."""
        if variant not in self.mass_factor:
            raise InputError(f"check '{self.name}': unknown variant '{variant}' (accepted: "
                             f"{', '.join(self.variants)})")  # fmt: skip
        return self.base_bridge().with_mass_factor(self.mass_factor[variant])

    def train(self, label: str) -> Train | AxleTrain:
        if label not in self.train_labels:
            raise InputError(f"check '{self.name}': unknown train '{label}' (accepted: "
                             f"{', '.join(self.train_labels)})")  # fmt: skip
        return load_train(self.train_specs[label])

    @property
    def train_specs(self) -> dict[str, str]:
        """Train label (catalogue name or file stem) -> what load_train reads."""
        return {train_label(t): t for t in names(",".join(self.trains))}

    @property
    def train_labels(self) -> tuple[str, ...]:
        return tuple(self.train_specs)

    def models(self, train: Train | AxleTrain) -> tuple[str, ...]:
        if self.vehicle_model and isinstance(train, Train):
            return ("moving", self.vehicle_model)
        return ("moving",)

    def speeds(self, bridge: BridgeBase, train: Train | AxleTrain, model: str) -> np.ndarray:
        """Speeds (km/h): 40 m/s to 1.2 x line speed; every 1 km/h for the moving load, else
        every 5 km/h and every 1 km/h within +-5 % of f_n D / i (modes up to the cut-off)."""
        if model == "moving":
            return eurocode.design_speeds(self.line_speed_kmh, step=MOVING_STEP)
        resonances = eurocode.bridge_resonance_speeds(bridge, train.characteristic_length)
        return eurocode.design_speeds(self.line_speed_kmh, resonances, step=VEHICLE_STEP,
                                      fine_step=FINE_STEP)  # fmt: skip


def load_check(path: str | Path) -> Check:
    """Read and validate a check file; InputError names the field and the accepted values."""
    data = load_yaml(path, "check")
    where = f"check file '{path}'"
    unknown = sorted(map(str, set(data) - FIELDS))
    if unknown:
        raise InputError(f"{where}: unknown field(s) {', '.join(unknown)} (accepted: "
                         f"{', '.join(sorted(FIELDS))})")  # fmt: skip
    missing = [f for f in REQUIRED if f not in data]
    if missing:
        raise InputError(f"{where}: missing field(s) {', '.join(missing)} (required: "
                         f"{', '.join(REQUIRED)})")  # fmt: skip
    bridge_file = str(data["bridge"])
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
    if track not in eurocode.DECK_ACCELERATION_LIMIT:
        accepted = ", ".join(eurocode.DECK_ACCELERATION_LIMIT)
        raise InputError(f"{where}: field 'track' must be one of {accepted}, got {track!r}")
    line_speed = as_number(data["line_speed_kmh"])
    low = 3.6 * eurocode.LOWEST_SPEED / eurocode.SPEED_FACTOR
    if line_speed is None or not (math.isfinite(line_speed) and low < line_speed <= 1000):
        raise InputError(f"{where}: field 'line_speed_kmh' must be a speed in ({low:g}, 1000] "
                         f"km/h, got {data['line_speed_kmh']!r}")  # fmt: skip
    trains = data.get("trains", ["hslm"])
    if isinstance(trains, str):
        trains = [trains]
    if not isinstance(trains, list) or not trains or not all(isinstance(t, str) for t in trains):
        raise InputError(f"{where}: field 'trains' must list train names or files "
                         "(e.g. [hslm, etr500y])")  # fmt: skip
    for spec in names(",".join(trains)):
        load_train(spec)  # unknown names list the known ones
    damping = None
    if data.get("damping", "bridge") != "bridge":
        damping = damping_rules.parse(data["damping"], where, max(bridge.spans))
    model = data.get("vehicle_model")
    if model is not None and model not in MODELS[1:]:
        raise InputError(f"{where}: field 'vehicle_model' must be one of {', '.join(MODELS[1:])}"
                         f", got {model!r}")  # fmt: skip
    alpha = as_number(data.get("classification_factor", 1.0))
    if alpha is None or not (0.5 <= alpha <= 2.0):
        raise InputError(f"{where}: field 'classification_factor' must be in [0.5, 2] "
                         "(EN 1991-2 6.3.2(3): 0.75 ... 1.46)")  # fmt: skip
    maintenance = data.get("track_maintenance", "careful")
    if maintenance not in eurocode.MAINTENANCE:
        raise InputError(f"{where}: field 'track_maintenance' must be one of "
                         f"{', '.join(eurocode.MAINTENANCE)}, got {maintenance!r}")  # fmt: skip
    comfort = data.get("comfort_level", "very_good")
    if comfort not in eurocode.COMFORT_LEVELS:
        raise InputError(f"{where}: field 'comfort_level' must be one of "
                         f"{', '.join(eurocode.COMFORT_LEVELS)}, got {comfort!r}")  # fmt: skip
    return Check(
        name=str(data.get("name", Path(path).stem)),
        path=str(path),
        bridge_file=bridge_file,
        mass_factor=factors,
        track=track,
        line_speed_kmh=float(line_speed),
        trains=tuple(trains),
        damping=damping,
        vehicle_model=model,
        classification_factor=float(alpha),
        track_maintenance=maintenance,
        comfort_level=comfort,
        description=str(data.get("description", "")),
    )


def envelope_job(check: Check, variant: str, label: str, threads: int = 1,
                 progress=None) -> Record:  # fmt: skip
    """The envelope of one (mass variant, train), as a Record (what a job writes): the
    moving load on the 1 km/h grid and the vehicle model (if any) on its own speeds, on one
    speed_kmh coordinate (NaN where a model did not run), with the check's statics:
    u_static_full (the static deflection from every mode the bridge offers up to 30), the
    LM71 deflection, Phi and phi'' as attributes."""
    from trainbridge.envelope import envelope_record

    bridge, train = check.bridge(variant), check.train(label)
    models = check.models(train)
    speeds = {m: check.speeds(bridge, train, m) for m in models}
    record = envelope_record(bridge, [train], speeds, models, threads=threads,
                             progress=progress)  # fmt: skip
    record.coords["train"] = (("train",), np.array([label]), {"long_name": "train"})
    static = statics(bridge, train, check)
    record.data["u_static_full"] = (("train",), np.array([static["u_static_full"]]), {
        "units": "m", "positive": "down", "long_name": "maximum static displacement at the "
        "first output point, every mode up to 30"})  # fmt: skip
    record.attrs.update({
        "check": check.name, "variant": variant, "mass_factor": check.mass_factor[variant],
        "f1_hz": bridge.f1, "l_phi_m": static["l_phi"], "phi_pp": static["phi_pp"],
        "dynamic_factor": static["dynamic_factor"], "lm71_u_static_m": static["lm71"],
        "track_maintenance": check.track_maintenance,
        "classification_factor": check.classification_factor,
    })  # fmt: skip
    return record


def statics(bridge: BridgeBase, train: Train | AxleTrain, check: Check) -> dict[str, float]:
    """Static quantities of EN 1991-2 6.4.6.5(3) for one bridge variant and train: L_Phi,
    Phi (2 or 3), phi'' at the line speed, the LM71 x alpha and the train's static
    deflections at the first output point (modes up to 30, or all the bridge offers)."""
    from trainbridge.postprocess import static_deflection

    n = int(min(30, bridge.max_modes))
    basis = bridge.basis(n)
    x = float(bridge.outputs[0])
    l_phi = eurocode.determinant_length(bridge.spans)
    offsets, loads = np.asarray(train.axle_offsets), np.asarray(train.axle_loads)
    return {
        "l_phi": l_phi,
        "dynamic_factor": eurocode.dynamic_factor(l_phi, check.track_maintenance),
        "phi_pp": eurocode.phi_irregularity(l_phi, bridge.f1, check.line_speed_kmh / 3.6),
        "lm71": eurocode.lm71_static_deflection(basis, x, check.classification_factor),
        "u_static_full": static_deflection(basis, offsets, loads, x),
    }


def summary(check: Check, envelopes: dict[tuple[str, str], xr.Dataset]) -> list[dict[str, Any]]:
    """The criteria rows of a check from its envelopes {(variant, train): Dataset}.

    Each row: criterion, clause, value, limit, unit, margin (1 - value / limit), governing
    (variant, train, model, speed_kmh), verdict (PASS/FAIL; INFO rows inform only).
    """
    rows = []
    limit = eurocode.DECK_ACCELERATION_LIMIT[check.track]
    rows.append(_worst(envelopes, "a_deck_max", "moving", dict(
        criterion=f"peak deck acceleration, {check.track.replace('_', ' ')} track",
        clause="EN 1990 A2.4.4.2.1(4)P", limit=limit, unit="m s-2")))  # fmt: skip
    if check.vehicle_model:
        rows.append(_worst(envelopes, "a_deck_max", check.vehicle_model, dict(
            criterion=f"peak deck acceleration with interaction (vehicle model "
                      f"{check.vehicle_model})",
            clause="EN 1990 A2.4.4.2.1(4)P (information)", limit=limit, unit="m s-2"),
            info=True))  # fmt: skip
    rows.append(_enhancement(check, envelopes))
    if check.vehicle_model:
        level = check.comfort_level
        line = check.line_speed_kmh
        rows.append(_worst(envelopes, "car_body_acc_max", check.vehicle_model, dict(
            criterion=f"car-body vertical acceleration, comfort '{level.replace('_', ' ')}' "
                      f"(speeds up to the line speed {line:g} km/h)",
            clause="EN 1990 A2.4.4.3, Table A2.9", limit=eurocode.COMFORT_LEVELS[level],
            unit="m s-2"), max_speed=line))  # fmt: skip
    return [r for r in rows if r is not None]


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
        limit = ds.attrs["dynamic_factor"] * ds.attrs["lm71_u_static_m"]
        if best is None or value / limit > best[0] / best[1]:
            best = (value, limit, variant, label, float(phi_dyn.speed_kmh[i]), ds.attrs)
    value, limit, variant, label, speed, attrs = best
    pp = "phi''/2" if check.track_maintenance == "careful" else "phi''"
    phi = "Phi2" if check.track_maintenance == "careful" else "Phi3"
    row = dict(criterion=f"mid-span displacement (span 1): (1 + phi'_dyn + {pp}) x train "
                         f"against {phi} x alpha x LM71 ({phi} = {attrs['dynamic_factor']:.3f}, "
                         f"phi'' = {attrs['phi_pp']:.4f}, L_Phi = {attrs['l_phi_m']:g} m)",
               clause="EN 1991-2 6.4.6.5(3)", limit=limit, unit="m")  # fmt: skip
    return _row(row, value, variant, label, "moving", speed, False)


def _row(row, value, variant, label, model, speed, info):
    margin = 1.0 - value / row["limit"]
    verdict = "INFO" if info else ("PASS" if value <= row["limit"] else "FAIL")
    return {**row, "value": value, "margin": margin, "variant": variant, "train": label,
            "model": model, "speed_kmh": speed, "verdict": verdict}  # fmt: skip


COLUMNS = ("criterion", "clause", "value", "limit", "unit", "margin", "verdict", "train",
           "variant", "model", "speed_kmh")  # fmt: skip


def summary_csv(rows: list[dict[str, Any]]) -> str:
    import csv
    import io

    out = io.StringIO()
    writer = csv.DictWriter(out, COLUMNS, lineterminator="\n")
    writer.writeheader()
    for r in rows:
        writer.writerow({k: (f"{r[k]:.6g}" if isinstance(r[k], float) else r[k]) for k in COLUMNS})
    return out.getvalue()


def summary_markdown(check: Check, rows: list[dict[str, Any]], bridge: BridgeBase) -> str:
    """The pass/fail table an engineer reads first, with what was checked above it."""
    fails = [r for r in rows if r["verdict"] == "FAIL"]
    verdict = "**FAIL**" if fails else "**PASS**"
    masses = ", ".join(f"{k} x {v:g}" for k, v in check.mass_factor.items())
    lines = [
        f"# Dynamic check '{check.name}': {verdict}",
        "",
        *([check.description.strip(), ""] if check.description.strip() else []),
        f"- bridge: `{check.bridge_file}` ({bridge.describe()}), f1 = {bridge.f1:.3f} Hz, "
        f"deck acceleration up to {bridge.cutoff_frequency:g} Hz",
        f"- mass variants (EN 1991-2 6.4.6.3.2): {masses}",
        f"- track: {check.track.replace('_', ' ')}, {check.track_maintenance} maintenance; "
        f"line speed {check.line_speed_kmh:g} km/h, speeds 144 to "
        f"{eurocode.SPEED_FACTOR * check.line_speed_kmh:g} km/h",
        f"- trains: {', '.join(check.train_labels)}; vehicle model: "
        f"{check.vehicle_model or 'none (moving loads only)'}",
        "",
        "| criterion | clause | value | limit | margin | verdict | governing |",
        "|---|---|---:|---:|---:|---|---|",
    ]
    for r in rows:
        scale, unit = (1e3, "mm") if r["unit"] == "m" else (1.0, "m/s²")
        lines.append(
            f"| {r['criterion']} | {r['clause']} | {scale * r['value']:.3f} {unit} | "
            f"{scale * r['limit']:.3f} {unit} | {100 * r['margin']:.1f} % | {r['verdict']} | "
            f"{r['train']}, {r['model']}, {r['speed_kmh']:g} km/h, mass {r['variant']} |"
        )
    lines += ["", "Margin = 1 - value / limit. Generated by trainbridge from the envelope "
              "files beside this table (docs/checks.md)."]  # fmt: skip
    return "\n".join(lines) + "\n"


def write_summary(check: Check, rows: list[dict[str, Any]], folder: str | Path) -> None:
    """summary.csv and summary.md in `folder`, each written atomically."""
    from trainbridge.io import write_text

    folder = Path(folder)
    write_text(folder / "summary.csv", summary_csv(rows))
    write_text(folder / "summary.md", summary_markdown(check, rows, check.base_bridge()))


def governing_passage(check: Check, row: dict[str, Any]) -> xr.Dataset:
    """The full time history of the passage that governs `row` (its variant, train, model
    and speed), as `simulate` writes it."""
    from trainbridge.parameters import SimulationParameters
    from trainbridge.simulation import run

    params = SimulationParameters(model=row["model"], speed_kmh=float(row["speed_kmh"]))
    ds = run(params, train=check.train(row["train"]), bridge=check.bridge(row["variant"]))
    ds.attrs.update({"check": check.name, "variant": row["variant"],
                     "governs": row["criterion"]})  # fmt: skip
    return ds


def read_envelopes(paths) -> dict[tuple[str, str], xr.Dataset]:
    """Envelope files results/checks/<name>/envelopes/<variant>/<train>.nc, loaded, by
    (variant, train)."""
    from trainbridge.io import open_result

    out = {}
    for path in paths:
        with open_result(path) as ds:
            out[(Path(path).parent.name, Path(path).stem)] = ds.load()
    return out


def read_summary(path: str | Path) -> list[dict[str, Any]]:
    """The rows of a summary.csv, numbers as floats."""
    import csv

    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        for key in ("value", "limit", "margin", "speed_kmh"):
            r[key] = float(r[key])
    return rows
