"""A line's summary from its bridges' checks: one row per bridge (`bridge_line_row`), the
counts recomputed from those rows by one function (`line_counts`), and the files
summary.csv, summary.md and summary.xlsx (`write_line_summary`). Nothing a bridge's
summary says is dropped: its warnings (and the inventory's) are a column, its
simplifications another, the criteria not checked a count."""

from __future__ import annotations

import csv
import io
import math
import re
import shutil
from pathlib import Path
from typing import TYPE_CHECKING, Any

from trainbridge.eurocode.line.bridges import bridge_of, simplifications
from trainbridge.eurocode.rules import STATIC_SPEED_LIMIT
from trainbridge.eurocode.verdicts import EXEMPT_FAILS, EXEMPT_SPEED, EXEMPTION, lowest_speed

if TYPE_CHECKING:
    from trainbridge.eurocode.line.inventory import BridgeRow
    from trainbridge.eurocode.line.linefile import Line

#: The figures of a line (trainbridge.plots.lines draws them)
FIGURE_KINDS = ("permissible", "margins")
#: A bridge's own figure in its folder (the check's acceleration against speed)
BRIDGE_FIGURE = "figures/acceleration.png"
#: Columns of a line's summary (SI units; `unit` is the governing row's)
LINE_COLUMNS = ("id", "chainage_km", "spans_m", "support", "f1_hz", "dynamic_analysis",
                "verdict", "dynamic_verdict", "checked", "failed", "not_checked",
                "governing", "clause", "value", "limit", "unit", "margin_pct",
                "governing_train", "governing_variant", "permissible_kmh",
                "permissible_bound", "permissible_by", "permissible_train",
                "permissible_variant", "dynamic_permissible_kmh", "dynamic_permissible_bound",
                "warnings", "warning_text", "input_warnings", "simplifications", "method",
                "target_speed_kmh")  # fmt: skip


def bridge_line_row(line: Line, row: BridgeRow, summary_csv: str | Path,
                    permissible_csv: str | Path) -> dict[str, Any]:  # fmt: skip
    """One bridge's row of the line summary from its summary.csv and permissible_speed.csv:
    its verdict and counts (verdicts.verdict_of, as its own summary reads them), the
    governing criterion (the smallest margin of the PASS/FAIL rows) with its value and
    limit, the one permissible line speed (the `every criterion` row) with what set it,
    the WARN rows and the inventory's warnings, the row's simplifications."""
    from trainbridge.eurocode.report import OVERALL, read_summary
    from trainbridge.eurocode.verdicts import verdict_of

    rows = read_summary(summary_csv)
    outcome = verdict_of(rows)
    judged = [r for r in rows if r["verdict"] in ("PASS", "FAIL")]
    worst = min(judged, key=lambda r: r["margin"])
    decision = next((r["criterion"] for r in rows
                     if r["criterion"].startswith("dynamic analysis required:")), "")  # fmt: skip
    needed = decision.split(":")[1].split(";")[0].strip() if decision else "?"
    with open(permissible_csv, newline="") as f:
        speeds = list(csv.DictReader(f))
    (answer,) = [p for p in speeds if p["criterion"] == OVERALL]
    # the dynamic analysis's own answer (its lowest criterion), beside an exemption's
    criteria = [(float(p["v_permissible_kmh"] or "nan"), p["bound"]) for p in speeds
                if p["train"] == "all" and p["criterion"] != OVERALL]  # fmt: skip
    dynamic = lowest_speed(criteria, lambda p: p[0]) if criteria else (math.nan, "none")
    # the inventory's warnings are WARN rows of the bridge's own summary (Check.notes)
    warnings = [short_text(r["criterion"]) for r in rows if r["verdict"] == "WARN"]
    bridge = bridge_of(row, line.tracks(row))
    return {
        "id": row.id,
        "chainage_km": row.chainage_km,
        "spans_m": ";".join(f"{s:g}" for s in row.spans),
        "support": row.support,
        "f1_hz": bridge.f1,  # the nominal mass's (the rows give both variants')
        "dynamic_analysis": {"yes": "required", "no": "not required"}.get(needed, needed),
        "verdict": outcome["verdict"],
        "dynamic_verdict": outcome["information"] or outcome["verdict"],
        "checked": outcome["checked"],
        "failed": outcome["failed"],
        "not_checked": outcome["not_checked"],
        "governing": worst["criterion"],
        "clause": worst["clause"],
        "value": worst["value"],
        "limit": worst["limit"],
        "unit": worst["unit"],
        "margin_pct": 100.0 * worst["margin"],
        "governing_train": worst["train"],
        "governing_variant": worst["variant"],
        "permissible_kmh": float(answer["v_permissible_kmh"] or "nan"),  # empty: none
        "permissible_bound": answer["bound"],
        "permissible_by": answer["set_by"],
        "permissible_train": answer["train"],
        "permissible_variant": answer["variant"],
        "dynamic_permissible_kmh": dynamic[0],
        "dynamic_permissible_bound": dynamic[1],
        "warnings": len(warnings),
        "warning_text": "; ".join(warnings),
        "input_warnings": len(row.warnings),  # the verdict rests on a warned input
        "simplifications": "; ".join(simplifications(row, bridge)),
        "method": _method(rows),
        "target_speed_kmh": line.settings["target_speed_kmh"],
    }


def _method(rows: list[dict[str, Any]]) -> str:
    """Which method gave a bridge's verdict: the time integration, or a first pass's
    estimate (its deck row's model is lir or der), and what the first pass found."""
    deck = next((r for r in rows if r["clause"] == "EN 1990 A2.4.4.2.1(4)P"
                 and r["verdict"] in ("PASS", "FAIL")), None)  # fmt: skip
    if deck is not None and deck["model"] in ("lir", "der"):
        outcome = "clear pass" if deck["verdict"] == "PASS" else "clear fail"
        return f"{deck['model'].upper()} first pass ({outcome})"
    near = next((r for r in rows if r["criterion"].startswith("first pass by ")), None)
    if near is not None:
        return f"time integration ({near['criterion'][14:17]} near the limit)"
    return "time integration"


def short_text(text: str, width: int = 90) -> str:
    """A warning's first words: up to its first ' (' or '; ' (at most `width` characters)."""
    head = re.split(r" \(|; ", text, maxsplit=1)[0]
    return head if len(head) <= width else head[: width - 3] + "..."


def line_counts(line: Line, rows: list[dict[str, Any]]) -> dict[str, Any]:
    """Every count a line's summary states, recomputed from its rows (the tests use it
    too): bridges, passing and failing at the target speed (and the failures by governing
    criterion), exempt by Figure 6.9 at the target speed, allowing today's line speed and
    the target speed (a bridge with no permissible speed allows neither), those whose
    permissible speed Figure 6.9 note (6) sets (of them: with no speed by their analysis,
    with a WARN row of what it found below that speed), with none, with warnings."""
    today, target = line.settings["line_speed_kmh"], line.settings["target_speed_kmh"]

    def allows(r: dict[str, Any], speed: float) -> bool:
        v = r["permissible_kmh"]
        return math.isfinite(v) and v >= speed - 1e-9

    failed = [r for r in rows if r["verdict"] == "FAIL"]
    by_criterion: dict[str, int] = {}
    for r in failed:  # the criterion, every support's uplift as one
        key = re.sub(r"^UPLIFT at support \d+", "uplift at a support", short_text(r["governing"]))
        by_criterion[key] = by_criterion.get(key, 0) + 1
    return {
        "bridges": len(rows),
        "passed": len(rows) - len(failed),
        "failed": len(failed),
        "failed_by": by_criterion,
        "exempt": sum(r["dynamic_analysis"] == "not required" for r in rows),
        "allows_today": sum(allows(r, today) for r in rows),
        "allows_target": sum(allows(r, target) for r in rows),
        "speed_by_figure_6_9": sum(r["permissible_by"].startswith(EXEMPTION) for r in rows),
        "exempt_dynamic_fails": sum(
            r["dynamic_analysis"] == "not required" and r["dynamic_verdict"].startswith("FAIL")
            for r in rows
        ),
        "exempt_no_dynamic_speed": sum(
            r["permissible_by"].startswith(EXEMPTION)
            and not math.isfinite(r["dynamic_permissible_kmh"])
            for r in rows
        ),
        # of those, the ones with a WARN row of what their analysis found below that speed
        "exempt_speed_warned": sum(
            r["permissible_by"].startswith(EXEMPTION) and _warned_exempt(r) for r in rows
        ),
        "input_warned": sum(r["input_warnings"] > 0 for r in rows),
        "no_speed": sum(not math.isfinite(r["permissible_kmh"]) for r in rows),
        "with_warnings": sum(r["warnings"] > 0 for r in rows),
        "today_kmh": today,
        "target_kmh": target,
    }


def _warned_exempt(r: dict[str, Any]) -> bool:
    """Whether a bridge's warnings hold a WARN row of what its exempt analysis found
    (verdicts.exemption_rows or exempt_speed_rows; `warning_text` holds their first words)."""
    return any(w.startswith((EXEMPT_SPEED, EXEMPT_FAILS)) for w in r["warning_text"].split("; "))


def read_line_summary(summary_csv: str | Path) -> list[dict[str, Any]]:
    """A line's summary.csv, its numbers as floats (its counts as ints)."""
    with open(summary_csv, newline="") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        for key in ("chainage_km", "margin_pct", "permissible_kmh", "target_speed_kmh", "f1_hz",
                    "value", "limit", "dynamic_permissible_kmh"):  # fmt: skip
            r[key] = float(r[key]) if r[key] else math.nan
        for key in ("warnings", "checked", "failed", "not_checked", "input_warnings"):
            r[key] = int(r[key])
    return rows


def line_summary(line: Line, folder: str | Path) -> list[dict[str, Any]]:
    """Every bridge's row of the line summary, in inventory order, from the bridges'
    folders `folder`/bridges/<id>/."""
    folder = Path(folder)
    out = []
    for row in line.rows:
        where = folder / "bridges" / row.id
        out.append(bridge_line_row(line, row, where / "summary.csv",
                                   where / "permissible_speed.csv"))  # fmt: skip
    return out


def speed_text(v: float, bound: str) -> str:
    """A permissible speed (km/h) as the tables show it: 'none', '>= V' or 'V'."""
    if not math.isfinite(v):
        return "none"
    return f">= {v:g}" if bound == "at least" else f"{v:g}"


def set_by_text(r: dict[str, Any]) -> str:
    """What set a bridge's permissible speed: the criterion and train; for an exemption by
    Figure 6.9 note (6), which no train sets, the dynamic analysis's own speed beside it."""
    if r["permissible_by"].startswith(EXEMPTION):
        own = speed_text(r["dynamic_permissible_kmh"], r["dynamic_permissible_bound"])
        own = "no speed, it fails at the lowest scanned" if own == "none" else f"{own} km/h"
        return (f"{r['permissible_by']} (the dynamic analysis: {own}, "
                f"{r['permissible_train']}, for information)")  # fmt: skip
    return r["permissible_by"] + (f", {r['permissible_train']}" if r["permissible_train"]
                                  else "")  # fmt: skip


def value_limit_text(r: dict[str, Any]) -> str:
    """The governing value against its limit, in the unit a reader reads (report.UNITS)."""
    from trainbridge.eurocode.report import UNITS

    scale, unit = UNITS.get(r["unit"], (1.0, r["unit"]))
    return f"{scale * r['value']:.3g} / {scale * r['limit']:.3g} {unit}"


def _md(text: str) -> str:
    """Text for a Markdown table cell (a '|' would end the cell)."""
    return str(text).replace("|", "\\|")


def line_markdown(line: Line, rows: list[dict[str, Any]], figures: bool = True) -> str:
    """The line's summary page: the counts (`line_counts`), then one row per bridge (its
    verdict, governing criterion with value and limit, margin in %, the permissible line
    speed and what sets it, warnings, a link to its own summary and figure)."""

    s = line.settings
    c = line_counts(line, rows)
    target, today = c["target_kmh"], c["today_kmh"]
    fails = ", ".join(f"{n} on the {k}" for k, n in c["failed_by"].items())
    out = [
        f"# Line '{line.name}': {c['passed']} of {c['bridges']} bridges pass at {target:g} km/h",
        "",
        *([s["description"].strip(), ""] if s["description"].strip() else []),
        f"- inventory: `{line.inventory}`; trains: {', '.join(s['trains'])} (a row may give "
        f"its own); vehicle model: {s['vehicle_model'] or 'none (moving loads)'}",
        f"- each bridge checked as a check file describing it would be (docs/checks.md): EN "
        f"1991-2 6.4.6 at the design speeds up to {s['national_annex'].speed_factor:g} x "
        f"{target:g} km/h, both mass variants; one permissible line speed over every "
        "criterion (EN 1991-2 6.4.6.2 read backwards, Figure 6.9)",
        f"- nationally determined values: {s['national_annex'].describe()}",
        f"- pass: {c['passed']}; fail: {c['failed']}" + (f" ({fails})" if fails else ""),
        f"- no dynamic analysis required at the target {target:g} km/h (EN 1991-2 Figure 6.9 "
        f"note (6)): {c['exempt']}; their verdict is the static criteria's, the dynamic "
        f"analysis's own verdict is information; of them {c['exempt_dynamic_fails']} fail "
        "their own dynamic analysis within the design speeds (a WARN row each: read it "
        "before signing)",
        f"- permissible line speed at least today's {today:g} km/h: {c['allows_today']} of "
        f"{c['bridges']}; at least the target {target:g} km/h: {c['allows_target']}; none "
        f"(fails at the lowest speed or L / 600): {c['no_speed']}; {STATIC_SPEED_LIMIT:g} km/h "
        "set by Figure 6.9 note (6), which asks for no dynamic analysis up to it (their "
        "dynamic analysis allows less, or was not run that far: information): "
        f"{c['speed_by_figure_6_9']}, of them {c['exempt_no_dynamic_speed']} while their own "
        "analysis allows no speed at all (it fails at the lowest speed scanned), and "
        f"{c['exempt_speed_warned']} with a WARN row of what their analysis found below "
        "that speed (read it before signing)",
        f"- bridges with warnings (WARN rows of their checks, or the inventory's): "
        f"{c['with_warnings']}: read them below; verdicts that rest on an input the "
        f"inventory warned about (marked 'on a warned input'): {c['input_warned']}",
        "- every bridge is a uniform beam on rigid supports (its simplifications: the "
        "column of summary.csv and its own summary.md)",
        "",
        "| id | km | spans (m) | f1 (Hz) | dynamic analysis | verdict | method | governing | "
        "value / limit | margin | permissible (km/h) | set by | warnings |",
        "|---|---:|---|---:|---|---|---|---|---:|---:|---:|---|---|",
    ]  # fmt: skip
    for r in rows:
        link = f"[{r['id']}](bridges/{r['id']}/summary.md)"
        if figures:
            link += f" ([fig.](bridges/{r['id']}/{BRIDGE_FIGURE}))"
        verdict = r["verdict"] + ("" if r["dynamic_verdict"] == r["verdict"] else
                                  f" (dynamic: {r['dynamic_verdict'].split(' (')[0]})")  # fmt: skip
        if r["input_warnings"]:
            verdict += " (on a warned input)"
        warnings = f"{r['warnings']}: {r['warning_text']}" if r["warnings"] else ""
        out.append(
            f"| {link} | {r['chainage_km']:.3f} | {r['spans_m']} | {r['f1_hz']:.2f} | "
            f"{r['dynamic_analysis']} | {_md(verdict)} | {_md(r['method'])} | "
            f"{_md(short_text(r['governing']))} | "
            f"{value_limit_text(r)} | {r['margin_pct']:+.1f} % | "
            f"{speed_text(r['permissible_kmh'], r['permissible_bound'])} | "
            f"{_md(set_by_text(r))} | {_md(warnings)} |"
        )
    return "\n".join(out) + "\n"


def write_line_summary(line: Line, folder: str | Path, figures: bool = True
                       ) -> list[dict[str, Any]]:  # fmt: skip
    """summary.csv, summary.md and summary.xlsx of a line in `folder` (each complete or
    absent), after removing the folders of bridges no longer in the inventory."""
    from trainbridge.eurocode.report import summary_csv
    from trainbridge.io import write_text

    folder = Path(folder)
    remove_stale_bridges(line, folder)
    rows = line_summary(line, folder)
    write_text(folder / "summary.csv", summary_csv(rows, LINE_COLUMNS))
    write_text(folder / "summary.md", line_markdown(line, rows, figures))
    write_xlsx(line, rows, folder / "summary.xlsx")
    return rows


def remove_stale_bridges(line: Line, folder: Path) -> list[str]:
    """Remove bridges/<id>/ folders of ids no longer in the inventory (a removed row);
    returns the ids removed."""
    ids = {r.id for r in line.rows}
    gone = []
    base = folder / "bridges"
    if base.is_dir():
        for sub in sorted(base.iterdir()):
            if sub.is_dir() and sub.name not in ids:
                shutil.rmtree(sub)
                gone.append(sub.name)
    return gone


def write_xlsx(line: Line, rows: list[dict[str, Any]], path: str | Path) -> None:
    """summary.xlsx: the line's summary (sheet 'line'), every bridge's rows ('bridge
    rows') and its permissible speeds per criterion, train and mass variant ('permissible
    speeds'); written atomically (pandas with openpyxl)."""
    import pandas as pd

    from trainbridge.eurocode.report import read_summary
    from trainbridge.io import atomic_write

    folder = Path(path).parent
    checks, speeds = [], []
    for row in line.rows:
        where = folder / "bridges" / row.id
        checks += [{"id": row.id, **r} for r in read_summary(where / "summary.csv")]
        with open(where / "permissible_speed.csv", newline="") as f:
            speeds += [{"id": row.id, **p} for p in csv.DictReader(f)]

    def write(tmp: str) -> None:
        buffer = io.BytesIO()  # the temporary file's name has no .xlsx for pandas to see
        with pd.ExcelWriter(buffer, engine="openpyxl") as xl:
            pd.DataFrame(rows, columns=list(LINE_COLUMNS)).to_excel(
                xl, sheet_name="line", index=False
            )
            pd.DataFrame(checks).to_excel(xl, sheet_name="bridge rows", index=False)
            pd.DataFrame(speeds).to_excel(xl, sheet_name="permissible speeds", index=False)
        Path(tmp).write_bytes(buffer.getvalue())

    atomic_write(path, write)
