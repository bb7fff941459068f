"""A line's inventory: one row per bridge, as an asset register exports it.

Columns (units in the names; docs/workflow.md, "Screen a line"): `id, chainage_km,
spans_m` (`12.5` or `20;25;20`), `support` (`simply_supported` | `continuous`),
`mass_per_length_kg_m`, `bending_stiffness_Nm2` and/or `f1_hz`, `damping` (an EN 1991-2
Table 6.6 deck type or a ratio in %), `track` (`ballasted` | `direct`, or
`direct_fastening` as a check file spells it); optional `mass_factor_lower`,
`mass_factor_upper`, `deck_type` (the Table 6.6 type a ratio is held to) and `trains`
(the row's own trains, e.g. `hslm-b:10:3.5` for a short span, separated by `;` or `|`).

Read as spreadsheets save them: a CSV with or without a UTF-8 byte-order mark, `,` `;` or
tab separators and decimal commas (detected, or declared in the line file: `csv:
{delimiter: ";", decimal: ","}`), or an `.xlsx` workbook (its first sheet). Every bad field
of every row is listed at once with its line number; implausible values (a mass typed in
kN/m, f1 far outside Figure 6.10's band, EI, mass and f1 that disagree) are warnings, read
before any job.

Light on purpose (csv only; openpyxl through pandas for a workbook): a workflow parse reads
the inventory.
"""

from __future__ import annotations

import csv
import difflib
import io
import json
import math
import re
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Any

from trainbridge._fields import PHYSICAL_BOUNDS, within_physical
from trainbridge.errors import InputError

#: Inventory columns: required, the stiffness (one or both), optional
REQUIRED = ("id", "chainage_km", "spans_m", "support", "mass_per_length_kg_m", "damping",
            "track")  # fmt: skip
STIFFNESS = ("bending_stiffness_Nm2", "f1_hz")
OPTIONAL = (
    "mass_factor_lower",
    "mass_factor_upper",
    "deck_type",
    "trains",
    "tracks",
    "eccentricity_m",
    "torsional_stiffness_Nm2",
    "radius_of_gyration_m",
    "width_m",
)
#: The columns of a deck with torsion (trainbridge.bridges.torsion): GJ with the radius of
#: gyration; the tracks at +-eccentricity (one track: at +eccentricity); the width's edges
TORSION = ("eccentricity_m", "torsional_stiffness_Nm2", "radius_of_gyration_m", "width_m")
COLUMNS = ", ".join(REQUIRED + STIFFNESS + OPTIONAL)
SUPPORTS = ("simply_supported", "continuous")
# the inventory's track -> the check file's (direct_fastening as a check file spells it)
TRACKS = {"ballasted": "ballasted", "direct": "direct_fastening",
          "direct_fastening": "direct_fastening"}  # fmt: skip
DECK_TYPES = ("steel_composite", "prestressed_concrete", "reinforced_concrete", "filler_beam")
DELIMITERS = {",": "comma", ";": "semicolon", "\t": "tab"}
DECIMALS = (".", ",")
#: Plausibility bounds (warnings, not errors): mass per length (kg/m), the tool's choice
#: (a single-track deck with its ballast weighs a few to a few tens of t/m)
MASS_RANGE = (2e3, 60e3)
#: f1 below FREQUENCY_FAR x the lower limit of Figure 6.10, or above the upper limit /
#: FREQUENCY_FAR, is "far outside" the band (a warning: a typo, or a bridge to look at)
FREQUENCY_FAR = 0.7
#: f1 given beside EI and m: a warning where they disagree by more than this
CONSISTENCY = 0.10
#: A row's `trains` cell: specs separated by ';', '|' or spaces
TRAIN_SEPARATORS = re.compile(r"[;|\s]+")
# a bridge id and a line name: each names a results folder and a workflow wildcard
NAME = re.compile(r"[A-Za-z0-9._-]+")


@dataclass(frozen=True)
class Dialect:
    """How a CSV inventory is written: its field separator and decimal mark."""

    delimiter: str = ","
    decimal: str = "."

    def describe(self) -> str:
        return f"{DELIMITERS[self.delimiter]}-separated, decimal '{self.decimal}'"


@dataclass(frozen=True)
class BridgeRow:
    """One validated inventory row (SI units; chainage in km, damping as given)."""

    id: str
    line_no: int
    chainage_km: float
    spans: tuple[float, ...]
    support: str
    mass_per_length: float
    bending_stiffness: float | None
    f1: float | None
    damping: str  # a Table 6.6 deck type, or a ratio in % as text
    track: str  # 'ballasted', 'direct' or 'direct_fastening'
    mass_factor: tuple[float, float] | None = None  # (lower, upper); None: the line's
    deck_type: str = ""  # the Table 6.6 type a ratio is held to ('' unknown)
    trains: tuple[str, ...] = ()  # the row's own trains; (): the line's
    warnings: tuple[str, ...] = ()  # plausibility warnings, read before any job
    tracks: int = 0  # the tracks the deck carries; 0: the line's (default 1)
    #: torsion (all None: a 2-D beam): the tracks' eccentricity (m), GJ (N m2), the radius
    #: of gyration (m), the deck's width (m)
    eccentricity: float | None = None
    torsional_stiffness: float | None = None
    radius_of_gyration: float | None = None
    width: float | None = None

    def to_json(self) -> str:
        """The row as text: its job's parameter (an edited row reruns its bridge)."""
        return json.dumps(asdict(self), sort_keys=True)

    @property
    def table_deck_type(self) -> str:
        """The Table 6.6 type of the deck: the damping's, or the deck_type column's."""
        return self.damping if self.damping in DECK_TYPES else self.deck_type


def read_inventory(path: str | Path, dialect: Dialect | None = None,
                   trains: tuple[str, ...] = ("hslm",)) -> tuple[BridgeRow, ...]:  # fmt: skip
    """Every row of an inventory (CSV or .xlsx), validated; InputError lists every bad field
    of every row at once. `dialect`: the CSV's separator and decimal mark (None: detected);
    `trains`: the line's trains, for the rows without their own (a simply supported span
    below 7 m with HSLM-A only is refused here, before any job)."""
    path = Path(path)
    where = f"inventory '{path}'"
    if not path.is_file():
        raise InputError(f"{where}: no such file")
    if path.suffix.lower() == ".xlsx":
        (header, records), decimal = _read_xlsx(path, where), "."
    else:
        header, records, decimal = _read_csv(path, where, dialect)
    header = [h.strip() for h in header]
    known = REQUIRED + STIFFNESS + OPTIONAL
    missing = [c for c in REQUIRED if c not in header]
    if not any(c in header for c in STIFFNESS):
        missing.append("bending_stiffness_Nm2 or f1_hz")
    extra = [c for c in header if c not in known]
    if missing or extra:
        said = [f"missing column(s) {', '.join(missing)}"] if missing else []
        guesses = {c: difflib.get_close_matches(c, known, n=1) for c in extra}
        said += ["unknown column(s) " + ", ".join(
            c + (f" (did you mean {guesses[c][0]}?)" if guesses[c] else "") for c in extra
        )] if extra else []  # fmt: skip
        raise InputError(f"{where}: {'; '.join(said)} (columns: {COLUMNS}; the header read: "
                         f"{', '.join(header)})")  # fmt: skip
    rows, errors, seen = [], [], {}
    train_cache: dict[tuple[str, ...], Any] = {}
    for line_no, cells in records:
        if not any(c.strip() for c in cells):
            continue  # an empty line
        if len(cells) != len(header):
            errors.append(f"line {line_no}: this row has {len(cells)} fields, the header "
                          f"{len(header)} (a list or a decimal comma not quoted? quote a "
                          "field that holds the separator, e.g. spans_m as "
                          "\"20;25;20\")")  # fmt: skip
            continue
        values = {h: c.strip() for h, c in zip(header, cells, strict=True)}
        row, bad = _row(values, line_no, decimal, trains, train_cache, path.parent)
        if bad:
            errors += [f"line {line_no}: {b}" for b in bad]
            continue
        if row.id in seen:
            errors.append(f"line {line_no}: field 'id': '{row.id}' repeats line "
                          f"{seen[row.id]}")  # fmt: skip
            continue
        seen[row.id] = line_no
        rows.append(row)
    if errors:
        bad_rows = len({e.split(":")[0] for e in errors})
        raise InputError(f"{where}: {bad_rows} bad row(s) (the others are fine):\n  "
                         + "\n  ".join(errors))  # fmt: skip
    if not rows:
        raise InputError(f"{where}: no bridges")
    return tuple(rows)


def _read_csv(path: Path, where: str, dialect: Dialect | None):
    """(header, [(line number, cells)], decimal mark) of a CSV: a UTF-8 byte-order mark
    dropped (a Windows spreadsheet's cp1252 read where the text is not UTF-8), the separator
    and the decimal mark detected where not declared."""
    raw = path.read_bytes()
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        text = raw.decode("cp1252", errors="replace")
    first = next((ln for ln in text.splitlines() if ln.strip()), "")
    if dialect is None:
        counts = {d: first.count(d) for d in DELIMITERS}
        delimiter = max(counts, key=counts.get) if any(counts.values()) else ","
    else:
        delimiter = dialect.delimiter
    reader = csv.reader(io.StringIO(text, newline=""), delimiter=delimiter)
    records = []
    header = None
    for cells in reader:
        line_no = reader.line_num
        if header is None:
            if not any(c.strip() for c in cells):
                continue
            header = cells
            continue
        records.append((line_no, cells))
    if header is None:
        raise InputError(f"{where}: the file is empty (columns: {COLUMNS})")
    if dialect is not None:
        decimal = dialect.decimal
    else:  # a decimal comma: numbers such as 12,5 where ',' does not separate fields
        numeric = re.compile(r"^-?\d+,\d+(;-?\d+(,\d+)?)*$")
        decimal = "," if delimiter != "," and any(
            numeric.match(c.strip()) for _, cells in records for c in cells) else "."  # fmt: skip
    return header, records, decimal


def _read_xlsx(path: Path, where: str):
    """(header, [(row number, cells)]) of a workbook's first sheet, every cell as text."""
    try:
        import pandas as pd

        frame = pd.read_excel(path, sheet_name=0, dtype=str, header=None, engine="openpyxl")
    except ImportError as exc:
        raise InputError(f"{where}: reading .xlsx needs openpyxl ({exc})") from None
    except Exception as exc:  # a damaged workbook: one line
        raise InputError(f"{where}: not a readable .xlsx workbook ({exc})") from None
    frame = frame.fillna("")
    table = [[str(c) for c in row] for row in frame.itertuples(index=False)]
    start = next((i for i, r in enumerate(table) if any(c.strip() for c in r)), None)
    if start is None:
        raise InputError(f"{where}: the first sheet is empty (columns: {COLUMNS})")
    header = [c for c in table[start]]
    while header and not header[-1].strip():
        header.pop()
    n = len(header)
    records = []
    for i, r in enumerate(table[start + 1 :], start=start + 2):
        cells = r[:n] + [c for c in r[n:] if c.strip()]  # extra filled cells count
        records.append((i, cells))
    return header, records


def _row(cells: dict[str, str], line_no: int, decimal: str, line_trains: tuple[str, ...],
         cache: dict, folder: Path) -> tuple[BridgeRow | None, list[str]]:  # fmt: skip
    """The row's BridgeRow and the list of its bad fields (every one, not the first)."""
    bad: list[str] = []

    def number(key: str, minimum: float, text: str | None = None,
               physical: str = "") -> float | None:  # fmt: skip
        raw = cells.get(key, "") if text is None else text
        value = _to_float(raw, decimal)
        if value is None or not (math.isfinite(value) and value > minimum):
            bad.append(f"field '{key}' must be a number > {minimum:g}, got {raw!r}")
            return None
        if physical:  # what no deck can have: refused (_fields.PHYSICAL_BOUNDS)
            try:
                within_physical(physical, value, f"field '{key}'")
            except InputError as exc:
                low = value < PHYSICAL_BOUNDS[physical][0] and physical == "mass_per_length"
                bad.append(str(exc) + (" (kN/m typed as kg/m? 1 kN/m is 102 kg/m)" if low
                                       else ""))  # fmt: skip
                return None
        return value

    bridge_id = cells["id"]
    if not NAME.fullmatch(bridge_id):
        bad.append(f"field 'id' must be ASCII letters, digits, '.', '_' or '-' (it names the "
                   f"bridge's results folder), got {bridge_id!r}")  # fmt: skip
    chainage = number("chainage_km", -1e6)
    parts = [p for p in cells["spans_m"].split(";")]
    spans = tuple(_to_float(p, decimal) for p in parts)
    if not spans or not all(s is not None and 1.0 <= s <= 200.0 for s in spans):
        bad.append(f"field 'spans_m' must be span lengths in [1, 200] m separated by ';' "
                   f"(e.g. 12.5 or 20;25;20), got {cells['spans_m']!r}")  # fmt: skip
        spans = ()
    support = cells["support"].lower()  # as a spreadsheet may capitalise it
    if support not in SUPPORTS:
        bad.append(f"field 'support' must be one of {', '.join(SUPPORTS)}, got {support!r}")
    elif support == "simply_supported" and len(spans) > 1:
        bad.append(f"field 'spans_m': a simply_supported bridge has one span, got "
                   f"{cells['spans_m']!r} (continuous for several)")  # fmt: skip
    elif support == "continuous" and len(spans) == 1:
        bad.append(f"field 'spans_m': a continuous bridge has two or more spans, got "
                   f"{cells['spans_m']!r} (simply_supported for one; or every span, e.g. "
                   "20;25;20)")  # fmt: skip
    mass = number("mass_per_length_kg_m", 0.0, physical="mass_per_length")
    given = [c for c in STIFFNESS if cells.get(c, "")]
    if not given:
        bad.append("give 'bending_stiffness_Nm2' or 'f1_hz' (or both), not neither")
    ei = (number("bending_stiffness_Nm2", 0.0, physical="bending_stiffness")
          if STIFFNESS[0] in given else None)  # fmt: skip
    f1 = number("f1_hz", 0.0, physical="f1") if STIFFNESS[1] in given else None
    damping = cells["damping"]
    damping = damping.lower() if damping.lower() in DECK_TYPES else damping
    ratio = _to_float(damping, decimal)
    if damping not in DECK_TYPES and (ratio is None or not (0 < ratio < 20)):
        bad.append(f"field 'damping' must be a Table 6.6 deck type ({', '.join(DECK_TYPES)}) "
                   f"or a ratio in % in (0, 20), got {damping!r}")  # fmt: skip
    elif damping not in DECK_TYPES:
        damping = f"{ratio:g}"  # a decimal comma read
    track = cells["track"].lower()
    if track not in TRACKS:
        bad.append(f"field 'track' must be one of {', '.join(TRACKS)}, got {track!r}")
    deck_type = cells.get("deck_type", "").lower()
    if deck_type and deck_type not in DECK_TYPES:
        bad.append(f"field 'deck_type' must be one of {', '.join(DECK_TYPES)} (or empty), got "
                   f"{deck_type!r}")  # fmt: skip
    elif deck_type and damping in DECK_TYPES and deck_type != damping:
        bad.append(f"field 'deck_type' is {deck_type!r}, but the damping is Table 6.6 for "
                   f"{damping!r}: give one deck type")  # fmt: skip
    factors = [cells.get(c, "") for c in OPTIONAL[:2]]
    mass_factor = None
    if any(factors):
        if not all(factors):
            bad.append("give both 'mass_factor_lower' and 'mass_factor_upper', or neither")
        else:
            lower, upper = (number(c, 0.0) for c in OPTIONAL[:2])
            if lower is not None and upper is not None:
                if lower > upper:
                    bad.append(f"field 'mass_factor_lower' ({lower:g}) is above "
                               f"'mass_factor_upper' ({upper:g})")  # fmt: skip
                mass_factor = (lower, upper)
    trains = tuple(_train_file(t, folder, line_no)
                   for t in TRAIN_SEPARATORS.split(cells.get("trains", "")) if t)  # fmt: skip
    loaded = _trains(trains or line_trains, cache, bad)
    if spans and support == "simply_supported" and loaded is not None:
        short = _short_span_message(spans, loaded, bool(trains))
        if short:
            bad.append(short)
    tracks = 0
    if cells.get("tracks", ""):
        value = _to_float(cells["tracks"], decimal)
        if value is None or value != int(value) or not 1 <= value <= 8:
            bad.append(
                f"field 'tracks' must be the number of tracks on the deck, a whole "
                f"number from 1 to 8 (or empty: the line's), got {cells['tracks']!r}"
            )
        else:
            tracks = int(value)
    torsion = {key: number(key, 0.0) if cells.get(key, "") else None for key in TORSION
               if key != "eccentricity_m"}  # fmt: skip
    torsion["eccentricity_m"] = None
    ecc = cells.get("eccentricity_m", "")
    if ecc:  # an eccentricity may be 0 or negative (one track off the axis)
        torsion["eccentricity_m"] = _to_float(ecc, decimal)
        if torsion["eccentricity_m"] is None or abs(torsion["eccentricity_m"]) > 30:
            bad.append(f"field 'eccentricity_m' must be the tracks' distance from the deck "
                       f"axis, within 30 m, got {ecc!r}")  # fmt: skip
    e, width = torsion["eccentricity_m"], torsion["width_m"]
    if e is not None and width is not None:
        from trainbridge.bridges.torsion import GAUGE

        if abs(e) + GAUGE / 2 > width / 2 + 1e-9:
            bad.append(f"field 'eccentricity_m' must put the tracks' rails on the deck: |e| + "
                       f"gauge/2 ({GAUGE:g} m) within width_m / 2 = {width / 2:g} m, got "
                       f"{ecc!r}")  # fmt: skip
    if any(v is not None for k, v in torsion.items() if k != "torsional_stiffness_Nm2") and \
            torsion["torsional_stiffness_Nm2"] is None:  # fmt: skip
        bad.append("field 'torsional_stiffness_Nm2' is needed with eccentricity_m, "
                   "radius_of_gyration_m or width_m (a deck with torsion), or leave them all "
                   "empty (a 2-D beam)")  # fmt: skip
    elif torsion["torsional_stiffness_Nm2"] is not None and torsion["radius_of_gyration_m"] is None:
        bad.append("field 'radius_of_gyration_m' is needed with torsional_stiffness_Nm2 (the "
                   "mass moment of inertia m r^2)")  # fmt: skip
    if bad:
        return None, bad
    row = BridgeRow(bridge_id, line_no, chainage, spans, support, mass, ei, f1, damping, track,
                    mass_factor, deck_type, trains, tracks=tracks,
                    eccentricity=torsion["eccentricity_m"],
                    torsional_stiffness=torsion["torsional_stiffness_Nm2"],
                    radius_of_gyration=torsion["radius_of_gyration_m"],
                    width=torsion["width_m"])  # fmt: skip
    return replace(row, warnings=tuple(plausibility(row))), []


def _to_float(text: str, decimal: str) -> float | None:
    """A cell as a number (a decimal comma read where the file uses one); None if not."""
    from trainbridge._fields import as_number

    text = text.strip()
    if decimal == ",":
        text = text.replace(".", "") if re.match(r"^-?\d{1,3}(\.\d{3})+(,\d+)?$", text) else text
        text = text.replace(",", ".")
    return as_number(text)


def _train_file(spec: str, folder: Path, line_no: int) -> str:
    """A row's train: a catalogue name as it is, a file relative to the inventory."""
    from trainbridge.eurocode.checkfile import input_path
    from trainbridge.trains import is_file_spec

    if not is_file_spec(spec):
        return spec
    return input_path(spec, folder, f"inventory line {line_no}", "trains")


def _trains(specs: tuple[str, ...], cache: dict, bad: list[str]):
    """The trains of a row, loaded once per distinct list (None where one is bad)."""
    if specs in cache:
        return cache[specs]
    from trainbridge.trains import load_train, names, train_label

    try:
        loaded = {train_label(s): load_train(s) for s in names(",".join(specs))}
    except InputError as exc:
        bad.append(f"field 'trains': {exc}")
        return None
    cache[specs] = loaded
    return loaded


def _short_span_message(spans, loaded, own: bool) -> str:
    """The remedy for a simply supported span below 7 m with HSLM-A alone (EN 1991-2
    6.4.6.1.1, Table 6.4: HSLM-B there), '' where the row is fine."""
    from trainbridge.eurocode.checkfile import needs_hslm_b

    if not needs_hslm_b(spans[:1], loaded):  # its first span (one, where valid)
        return ""
    whose = "its trains" if own else "the line's trains"
    return (f"field 'spans_m': a simply supported span of {spans[0]:g} m needs HSLM-B (EN 1991-2 "
            f"6.4.6.1.1, Table 6.4), and {whose} are HSLM-A only: give the row a 'trains' "
            "column such as hslm-b:10:3.5 (N and D read from Figure 6.14 for the span) or an "
            "axle-load train file")  # fmt: skip


def plausibility(row: BridgeRow) -> list[str]:
    """Warnings (not errors) for values that run but are likely wrong: a mass per length
    outside MASS_RANGE (kN/m typed as kg/m?), f1 far outside Figure 6.10's band at the
    span, and f1 against EI and m where all three are given (a simple span's first
    frequency (pi / 2 L^2) sqrt(EI / m); a continuous deck's that of its longest span,
    the lowest bound of its first mode)."""
    from trainbridge.eurocode.rules import frequency_limits

    out = []
    low, high = MASS_RANGE
    if not (low <= row.mass_per_length <= high):
        hint = " (kN/m typed as kg/m? 1 kN/m is 102 kg/m)" if row.mass_per_length < low else ""
        out.append(f"mass per length {row.mass_per_length:g} kg/m is outside {low / 1e3:g} to "
                   f"{high / 1e3:g} t/m{hint}")  # fmt: skip
    span = max(row.spans)
    if row.f1 is not None:
        try:
            lower, upper = frequency_limits(span)
        except InputError:
            lower = upper = math.nan
        if math.isfinite(lower) and not (FREQUENCY_FAR * lower <= row.f1 <= upper / FREQUENCY_FAR):
            out.append(f"f1 = {row.f1:g} Hz is far outside EN 1991-2 Figure 6.10's band at L = "
                       f"{span:g} m ({lower:.3g} to {upper:.3g} Hz): a typo?")  # fmt: skip
        if row.bending_stiffness is not None:
            f_beam = math.pi / (2 * span**2) * math.sqrt(row.bending_stiffness
                                                         / row.mass_per_length)  # fmt: skip
            if abs(row.f1 / f_beam - 1) > CONSISTENCY:
                out.append(f"f1 = {row.f1:g} Hz given, but EI and m give {f_beam:.3g} Hz for a "
                           f"{span:g} m span ({100 * abs(row.f1 / f_beam - 1):.0f} % apart): the "
                           "check uses the f1 given (EI scaled to it); check the row")  # fmt: skip
    return out


def dialect_of(data: Any, where: str) -> Dialect | None:
    """The line file's `csv:` block ({delimiter, decimal}); None: detect them."""
    if data is None:
        return None
    if not isinstance(data, dict) or set(data) - {"delimiter", "decimal"}:
        raise InputError(f"{where}: field 'csv' must be {{delimiter: ',' | ';' | tab, decimal: "
                         f"'.' | ','}}, got {data!r}")  # fmt: skip
    delimiter = {"tab": "\t", "\\t": "\t"}.get(str(data.get("delimiter", ",")),
                                               str(data.get("delimiter", ",")))  # fmt: skip
    decimal = str(data.get("decimal", "."))
    if delimiter not in DELIMITERS:
        raise InputError(f"{where}: field 'csv.delimiter' must be one of ',', ';' or tab, got "
                         f"{data.get('delimiter')!r}")  # fmt: skip
    if decimal not in DECIMALS or decimal == delimiter:
        raise InputError(f"{where}: field 'csv.decimal' must be '.' or ',' (not the "
                         f"delimiter), got {data.get('decimal')!r}")  # fmt: skip
    return Dialect(delimiter, decimal)
