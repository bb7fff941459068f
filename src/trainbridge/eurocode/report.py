"""The summary of a check as files: summary.csv and summary.md (the pass/fail table an
engineer reads first), and the readers of a check's envelope and summary files."""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

from trainbridge.bridges import BridgeBase
from trainbridge.eurocode import rules as eurocode
from trainbridge.eurocode.checkfile import Check

if TYPE_CHECKING:
    import xarray as xr


#: The figures of a check (drawn by trainbridge.plots.checks); car_body needs a vehicle
#: model, sections a bridge with a bending stiffness.
FIGURE_KINDS = ("acceleration", "phi_dyn", "governing", "car_body", "sections", "lines",
                "twist")  # fmt: skip


def figure_kinds(check: Check) -> list[str]:
    """The figures of `check`: car_body only where a vehicle model runs, sections only where
    the bridge gives section forces, lines (the acceleration along each line across the
    deck) on a 3-D deck, twist on a deck with torsion and statics."""
    bridge = check.base_bridge()
    wanted = {
        "car_body": check.runs_vehicles,
        "sections": bridge.has_statics,
        "lines": bridge.is_3d,
        "twist": bridge.has_torsion and bridge.has_statics,
    }
    return [k for k in FIGURE_KINDS if wanted.get(k, True)]


#: unit of a row -> (scale, unit) of the summary's table
UNITS = {"m": (1e3, "mm"), "m s-2": (1.0, "m/s²"), "N m": (1e-3, "kN m"), "N": (1e-3, "kN"),
         "Hz": (1.0, "Hz"), "km h-1": (1.0, "km/h")}  # fmt: skip


def display_value(value: float, unit: str, criterion: str = "") -> str:
    """A row's value or limit as a reader sees it: scaled to the shown unit (UNITS), a speed
    in whole km/h, '>= ' before a speed the criterion states as a lower bound (every
    scanned speed passes), '—' for none."""
    if not math.isfinite(value):
        return "—"
    scale, shown = UNITS.get(unit, (1.0, unit))
    if unit == "km h-1":
        bound = ">= " if f">= {value:g} km/h" in criterion else ""
        return f"{bound}{value:g} {shown}"
    return f"{scale * value:.3f} {shown}"


COLUMNS = ("criterion", "clause", "value", "limit", "unit", "margin", "verdict", "train",
           "variant", "model", "speed_kmh")  # fmt: skip


def summary_csv(rows: list[dict[str, Any]], columns: tuple[str, ...] = COLUMNS) -> str:
    """Rows as CSV text, floats to 6 significant digits (a check's summary; a line's with
    its own columns)."""
    import csv
    import io

    out = io.StringIO()
    writer = csv.DictWriter(out, columns, lineterminator="\n")
    writer.writeheader()
    for r in rows:
        writer.writerow({k: (f"{r[k]:.6g}" if isinstance(r[k], float) else r[k]) for k in columns})
    return out.getvalue()


def summary_markdown(check: Check, rows: list[dict[str, Any]], bridge: BridgeBase) -> str:
    """The pass/fail table an engineer reads first, with what was checked above it: the
    headline's verdict and counts from `verdicts.verdict_of` (recomputed from the rows)."""
    from trainbridge.eurocode.verdicts import verdict_of

    outcome = verdict_of(rows) if rows else None
    verdict = (
        f"**{outcome['verdict']}** {outcome['headline'][len(outcome['verdict']) + 1 :]}"
        if outcome
        else "(no rows)"
    )
    masses = ", ".join(f"{k} x {v:g}" for k, v in check.mass_factor.items())
    lines = [
        f"# Dynamic check '{check.name}': {verdict}",
        "",
        *([check.description.strip(), ""] if check.description.strip() else []),
        f"- bridge: `{check.bridge_file}` ({bridge.describe()}), f1 = {bridge.f1:.3f} Hz, "
        f"deck acceleration up to f_max = {bridge.cutoff_frequency:.4g} Hz = max(30 Hz, "
        f"1.5 f1, f3) (EN 1990 A2.4.4.2.1(4)P){_f_max_note(check)}, filter gain >= 0.99 to "
        "f_max" + _range_note(check),
        f"- mass variants (EN 1991-2 6.4.6.3.2): {masses}",
        f"- track: {check.track.replace('_', ' ')}, {check.track_maintenance} maintenance; "
        f"checked for a line speed of {check.line_speed_kmh:g} km/h, design speeds "
        f"{check.national_annex.lowest_speed_kmh:g} to {check.design_speed_kmh:g} km/h"
        + _scan_note(check)
        + f", {check.speed_steps}",
        f"- {_tracks_note(check, bridge)}",
        f"- trains: {', '.join(check.train_labels)}; vehicle model: "
        f"{check.vehicle_model or 'none (moving loads only)'}; "
        + (
            check.load_distribution.describe()
            if check.load_distribution
            else "axle loads as point forces (no distribution by rails, sleepers and ballast)"
        )
        + f"; {eurocode.integration_note(check.vehicle_model, check.dt, check.f_max)}",
        "- track: "
        + (
            f"rail irregularity {check.irregularity.spec} under the vehicle models' "
            f"wheels, run-in {check.run_in:g} m (a moving load does not feel it)"
            if check.irregularity
            else "smooth rails (no irregularity)"
        ),
        f"- nationally determined values: {check.national_annex.describe()}",
        *(
            [f"- simplifications: {'; '.join(check.simplifications)}"]
            if check.simplifications
            else []
        ),
        *_vehicle_note(check),
        "",
        "| criterion | clause | value | limit | margin | verdict | governing |",
        "|---|---|---:|---:|---:|---|---|",
    ]
    for r in rows:
        if not math.isfinite(r["value"]):  # WARN lines and statements
            lines.append(f"| {r['criterion']} | {r['clause']} | — | — | — | {r['verdict']} | "
                         f"{governing_text(r)} |")  # fmt: skip
            continue
        value = display_value(r["value"], r["unit"], r["criterion"])
        limit = display_value(r["limit"], r["unit"])
        margin = f"{100 * r['margin']:.1f} %" if math.isfinite(r["margin"]) else "—"
        margin = (">= " if value.startswith(">= ") else "") + margin  # of a lower bound
        lines.append(
            f"| {r['criterion']} | {r['clause']} | {value} | "
            f"{limit} | {margin} | {r['verdict']} | {governing_text(r)} |"
        )
    lines += ["", "Margin = 1 - value / limit (for a lower limit and a permissible speed, "
              "1 - limit / value): > 0 on the allowed side. Generated by trainbridge from the "
              "envelope files beside this table (docs/checks.md)."]  # fmt: skip
    return "\n".join(lines) + "\n"


def _tracks_note(check: Check, bridge: BridgeBase) -> str:
    """The tracks and how they are loaded: a 2-D beam under one centred track, or a deck
    with torsion loaded on each track in turn."""
    n = check.tracks
    if not bridge.has_torsion:
        return (f"the deck carries {n} track{'s' if n > 1 else ''}; a 2-D beam under one "
                "centred track (torsion not modelled)")  # fmt: skip
    tracks = ", ".join(f"{e:+g} m" for e in bridge.tracks)
    lines = ", ".join(f"{name} {y:+g} m" for name, y in bridge.output_lines)
    modes = bridge.deck_modes()
    f_t = modes.frequencies[modes.torsional]
    first = f"; first torsional mode {f_t[0]:.4g} Hz" if f_t.size else ""
    return (f"the deck carries {n} track{'s' if n > 1 else ''} at {tracks} from its axis, each "
            f"loaded in turn; {bridge.torsion.describe()}{first}; the response read on {lines} "
            "(w + y theta)")  # fmt: skip


def _vehicle_note(check: Check) -> list[str]:
    """Model d's pitch inertias: from the train file, or estimated (trainbridge.loadmodels)."""
    if check.vehicle_model != "d" or not check.runs_vehicles:
        return []
    from trainbridge.loadmodels import pitch_inertia_source
    from trainbridge.trains import Train

    said = {label: pitch_inertia_source(t) for label, t in check.loaded_trains.items()
            if isinstance(t, Train)}  # fmt: skip
    return ["- vehicle model d's pitch inertias: " + "; ".join(f"{k}: {v}" for k, v in
                                                                 said.items())]  # fmt: skip


def _scan_note(check: Check) -> str:
    if check.scan_top_kmh <= check.design_speed_kmh + 1e-9:
        return ""
    return f" (scanned to {check.scan_top_kmh:g} km/h for the permissible line speed)"


def governing_text(r: dict[str, Any]) -> str:
    """Where a row's value comes from: train, model, speed and mass variant (what is known)."""
    parts = [str(r[k]) for k in ("train", "model") if r[k] and r[k] != "all"]
    if math.isfinite(r["speed_kmh"]):
        parts.append(f"{r['speed_kmh']:g} km/h")
    if r["variant"] and r["variant"] != "all":
        parts.append(f"mass {r['variant']}")
    return ", ".join(parts) or "—"


def permissible_csv(check: Check, speeds: list[dict[str, Any]]) -> str:
    """permissible_speed.csv: criterion, train, variant, v_permissible_kmh (empty where the
    lowest design speed fails; the scan's top / factor where every speed passes) and
    bound ('at least' for the scan's top, 'none', or 'value')."""
    import csv
    import io

    from trainbridge.eurocode.verdicts import speed_bound

    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(["criterion", "train", "variant", "v_permissible_kmh", "bound", "set_by",
                     "reason"])  # fmt: skip
    for p in speeds:
        if p["criterion"] == OVERALL:
            v = p["v_kmh"]
            writer.writerow([OVERALL, p["train"] or "all", p["variant"] or "all",
                             "" if math.isnan(v) else f"{v:g}", p["bound"], p["by"],
                             p["text"] + "; " + p["reason"]])  # fmt: skip
            continue
        value, bound = speed_bound(check, p["v_permissible_kmh"], p["factor"])
        text = "" if math.isnan(value) else f"{value:g}"
        writer.writerow([p["criterion"], p["train"], p["variant"], text, bound, "", ""])
    return out.getvalue()


#: The criterion of permissible_speed.csv's row that answers over every criterion
OVERALL = "every criterion"


def _f_max_note(check: Check) -> str:
    """Each mass variant's own f_max where they differ from the nominal mass's (the
    highest, the lightest deck's, sets the time step: Check.f_max)."""
    nominal = check.base_bridge().cutoff_frequency
    own = {v: check.bridge(v).cutoff_frequency for v in check.variants}
    if all(abs(f - nominal) <= 1e-9 * nominal for f in own.values()):
        return ""
    each = ", ".join(f"{v} {f:.4g} Hz" for v, f in own.items())
    return (
        f" for the nominal mass; each mass variant to its own ({each}), the highest "
        "setting the time step"
    )


def _range_note(check: Check) -> str:
    if check.bridge_frequency_range == "en1991-2":
        return ""
    return (f"; the bridge file's frequency_range '{check.bridge_frequency_range}' is not "
            "used by a check")  # fmt: skip


def write_summary(check: Check, rows: list[dict[str, Any]], folder: str | Path,
                  envelopes=None, limit_scale: float = 1.0, by: str = "") -> None:  # fmt: skip
    """summary.csv, summary.md and (given the envelopes) permissible_speed.csv in `folder`,
    each written atomically."""
    from trainbridge.eurocode.verdicts import permissible_line_speed, permissible_speeds
    from trainbridge.io import write_text

    folder = Path(folder)
    write_text(folder / "summary.csv", summary_csv(rows))
    write_text(folder / "summary.md", summary_markdown(check, rows, check.base_bridge()))
    if envelopes is not None:
        speeds = permissible_speeds(check, envelopes, limit_scale, by)
        best = {**permissible_line_speed(check, rows, speeds), "criterion": OVERALL}
        write_text(folder / "permissible_speed.csv",
                   permissible_csv(check, [*speeds, best]))  # fmt: skip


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
