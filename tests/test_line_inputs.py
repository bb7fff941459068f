"""Screen your own line (issue 28): inventories as spreadsheets export them, every bad field
of every row at once, plausibility warnings, a row's own trains and deck type, honest
counts and figures, the line summary's columns. Each test failed on dcd18b9."""

import math
import re
from pathlib import Path

import numpy as np
import pytest

import trainbridge.eurocode as checks
from trainbridge.cli import main
from trainbridge.errors import InputError
from trainbridge.eurocode.line import (
    Dialect,
    check_of,
    line_counts,
    read_inventory,
    read_line,
    run_bridge,
    write_line_summary,
)
from trainbridge.plots.lines import permissible_points

HEADER = ["id", "chainage_km", "spans_m", "support", "mass_per_length_kg_m", "f1_hz",
          "damping", "track", "deck_type", "trains"]  # fmt: skip
ROWS = [
    ["A1", "1.250", "12.5", "simply_supported", "9000", "9.5", "filler_beam", "ballasted", "",
     ""],
    ["A2", "3.500", "20;20", "continuous", "15000", "5.5", "1.2", "ballasted",
     "prestressed_concrete", ""],
    ["A3", "7.125", "5", "simply_supported", "8000", "22.5", "2.5", "direct", "filler_beam",
     "hslm-b:10:3.5"],
]  # fmt: skip


def _line(tmp_path: Path, inventory: str = "l.csv", **settings) -> Path:
    text = {"trains": "[hslm-a1, hslm-a7]", "line_speed_kmh": 160, "target_speed_kmh": 200,
            "mass_factor": "{lower: 0.9, upper: 1.1}", **settings}  # fmt: skip
    if inventory != "l.csv":
        text["inventory"] = inventory
    (tmp_path / "l.yaml").write_text("".join(f"{k}: {v}\n" for k, v in text.items()))
    return tmp_path / "l.yaml"


def _plain(tmp_path: Path, rows=ROWS) -> Path:
    path = tmp_path / "l.csv"
    path.write_text("\n".join(",".join(r) for r in [HEADER, *rows]) + "\n")
    return path


def _spreadsheet_csv(tmp_path: Path, name: str = "excel.csv") -> Path:
    """What a European spreadsheet saves: a UTF-8 byte-order mark, ';' between fields,
    decimal commas, CRLF line ends; a cell holding ';' (spans) quoted."""

    def cell(c: str) -> str:
        c = c.replace(".", ",") if c.replace(".", "").replace(";", "").isdigit() else c
        return f'"{c}"' if ";" in c else c

    text = "\r\n".join(";".join(cell(c) for c in r) for r in [HEADER, *ROWS]) + "\r\n"
    path = tmp_path / name
    path.write_bytes(b"\xef\xbb\xbf" + text.encode())
    return path


def _xlsx(tmp_path: Path) -> Path:
    import pandas as pd

    frame = pd.DataFrame(ROWS, columns=HEADER)
    for column in ("chainage_km", "mass_per_length_kg_m", "f1_hz"):
        frame[column] = frame[column].astype(float)  # numbers as a workbook holds them
    path = tmp_path / "l.xlsx"
    frame.to_excel(path, index=False)
    return path


def test_a_spreadsheets_csv_and_an_xlsx_read_as_the_plain_csv(tmp_path):
    """Before: 'missing column(s) id, ...' while the header showed id (the BOM), and no
    .xlsx at all."""
    plain = read_inventory(_plain(tmp_path))
    excel = read_inventory(_spreadsheet_csv(tmp_path))
    book = read_inventory(_xlsx(tmp_path))
    assert [r.to_json() for r in excel] == [r.to_json() for r in plain]
    assert [r.to_json() for r in book] == [r.to_json() for r in plain]
    assert plain[1].spans == (20.0, 20.0) and plain[1].damping == "1.2"
    declared = read_inventory(_spreadsheet_csv(tmp_path), Dialect(";", ","))
    assert [r.to_json() for r in declared] == [r.to_json() for r in plain]


def test_a_line_file_reads_its_xlsx_and_declares_its_csv(tmp_path):
    _xlsx(tmp_path)
    line = read_line(_line(tmp_path, inventory="l.xlsx"), quiet=True)
    assert line.inventory.endswith("l.xlsx") and [r.id for r in line.rows] == ["A1", "A2", "A3"]
    _spreadsheet_csv(tmp_path, "l.csv")
    path = _line(tmp_path, csv='{delimiter: ";", decimal: ","}')
    assert read_line(path, quiet=True).rows[0].chainage_km == 1.25
    bad = _line(tmp_path, csv='{delimiter: ":"}')
    with pytest.raises(InputError, match=r"field 'csv.delimiter' must be one of"):
        read_line(bad)


def test_an_unquoted_list_is_a_row_with_too_many_fields(tmp_path):
    """'20,20' unquoted: before, "field 'support' ... got '20'"."""
    rows = [ROWS[0], ["A2", "3.5", "20,20", "continuous", "15000", "5.5", "1.2", "ballasted",
                      "prestressed_concrete", ""]]  # fmt: skip
    path = _plain(tmp_path, rows)
    with pytest.raises(InputError) as err:
        read_inventory(path)
    assert "line 3: this row has 11 fields, the header 10" in str(err.value)
    assert "'support'" not in str(err.value)


def test_every_bad_field_of_every_row_is_listed_at_once(tmp_path, capsys):
    rows = [["B1", "x", "12.5", "simply", "9000", "9.5", "wood", "gravel", "", ""],
            ROWS[0],
            ["B3", "2", "0.5", "simply_supported", "-1", "9.5", "filler_beam", "ballasted",
             "timber", "hslm-a99"]]  # fmt: skip
    _plain(tmp_path, rows)
    path = _line(tmp_path)
    out = tmp_path / "out"
    assert main(["screen", str(path), "--out-dir", str(out), "--dry-run"]) == 2
    err = capsys.readouterr().err
    assert "2 bad row(s)" in err
    for field in ("line 2: field 'chainage_km'", "line 2: field 'support'",
                  "line 2: field 'damping'", "line 2: field 'track'", "line 4: field 'spans_m'",
                  "line 4: field 'mass_per_length_kg_m'", "line 4: field 'deck_type'",
                  "line 4: field 'trains'"):  # fmt: skip
        assert field in err, field
    assert not out.exists()  # nothing was written


def test_a_one_span_continuous_row_and_a_non_ascii_id_are_named(tmp_path):
    """Before: a one-span 'continuous' row ran as a simple span under its 'continuous'
    label, and an id like 'Brücke1' passed validation to stop the workflow with Snakemake's
    MissingInputException (its folder's wildcard is ASCII)."""
    rows = [ROWS[0], ["C1", "2", "12", "continuous", "9000", "9.5", "filler_beam",
                      "ballasted", "", ""],
            ["Brücke1", "3", "12.5", "simply_supported", "9000", "9.5", "filler_beam",
             "ballasted", "", ""]]  # fmt: skip
    with pytest.raises(InputError) as err:
        read_inventory(_plain(tmp_path, rows))
    text = str(err.value)
    assert "line 3: field 'spans_m': a continuous bridge has two or more spans, got '12'" in text
    assert "line 4: field 'id' must be ASCII letters" in text and "'Brücke1'" in text


def test_a_line_name_that_cannot_name_its_folder_is_one_line(tmp_path, capsys):
    """Before: 'name: my line' stopped the workflow with a MissingInputException."""
    _plain(tmp_path)
    path = _line(tmp_path, name='"my line"')
    assert main(["screen", str(path), "--out-dir", str(tmp_path / "out"), "--dry-run"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "field 'name' must be ASCII letters" in err
    assert "'my line'" in err and not (tmp_path / "out").exists()


def test_direct_fastening_reads_as_a_check_file_spells_it_and_a_typo_gets_a_guess(tmp_path):
    rows = [["D1", "1", "20", "simply_supported", "12000", "5.5", "steel_composite",
             "direct_fastening", "", ""]]  # fmt: skip
    (row,) = read_inventory(_plain(tmp_path, rows))
    assert check_of(read_line(_line(tmp_path), quiet=True), row).track == "direct_fastening"
    path = tmp_path / "typo.csv"
    path.write_text(",".join(HEADER).replace("mass_per_length_kg_m", "mass_per_lenght_kg_m")
                    + "\n")  # fmt: skip
    with pytest.raises(InputError) as err:
        read_inventory(path)
    assert "mass_per_lenght_kg_m (did you mean mass_per_length_kg_m?)" in str(err.value)


def test_a_short_span_with_hslm_a_only_is_refused_before_any_job(tmp_path):
    rows = [ROWS[0], ["S5", "2", "5", "simply_supported", "8000", "22.5", "filler_beam",
                      "ballasted", "", ""]]  # fmt: skip
    _plain(tmp_path, rows)
    with pytest.raises(InputError) as err:
        read_line(_line(tmp_path))
    text = str(err.value)
    assert "line 3: field 'spans_m': a simply supported span of 5 m needs HSLM-B" in text
    assert "'trains' column such as hslm-b:10:3.5" in text


def test_a_rows_trains_and_deck_type_reach_its_check(tmp_path):
    _plain(tmp_path)
    line = read_line(_line(tmp_path), quiet=True)
    short = check_of(line, line.row("A3"))
    assert short.train_labels == ("hslm-b-n10-d3.5",)  # the row's own train
    assert check_of(line, line.row("A1")).train_labels == ("hslm-a1", "hslm-a7")
    # a ratio with its deck type is compared with Table 6.6 (1.2 % > 1.0 % prestressed)
    notes = check_of(line, line.row("A2")).notes
    assert any("above the lower limit 1 % of EN 1991-2 Table 6.6" in n for n in notes)
    # a ratio without a deck type says where to give it
    rows = [ROWS[0][:], [*ROWS[1][:8], "", ""]]
    _plain(tmp_path, rows)
    line = read_line(_line(tmp_path), quiet=True)
    notes = check_of(line, line.row("A2")).notes
    assert any("give the inventory's 'deck_type' column" in n for n in notes)


def test_implausible_values_are_warnings_before_any_job(tmp_path, capsys):
    rows = [["K1", "1", "15", "simply_supported", "1670", "9.5", "filler_beam", "ballasted", "",
             ""],
            ["K2", "2", "15", "simply_supported", "10000", "40", "filler_beam", "ballasted", "",
             ""]]  # fmt: skip
    _plain(tmp_path, rows)
    line = read_line(_line(tmp_path))
    err = capsys.readouterr().err
    assert "K1): mass per length 1670 kg/m is outside 2 to 60 t/m (kN/m typed as kg/m?" in err
    assert "K2): f1 = 40 Hz is far outside EN 1991-2 Figure 6.10's band at L = 15 m" in err
    assert len(line.warnings) == 2
    # EI, m and f1 all given and 30 % apart: the check uses f1, and says so
    (tmp_path / "l.csv").write_text(
        "id,chainage_km,spans_m,support,mass_per_length_kg_m,bending_stiffness_Nm2,f1_hz,"
        "damping,track\nE1,1,15,simply_supported,10000,8.7e9,8.5,filler_beam,ballasted\n"
    )
    line = read_line(_line(tmp_path), quiet=True)
    (warning,) = line.rows[0].warnings
    assert "f1 = 8.5 Hz given, but EI and m give 6.51 Hz" in warning
    assert check_of(line, line.rows[0]).reference_bridge.f1 == pytest.approx(8.5, rel=1e-9)


def test_the_mass_factors_are_required_unless_every_row_gives_them(tmp_path):
    _plain(tmp_path)
    path = _line(tmp_path)
    text = path.read_text().replace("mass_factor: {lower: 0.9, upper: 1.1}\n", "")
    path.write_text(text)
    with pytest.raises(InputError, match=r"field 'mass_factor' is required .* 3 row\(s\) do "
                                         r"not \(line 2, A1, first\)"):  # fmt: skip
        read_line(path)


def _summary_row(ident, km, verdict, permissible, bound="value", warnings=0,
                 by="peak deck acceleration", warning_text=""):  # fmt: skip
    return {"id": ident, "chainage_km": km, "verdict": verdict, "permissible_kmh": permissible,
            "permissible_bound": bound, "permissible_by": by,
            "governing": "peak deck acceleration, ballasted track",
            "dynamic_analysis": "required", "warnings": warnings, "target_speed_kmh": 230.0,
            "margin_pct": -10.0 if verdict == "FAIL" else 10.0, "dynamic_verdict": verdict,
            "dynamic_permissible_kmh": permissible, "input_warnings": 0,
            "warning_text": warning_text}  # fmt: skip


def test_a_bridge_with_no_permissible_speed_allows_neither_today_nor_the_target(tmp_path):
    """Before: 'bridges whose permissible speed is at least today's 160 km/h: 11' where the
    table showed 7 (NaN < today is false), and the figure left those bridges out."""
    _plain(tmp_path, [ROWS[0]])
    line = read_line(_line(tmp_path, line_speed_kmh=160, target_speed_kmh=230), quiet=True)
    rows = [
        _summary_row("X1", 1.0, "PASS", 250.0, "at least"),
        _summary_row("X2", 2.0, "FAIL", 170.0),
        _summary_row("X3", 3.0, "FAIL", math.nan, "none"),
        _summary_row("X4", 4.0, "FAIL", 150.0, warnings=2),
        _summary_row("X5", 5.0, "FAIL", 200.0, by="EN 1991-2 Figure 6.9 note (6)"),
    ]
    c = line_counts(line, rows)
    assert (c["allows_today"], c["allows_target"], c["no_speed"]) == (3, 1, 1)
    assert (c["passed"], c["failed"], c["with_warnings"]) == (1, 4, 1)
    assert c["speed_by_figure_6_9"] == 1  # X5: exempt up to 200 km/h, not its dynamics
    # a WARN row of what its analysis found is counted only where the bridge has one
    assert c["exempt_speed_warned"] == 0
    rows[4] = _summary_row("X5", 5.0, "FAIL", 200.0, by="EN 1991-2 Figure 6.9 note (6)",
                           warnings=2, warning_text="reversed effect: bending moment; "
                           "permissible speed by exemption only: peak deck acceleration "
                           "3.06 x the limit")  # fmt: skip
    assert line_counts(line, rows)["exempt_speed_warned"] == 1
    points = permissible_points(rows, bottom=10.0)
    assert [p[0] for p in points] == ["X1", "X2", "X3", "X4", "X5"]  # every bridge is drawn
    assert points[2][2:] == (10.0, "none") and points[0][3] == "at least"


def test_a_lines_summary_has_its_warnings_simplifications_and_set_by(tmp_path):
    """A two-bridge line run whole: every column the summary promises, the counts from
    line_counts, the xlsx sheets, a removed row's folder removed."""
    import pandas as pd

    rows = [ROWS[0], ["A9", "9", "15", "simply_supported", "10000", "6.5", "filler_beam",
                      "ballasted", "", ""]]  # fmt: skip
    _plain(tmp_path, rows)
    line = read_line(_line(tmp_path, target_speed_kmh=250), quiet=True)
    for row in line.rows:
        run_bridge(check_of(line, row), tmp_path / "bridges" / row.id)
    (tmp_path / "bridges" / "OLD").mkdir()  # a bridge removed from the inventory
    out = write_line_summary(line, tmp_path)
    assert not (tmp_path / "bridges" / "OLD").exists()
    a9 = out[1]
    bridge_rows = checks.read_summary(tmp_path / "bridges/A9/summary.csv")
    assert a9["warnings"] == sum(r["verdict"] == "WARN" for r in bridge_rows)
    assert a9["permissible_kmh"] == checks.overall_row(bridge_rows)["value"]
    assert a9["permissible_by"] and a9["permissible_train"].startswith("hslm-a")
    assert "EI derived from f1 = 6.5 Hz" in a9["simplifications"]
    assert a9["value"] > a9["limit"] > 0 and a9["margin_pct"] < 0  # fails: % and its limit
    md = (tmp_path / "summary.md").read_text()
    c = line_counts(line, out)
    assert f"{c['passed']} of {c['bridges']} bridges pass at 250 km/h" in md
    assert f"at least today's 160 km/h: {c['allows_today']} of 2" in md
    assert "which asks for no dynamic analysis up to it (their dynamic analysis allows less, " \
        f"or was not run that far: information): {c['speed_by_figure_6_9']}, of them " \
        f"{c['exempt_no_dynamic_speed']} while" in md  # fmt: skip
    assert f"and {c['exempt_speed_warned']} with a WARN row of what their analysis found " \
        "below that speed (read it before signing)" in md  # fmt: skip
    assert c["exempt_speed_warned"] == sum(
        r["permissible_by"] == "EN 1991-2 Figure 6.9 note (6)"
        and "permissible speed by exemption only" in r["warning_text"]
        for r in out
    )
    assert c["speed_by_figure_6_9"] == sum(
        r["permissible_by"] == "EN 1991-2 Figure 6.9 note (6)" for r in out
    )
    # every table row has the header's 13 cells: a '|' inside a cell is escaped (before, a
    # bridge's second warning, e.g. its uplift, fell off the rendered table)
    table = [t for t in md.splitlines() if t.startswith("| [")]
    assert len(table) == 2
    assert all(len(re.findall(r"(?<!\\)\|", t)) == 14 for t in table), table
    for r in out:  # the dynamic analysis's own speed beside an exemption of Figure 6.9
        if r["permissible_by"] == "EN 1991-2 Figure 6.9 note (6)":
            assert r["dynamic_permissible_kmh"] < r["permissible_kmh"] == 200.0
            assert f"the dynamic analysis: {r['dynamic_permissible_kmh']:g} km/h" in md
        else:
            assert r["dynamic_permissible_kmh"] == r["permissible_kmh"]
    book = pd.read_excel(tmp_path / "summary.xlsx", sheet_name=None)
    assert set(book) == {"line", "bridge rows", "permissible speeds"}
    assert list(book["line"]["id"]) == ["A1", "A9"]
    assert len(book["bridge rows"]) == sum(
        len(checks.read_summary(tmp_path / "bridges" / i / "summary.csv")) for i in ("A1", "A9")
    )
    assert np.isfinite(book["line"]["margin_pct"]).all()


def test_an_exemptions_set_by_says_when_the_dynamic_analysis_allows_no_speed():
    from trainbridge.eurocode.line.summary import set_by_text

    row = {"permissible_by": "EN 1991-2 Figure 6.9 note (6)", "permissible_train": "hslm-a2",
           "dynamic_permissible_kmh": math.nan, "dynamic_permissible_bound": "none"}  # fmt: skip
    text = set_by_text(row)
    assert "none km/h" not in text and "fails at the lowest scanned" in text
    row |= {"dynamic_permissible_kmh": 145.0, "dynamic_permissible_bound": "exact"}
    assert "the dynamic analysis: 145 km/h, hslm-a2" in set_by_text(row)
