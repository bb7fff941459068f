"""Calculation reports: one self-contained HTML page per check (report.html beside its
summary), and a line's page linking its bridges' (docs/workflow.md, "Reports").

Rendered with Jinja2 from the templates in trainbridge/templates/: styles inline, figures
embedded as data URIs (the page needs no network and no other file), a print stylesheet for
A4 with a page break before each section. Every number is the summary.csv's, read back
from the file (the table cells' data-value holds its text), so the page cannot say what
the CSV does not.
"""

from __future__ import annotations

import base64
import csv
import math
import shlex
from datetime import UTC, datetime
from pathlib import Path
from typing import TYPE_CHECKING, Any

from trainbridge.eurocode import rules as eurocode
from trainbridge.eurocode.checkfile import Check

if TYPE_CHECKING:
    from trainbridge.eurocode.line.linefile import Line

TEMPLATES = Path(__file__).resolve().parents[1] / "templates"
#: A caption per figure kind of a check (the figure itself carries the long one)
CAPTIONS = {
    "acceleration": "peak deck acceleration against speed, every train and mass variant, "
    "with the limit, 1.2 x the line speed and 1.2 x the permissible line speed",
    "phi_dyn": "the dynamic increment phi'_dyn of the mid-span displacement against speed",
    "governing": "the time history of the passage that governs the deck acceleration",
    "car_body": "the car-body vertical acceleration against speed with the comfort levels",
    "sections": "bending moments and shear forces along the deck: Phi x alpha x LM71 (and "
    "SW/0) against the dynamic design values of both signs",
    "lines": "the largest filtered deck acceleration along each line across the deck (the "
    "tracks, the edges) during the governing passage, with the limit",
    "twist": "the deck twist over 3 m at the track gauge along the deck: Phi x alpha x LM71 "
    "and the trains' dynamic response, each track in turn, against Table A2.7",
}
#: The tool's choices that every check makes (docs/checks.md says why)
ASSUMPTIONS = (
    "a 2-D Euler-Bernoulli beam with modal superposition; deck acceleration from every mode "
    "up to f_max = max(30 Hz, 1.5 f1, f3), low-pass filtered with a gain >= 0.99 to f_max "
    "(EN 1990 A2.4.4.2.1(4)P)",
    "moving loads as EN 1991-2 prescribes: speeds every 1 km/h from 40 m/s to 1.2 x the line "
    "speed, and between them down to 1/8 km/h (1/64 where the damping allows a sharper "
    "lobe) near each peak that could decide a verdict or a design value (6.4.6.2: smaller "
    "steps near resonance; the steps are the tool's choice); "
    "a vehicle model every 5 km/h, every 1 km/h near resonance",
    "design values by eqs. (6.15)/(6.16) against Phi x alpha x LM71, or SW/0 on a continuous "
    "deck where larger (6.3.3); effects of both signs; a reversed effect that the "
    "favourable own weight does not cover as WARN",
    "support reactions by 6.4.6.5(3) with the own weight: the uplift a static equilibrium "
    "(EN 1990 EQU, Table A2.4(A): gamma_G,inf x the favourable own weight against gamma_Q x "
    "the traffic), FAIL unless the support is declared anchored",
    "L / 600 under LM71 (SW/0) x alpha x Phi: Phi included, the safe side where sources "
    "disagree (EN 1990 A2.4.4.2.3(1))",
    "Figure 6.9 followed only where its reading was confirmed: note (6) exempts a simply "
    "supported deck up to 200 km/h; every other case is 'required' (the safe side)",
    "the permissible line speed: 6.4.6.2 read backwards, the lowest over every judged "
    "criterion (none where L / 600 fails or LM71 lifts a bearing off)",
    "where Figure 6.9 note (6) exempts the deck, the dynamic criteria its analysis fails "
    "are WARN rows; so are those that allow less than a permissible speed note (6) sets",
)
#: What a deck with torsion changes of them (docs/model.md, docs/checks.md 3.9)
TORSION_ASSUMPTIONS = (
    "an Euler-Bernoulli beam with St Venant torsion (no warping, rigid forks, a straight "
    "deck without skew), modal superposition of its bending and torsional modes; the deck "
    "acceleration w + y theta on every output line from every mode up to f_max = max(30 Hz, "
    "1.5 f1, f3) (f1, f3 bending), low-pass filtered with a gain >= 0.99 to f_max (EN 1990 "
    "A2.4.4.2.1(4)P)",
    "each track loaded in turn, one at a time, for the deck acceleration, the deflection and "
    "the twist; the design values and reactions with EN 1991-2 Table 6.11's tracks loaded",
)


def assumptions(bridge) -> tuple[str, ...]:
    """The tool's choices for a check of `bridge` (a deck with torsion: its model and how
    its tracks are loaded; else a 2-D beam under one track)."""
    if bridge.has_torsion:
        return (TORSION_ASSUMPTIONS[0], *ASSUMPTIONS[1:], TORSION_ASSUMPTIONS[1])
    return (*ASSUMPTIONS, "one track loaded (a 2-D beam under one centred track)")


def _env():
    import jinja2

    return jinja2.Environment(loader=jinja2.FileSystemLoader(TEMPLATES),
                              autoescape=jinja2.select_autoescape(["html", "j2"]),
                              trim_blocks=False, lstrip_blocks=False)  # fmt: skip


def data_uri(path: str | Path) -> str:
    """A PNG (or SVG) file as a data URI."""
    path = Path(path)
    kind = "image/svg+xml" if path.suffix == ".svg" else "image/png"
    return f"data:{kind};base64,{base64.b64encode(path.read_bytes()).decode()}"


def read_csv_rows(path: str | Path) -> list[dict[str, str]]:
    """A summary.csv as text: the page shows these strings' numbers."""
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def _display(r: dict[str, str]) -> dict[str, Any]:
    """A summary row for a table: the CSV's text in data-value, a scaled figure shown."""
    from trainbridge.eurocode.report import display_value, governing_text

    def shown(text: str, criterion: str = "") -> str:
        return display_value(float(text) if text else math.nan, r["unit"], criterion)

    margin = float(r["margin"]) if r["margin"] else math.nan
    speed = float(r["speed_kmh"]) if r["speed_kmh"] else math.nan
    value = shown(r["value"], r["criterion"])
    return {**r, "value_csv": r["value"], "limit_csv": r["limit"],
            "value_text": value, "limit_text": shown(r["limit"]),
            "margin_text": "—" if not math.isfinite(margin) else (
                ">= " if value.startswith(">= ") else "") + f"{100 * margin:.1f} %",
            "governing": governing_text({**r, "speed_kmh": speed})}  # fmt: skip


def sections(rows: list[dict[str, str]]) -> dict[str, list[dict[str, Any]]]:
    """The summary's rows by section of the report (each row in one section)."""
    out: dict[str, list] = {k: [] for k in ("decision", "verdicts", "information", "design",
                                            "permissible", "warnings")}  # fmt: skip
    for r in rows:
        d = _display(r)
        if r["verdict"] == "INFO" and r["clause"].startswith(("EN 1991-2 6.4.4",
                                                               "EN 1991-2 6.4.5")):  # fmt: skip
            out["decision"].append(d)
        elif r["unit"] == "km h-1":
            out["permissible"].append(d)
        elif r["verdict"] in ("PASS", "FAIL", "NOT CHECKED"):
            out["verdicts"].append(d)
        elif r["criterion"].startswith(("design ", "reversed effect", "largest design reaction",
                                        "uplift at", "mid-span displacement")):  # fmt: skip
            out["design"].append(d)
        elif r["verdict"] == "WARN":
            out["warnings"].append(d)
        else:
            out["information"].append(d)
    return out


def input_files(check: Check) -> list[str]:
    """The files a check reads: the check file, the bridge file (and its modes file), the
    train files and a rail profile file."""
    from trainbridge.trains import is_file_spec

    files = [check.path]
    bridge = check.bridge_file.split(", line ")[0]  # a line's row: its inventory
    files.append(bridge)
    data_file = getattr(check.base_bridge(), "data_file", "")
    if data_file:
        files.append(str(data_file))
    files += [t for t in check.trains if is_file_spec(t)]
    if check.irregularity is not None and Path(check.irregularity.spec).is_file():
        files.append(check.irregularity.spec)
    return [f for f in dict.fromkeys(files) if Path(f).is_file()]


def check_inputs(check: Check) -> list[tuple[str, str]]:
    """The inputs section: what the check was given."""
    bridge = check.base_bridge()
    basis = bridge.basis(bridge.default_n_modes())
    freqs = ", ".join(f"{f:.3g}" for f in basis.frequencies)
    variants = "; ".join(f"{k} x {v:g} (f1 = {check.bridge(k).f1:.3f} Hz)"
                         for k, v in check.mass_factor.items())  # fmt: skip
    trains = ", ".join(check.train_labels)
    out = [
        ("bridge", bridge.describe()),
        ("modes", f"{basis.n_modes} modes up to f_max = {bridge.cutoff_frequency:.4g} Hz: "
                  f"{freqs} Hz (nominal mass)"),
        ("damping", bridge.damping.description + (f"; deck type {check.deck_type}"
                                                  if check.deck_type else "")),
        ("mass variants (EN 1991-2 6.4.6.3.2)", variants),
        ("trains", trains),
        ("vehicle model", check.vehicle_model or "none (moving loads only)"),
        ("track", f"{check.track.replace('_', ' ')}, {check.track_maintenance} maintenance; "
                  + (f"rail irregularity {check.irregularity.spec}, run-in {check.run_in:g} m"
                     if check.irregularity else "smooth rails")),
        ("axle loads", check.load_distribution.describe() if check.load_distribution
         else "point forces"),
        ("line speed checked", f"{check.line_speed_kmh:g} km/h; design speeds "
                       f"{check.national_annex.lowest_speed_kmh:g} to "
                       f"{check.design_speed_kmh:g} km/h"
                       + (f", scanned to {check.scan_top_kmh:g} km/h"
                          if check.scan_top_kmh > check.design_speed_kmh + 1e-9 else "")
                       + f", {check.speed_steps}"),
        ("classification factor alpha", f"{check.classification_factor:g}"),
        ("comfort level", check.comfort_level.replace("_", " ")),
        ("nationally determined values", check.national_annex.describe()),
        ("time integration", eurocode.integration_note(check.vehicle_model, check.dt, check.f_max)),
    ]  # fmt: skip
    if bridge.has_torsion:
        modes = bridge.deck_modes()
        kinds = ", ".join(
            f"{f:.3g} ({'torsion' if t else 'bending'})"
            for f, t in zip(modes.frequencies, modes.torsional, strict=True)
        )
        tracks = ", ".join(f"{e:+g} m" for e in bridge.tracks)
        out[1:2] = [("modes", f"{modes.n_modes} modes up to f_max = "
                              f"{bridge.cutoff_frequency:.4g} Hz: {kinds} Hz (nominal mass)"),
                    ("torsion", bridge.torsion.describe()),
                    ("tracks and lines", f"tracks at {tracks} from the axis, each loaded in "
                     "turn; the response read on " + ", ".join(
                         f"{n} {y:+g} m" for n, y in bridge.output_lines))]  # fmt: skip
    elif bridge.is_3d:
        out.insert(2, ("tracks and lines", "imported 3-D modes; tracks "
                       + ", ".join(bridge.track_keys) + "; lines "
                       + ", ".join(n for n, _ in bridge.output_lines)))  # fmt: skip
    if check.track_twist:
        out.append(("track's own twist", f"{1e3 * check.track_twist:g} mm over 3 m"))
    if check.bridge_frequency_range != "en1991-2":
        out.append(("set aside", f"the bridge file's frequency_range "
                                 f"'{check.bridge_frequency_range}'"))  # fmt: skip
    return out


def check_report(check: Check, folder: str | Path, command: str,
                 figure_files: dict[str, str | Path] | None = None) -> str:  # fmt: skip
    """The HTML of a check's report from its folder's summary.csv and figures (kind ->
    PNG; default every figures/<kind>.png present)."""
    from trainbridge.eurocode.verdicts import verdict_of
    from trainbridge.provenance import provenance, sha256

    folder = Path(folder)
    rows = read_csv_rows(folder / "summary.csv")
    from trainbridge.eurocode.report import read_summary

    outcome = verdict_of(read_summary(folder / "summary.csv"))
    if figure_files is None:
        figure_files = {p.stem: p for p in sorted((folder / "figures").glob("*.png"))}
    order = [*CAPTIONS, *sorted(set(figure_files) - set(CAPTIONS))]
    figures = [{"kind": k, "uri": data_uri(figure_files[k]), "caption": CAPTIONS.get(k, k)}
               for k in order if k in figure_files]  # fmt: skip
    bridge = check.base_bridge()
    context = {
        "name": check.name, "outcome": outcome, "css": (TEMPLATES / "report.css").read_text(),
        "bridge_text": bridge.describe(), "bridge_file": check.bridge_file,
        "description": check.description.strip(),
        "date": datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC"), "tool": provenance(),
        "command": command,
        "input_files": [(f, sha256(f)) for f in input_files(check)],
        "inputs": check_inputs(check),
        "assumptions": [*check.simplifications, *assumptions(check.base_bridge())],
        "figures": figures, **sections(rows),
    }  # fmt: skip
    return _env().get_template("check_report.html.j2").render(**context)


def write_check_report(check: Check, folder: str | Path, command: str | None = None,
                       figure_files=None) -> Path:  # fmt: skip
    """report.html in a check's folder (written atomically)."""
    from trainbridge.io import write_text

    folder = Path(folder)
    if command is None:
        command = (
            f"trainbridge check {shlex.quote(check.path)} --out-dir {shlex.quote(str(folder))}"
        )
    return write_text(folder / "report.html", check_report(check, folder, command, figure_files))


#: The columns of a line report's table: (key in the line summary, title, numeric)
LINE_TABLE = (("id", "id", False), ("chainage_km", "km", True), ("spans_m", "spans (m)", False),
              ("support", "support", False), ("f1_hz", "f1 (Hz)", True),
              ("dynamic_analysis", "dynamic analysis", False), ("verdict", "verdict", False),
              ("governing", "governing criterion", False), ("value", "value / limit", True),
              ("margin_pct", "margin (%)", True), ("permissible_kmh", "permissible (km/h)", True),
              ("permissible_by", "set by", False), ("warnings", "warnings", True),
              ("method", "method", False))  # fmt: skip


def line_report(line: Line, folder: str | Path, command: str,
                figure_files: dict[str, str | Path]) -> str:  # fmt: skip
    """The HTML of a line's report from its summary.csv and figures (kind -> PNG)."""
    from trainbridge.eurocode.line import line_counts, read_line_summary
    from trainbridge.eurocode.line.summary import (
        set_by_text,
        short_text,
        speed_text,
        value_limit_text,
    )
    from trainbridge.provenance import provenance, sha256

    folder = Path(folder)
    rows = read_line_summary(folder / "summary.csv")
    counts = line_counts(line, rows)
    table = []
    for r in rows:
        cells = {}
        for key, _, _ in LINE_TABLE:
            value = r[key]
            if key == "permissible_kmh":
                text = speed_text(value, r["permissible_bound"])
            elif key == "permissible_by":
                text = set_by_text(r)
            elif key == "value":
                text = value_limit_text(r)
            elif key == "warnings":
                text = f"{value}: {r['warning_text']}" if value else "0"
            elif key == "governing":
                text = short_text(str(value))
            elif key == "verdict" and r["input_warnings"]:
                text = f"{value} (on a warned input)"
            elif isinstance(value, float):
                text = f"{value:.3f}" if key == "chainage_km" else f"{value:.3g}"
            else:
                text = str(value)
            if key == "value":  # value / limit: by their ratio (the rows' units differ)
                value = value / r["limit"] if r["limit"] else math.nan
            sort = (
                (value if math.isfinite(value) else "-inf") if isinstance(value, float) else value
            )
            cells[key] = {"text": text, "sort": sort}
        table.append({"id": r["id"], "verdict": r["verdict"], "cells": cells})
    s = line.settings
    fails = ", ".join(f"{n} on the {k}" for k, n in counts["failed_by"].items())
    figures = [{"kind": k, "uri": data_uri(p), "caption": CAPTIONS_LINE.get(k, k)}
               for k, p in figure_files.items()]  # fmt: skip
    context = {
        "name": line.name, "counts": counts, "fails": fails, "rows": table,
        "columns": [{"key": k, "title": t, "num": n} for k, t, n in LINE_TABLE],
        "css": (TEMPLATES / "report.css").read_text(), "figures": figures,
        "date": datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC"), "tool": provenance(),
        "inventory": line.inventory, "inventory_sha": sha256(line.inventory),
        "trains": ", ".join(s["trains"]), "description": s["description"].strip(),
        "command": command,
    }  # fmt: skip
    return _env().get_template("line_report.html.j2").render(**context)


CAPTIONS_LINE = {
    "permissible": "The maximum permissible line speed of every bridge along the chainage, "
    "with the target and today's line speed; crosses at the bottom: no permissible speed.",
    "margins": "The governing margin of every bridge at the target speed (%), in chainage "
    "order; below 0 the bridge fails.",
}


def write_line_report(line: Line, folder: str | Path, figure_files, command: str | None = None
                      ) -> Path:  # fmt: skip
    """report.html in a line's folder (written atomically)."""
    from trainbridge.io import write_text

    folder = Path(folder)
    if command is None:
        command = f"trainbridge screen {shlex.quote(line.path)} --out-dir DIR"
    return write_text(folder / "report.html", line_report(line, folder, command, figure_files))
