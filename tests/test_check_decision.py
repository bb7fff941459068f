"""Is a dynamic analysis needed (EN 1991-2 Figures 6.9 and 6.10), how fast may trains run
(the permissible line speed), and the L / 600 deflection (EN 1990 A2.4.4.2.3(1))."""

import csv
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

import trainbridge.eurocode as checks
from trainbridge.bridges import Bridge
from trainbridge.cli import main
from trainbridge.errors import InputError
from trainbridge.eurocode import rules as eurocode
from trainbridge.io import to_dataset


@pytest.mark.parametrize(("span", "lower", "upper"), [
    (5.0, 16.0, 28.431),    # 80 / 5; 94.76 x 5^-0.748 = 94.76 x 0.30004
    (20.0, 4.0, 10.080),    # 80 / 20; 94.76 x 0.10637
    (34.0, 2.9235, 6.7776),  # 23.58 x 34^-0.592 = 23.58 x 0.12398; 94.76 x 0.071524
    (80.0, 1.7616, 3.5737),  # 23.58 x 0.074708; 94.76 x 0.037713
])  # fmt: skip
def test_figure_6_10_limits_against_hand_values(span, lower, upper):
    lo, hi = eurocode.frequency_limits(span)
    assert lo == pytest.approx(lower, rel=2e-4) and hi == pytest.approx(upper, rel=2e-4)


def test_figure_6_10_lower_limit_is_continuous_at_20_m_and_bounded_to_4_100_m():
    assert eurocode.frequency_limits(20.0)[0] == pytest.approx(
        23.58 * 20.0**-0.592, rel=1e-3)  # fmt: skip
    for span in (3.0, 120.0):
        with pytest.raises(InputError, match="4 m <= L <= 100 m"):
            eurocode.frequency_limits(span)


@pytest.mark.parametrize(("speed", "n0", "required", "why"), [
    (160.0, 6.0, False, "note (6)"),   # 4.0 <= 6 <= 10.08 Hz at L = 20 m
    (160.0, 12.0, True, "note (7)"),   # above the upper limit
    (160.0, 3.0, True, "below the lower limit"),
    (250.0, 6.0, True, "torsional frequency"),  # above 200 km/h: not evaluated, safe side
])  # fmt: skip
def test_figure_6_9_decision_for_a_20_m_span(speed, n0, required, why):
    got, reason = eurocode.dynamic_analysis_decision(speed, [n0], 20.0, True)
    assert got is required and why in reason


def test_a_span_outside_figure_6_10_is_not_decided():
    got, reason = eurocode.dynamic_analysis_decision(160.0, [30.0], 3.0, True)
    assert got is None and "outside Figure 6.10" in reason


def test_every_mass_variant_must_lie_within_the_limits():
    """n0 of the lower mass above the upper limit decides, though the upper mass is inside."""
    got, reason = eurocode.dynamic_analysis_decision(160.0, [10.5, 9.5], 20.0, True)
    assert got is True
    # the reason names which n0 lies outside, not the range as if all did (9.83 Hz at 20 m)
    assert reason.startswith("n0 = 9.5 to 10.5 Hz over the mass variants, 10.5 Hz above "
                             "the upper limit (Figure 6.10 at L = 20 m: ")  # fmt: skip
    _, one = eurocode.dynamic_analysis_decision(160.0, [10.5], 20.0, True)
    assert one.startswith("n0 = 10.5 Hz is above the upper limit")


@pytest.mark.parametrize(("speeds", "passes", "factor", "want"), [
    ([144, 145, 146, 147], [1, 1, 1, 0], 1.2, math.floor(146 / 1.2)),
    ([144, 145, 146, 147], [1, 1, 1, 1], 1.2, math.inf),
    ([144, 145, 146], [0, 1, 1], 1.2, math.nan),
    ([150, 155, 160, 165], [1, 1, 0, 1], 1.0, 155),  # a later pass does not help
])  # fmt: skip
def test_permissible_line_speed_of_a_pass_list(speeds, passes, factor, want):
    got = eurocode.permissible_line_speed(np.array(speeds, float), np.array(passes, bool),
                                          factor)  # fmt: skip
    assert (math.isnan(got) and math.isnan(want)) or got == want


def _check_file(tmp_path, **edits) -> Path:
    """A check file of the 15 m span (HSLM-A1 and A4, 200 km/h, scanned to 360 km/h), with
    `edits` (a field given as None is left out)."""
    data = {"bridge": str(Path("config/bridges/short_15m.yaml").resolve()),
            "mass_factor": {"lower": 0.9, "upper": 1.1}, "track": "ballasted",
            "line_speed_kmh": 200, "trains": ["hslm-a1", "hslm-a4"],
            "max_speed_kmh": 360}  # fmt: skip
    data.update(edits)
    data = {k: v for k, v in data.items() if v is not None}
    path = tmp_path / f"check{len(list(tmp_path.glob('*.yaml')))}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def _check(tmp_path, **edits):
    check = checks.load_check(str(_check_file(tmp_path, **edits)))
    envelopes = {(v, t): to_dataset(checks.envelope_job(check, v, t)) for v in check.variants
                 for t in check.train_labels}  # fmt: skip
    return check, envelopes


def test_permissible_speed_is_the_last_line_speed_whose_design_speeds_all_pass(tmp_path):
    """An independent loop over line speeds V = 120, 121, ... km/h: V passes when every
    scanned speed from 144 km/h up to the first one at or above 1.2 V is below the limit
    (the design speed 1.2 V itself is covered only by a passing scanned speed at or above
    it), for every train and mass."""
    check, envelopes = _check(tmp_path)
    got = {(p["train"], p["variant"]): p["v_permissible_kmh"]
           for p in checks.permissible_speeds(check, envelopes)
           if p["criterion"] == "peak deck acceleration"}  # fmt: skip
    best = {}
    for (variant, train), ds in envelopes.items():
        a = ds.a_deck_max.sel(model="moving", train=train).values
        speeds = ds.speed_kmh.values
        ok = None
        for v in range(120, 301):
            cover = speeds[speeds >= 1.2 * v - 1e-9].min()
            if np.all(a[speeds <= cover] <= 3.5):
                ok = v
            else:
                break
        best[(train, variant)] = ok
        assert got[(train, variant)] == ok, (train, variant)
    assert got[("all", "all")] == min(best.values())
    assert got[("all", "all")] < check.line_speed_kmh  # the 15 m span fails at 1.2 x 200
    # the summary's last row says it; the wider scan does not change the verdict rows
    rows = checks.summary(check, envelopes)
    deck = next(r for r in rows if r["criterion"].startswith(
        "maximum permissible line speed by the peak deck"))  # fmt: skip
    assert deck["value"] == got[("all", "all")]
    # the one answer: Figure 6.9 note (6) exempts the 15 m span (n0 within the limits)
    # up to 200 km/h, so the dynamic analysis's lower speed is information only
    assert rows[-1]["value"] == 200.0
    assert "Figure 6.9 note (6)" in rows[-1]["criterion"]
    assert f"allows {got[('all', 'all')]:g} km/h" in rows[-1]["criterion"]
    deck = checks.deck_row(rows)
    assert deck["speed_kmh"] <= 1.2 * check.line_speed_kmh


def test_more_damping_never_lowers_the_permissible_speed(tmp_path):
    low, env_low = _check(tmp_path, damping=0.0185)
    high, env_high = _check(tmp_path, damping=0.04)
    v = [next(p["v_permissible_kmh"] for p in checks.permissible_speeds(c, e)
              if p["train"] == "all") for c, e in ((low, env_low), (high, env_high))]  # fmt: skip
    assert v[1] >= v[0]


def test_a_bridge_that_passes_everywhere_reports_the_top_of_the_scan(tmp_path):
    stiff = tmp_path / "stiff.yaml"
    stiff.write_text(yaml.safe_dump({"name": "stiff", "length": 15.0,
                                     "mass_per_length": 30000.0, "bending_stiffness": 2.0e11,
                                     "damping_ratio": 0.03}))  # fmt: skip
    check, envelopes = _check(tmp_path, bridge=str(stiff), trains=["hslm-a1"])
    rows = [p for p in checks.permissible_speeds(check, envelopes) if p["train"] == "all"]
    assert rows[0]["v_permissible_kmh"] == math.inf
    text = checks.permissible_text(check, math.inf, 1.2)
    assert text.startswith(">= 300 km/h")  # 360 / 1.2


def test_check_writes_and_prints_the_permissible_speed(tmp_path, capsys):
    path = _check_file(tmp_path, mass_factor={"lower": 1.0, "upper": 1.0}, line_speed_kmh=160,
                       trains=["hslm-a1"], max_speed_kmh=None)  # fmt: skip
    out = tmp_path / "out"
    assert main(["check", str(path), "--out-dir", str(out), "--permissible-speed"]) == 0
    printed = capsys.readouterr().out
    assert "maximum permissible line speed" in printed
    with open(out / "permissible_speed.csv", newline="") as f:
        table = list(csv.DictReader(f))
    assert list(table[0]) == ["criterion", "train", "variant", "v_permissible_kmh", "bound",
                              "set_by", "reason"]  # fmt: skip
    # per criterion (the deck acceleration, the uplift) one row per train and 'all'
    assert [(r["criterion"], r["train"]) for r in table] == [
        ("peak deck acceleration", "hslm-a1"),
        ("peak deck acceleration", "all"),
        ("uplift (EQU)", "hslm-a1"),
        ("uplift (EQU)", "all"),
        ("every criterion", "hslm-a1"),
    ]
    assert table[-1]["criterion"] == "every criterion"  # the one answer, with its reason
    assert "Figure 6.9 note (6)" in table[-1]["reason"]
    assert table[-1]["set_by"] == "EN 1991-2 Figure 6.9 note (6)"
    md = (out / "summary.md").read_text()
    lines = md.splitlines()
    first = lines[lines.index("|---|---|---:|---:|---:|---|---|") + 1]  # the table's first row
    assert first.startswith("| dynamic analysis required:")


def test_permissible_speed_needs_a_whole_check(tmp_path, capsys):
    assert (
        main(
            [
                "check",
                "config/test/checks/tiny.yaml",
                "--variant",
                "lower",
                "--train",
                "hslm-a1",
                "--out",
                str(tmp_path / "a.nc"),
                "--permissible-speed",
            ]
        )
        == 2
    )
    assert "'--permissible-speed' needs '--out-dir DIR'" in capsys.readouterr().err


def test_a_scan_below_the_design_speed_is_one_clear_line(tmp_path, capsys):
    path = _check_file(tmp_path, mass_factor={"lower": 1.0, "upper": 1.0}, line_speed_kmh=300,
                       trains=None, max_speed_kmh=330)  # fmt: skip
    assert main(["check", str(path), "--out-dir", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "field 'max_speed_kmh' must be a speed from 1.2 x line_speed_kmh = 360" in err
    assert err.count("\n") == 1


def test_l_over_600_row_is_beam_theory_times_phi(tmp_path):
    """A 20 m span: LM71 centred at mid-span, sum P a (3 L^2 - 4 a^2) / (48 EI) plus the
    80 kN/m beyond 0.8 m of the outer axles, times Phi2 (L_Phi = 20 m); limit 20 / 600."""
    span, ei = 20.0, 2.0e10
    bridge_file = tmp_path / "b.yaml"
    bridge_file.write_text(yaml.safe_dump({"name": "b", "length": span,
                                           "mass_per_length": 1.5e4, "bending_stiffness": ei,
                                           "damping_ratio": 0.02}))  # fmt: skip
    check, envelopes = _check(tmp_path, bridge=str(bridge_file), trains=["hslm-a1"],
                              max_speed_kmh=240)  # fmt: skip
    axles = span / 2 + np.array([-2.4, -0.8, 0.8, 2.4])
    a = np.minimum(axles, span - axles)
    c = span / 2 - 3.2
    delta = (np.sum(250e3 * a * (3 * span**2 - 4 * a**2))
             + 2 * 80e3 * (1.5 * span**2 * c**2 - c**4)) / (48 * ei)  # fmt: skip
    phi2 = eurocode.phi2(span)
    row = next(r for r in checks.summary(check, envelopes)
               if r["clause"] == "EN 1990 A2.4.4.2.3(1)")  # fmt: skip
    assert row["value"] == pytest.approx(phi2 * delta, rel=1e-3)
    assert row["limit"] == pytest.approx(span / 600)
    assert row["margin"] == pytest.approx(1 - phi2 * delta / (span / 600), rel=1e-6)
    assert row["verdict"] == ("PASS" if phi2 * delta <= span / 600 else "FAIL")


def test_two_spans_get_one_deflection_row_each():
    from trainbridge.bridges import load_bridge
    from trainbridge.eurocode.jobs import span_deflections

    bridge = load_bridge("config/bridges/two_span_2x20.yaml")
    got = span_deflections(bridge, 1.0)
    assert len(got) == 2 and got[0][0] == pytest.approx(got[1][0], rel=1e-3)  # symmetric
    one = Bridge(length=20.0, mass_per_length=15000.0, bending_stiffness=3.5e10)
    simple = span_deflections(one, 1.0)[0][0]
    assert 0.3 * simple < got[0][0] < simple  # continuity stiffens each span


@pytest.mark.parametrize(("f_max", "dt"), [(30.0, 1e-3), (100.0, 1e-3), (180.0, 5e-4),
                                           (683.0, 1e-3 / 7)])  # fmt: skip
def test_a_checks_time_step_gives_ten_steps_per_period_of_f_max(f_max, dt):
    assert eurocode.check_time_step(f_max) == pytest.approx(dt)
    assert 1.0 / (f_max * eurocode.check_time_step(f_max)) >= 10 - 1e-9


def test_a_5_m_span_runs_with_hslm_b_on_a_finer_step(tmp_path):
    """A stiff 5 m span (f1 = 40.7 Hz, f_max = f3 = 366 Hz) cannot be integrated at 1 ms (the
    filter's Nyquist limit); the check picks 1/4 ms, and HSLM-B runs (EN 1991-2 6.4.6.1.1)."""
    bridge = tmp_path / "b5.yaml"
    bridge.write_text(yaml.safe_dump({"name": "b5", "length": 5.0, "mass_per_length": 12000.0,
                                      "bending_stiffness": 5.0e9,
                                      "damping": {"en1991-2": "filler_beam"}}))  # fmt: skip
    one = {"lower": 1.0, "upper": 1.0}
    check, envelopes = _check(tmp_path, bridge=str(bridge), trains=["hslm-b:15:3.5"],
                              mass_factor=one, max_speed_kmh=240)  # fmt: skip
    assert check.dt == pytest.approx(2.5e-4)
    (ds,) = envelopes.values()
    assert ds.attrs["dt_s"] == pytest.approx(2.5e-4)
    assert np.isfinite(ds.a_deck_max.sel(model="moving")).all()
    rows = checks.summary(check, envelopes)
    assert "above the upper limit" in rows[0]["criterion"]  # n0 = 40.7 Hz > 28.4 Hz at 5 m


@pytest.mark.parametrize(("name", "answer", "why"), [
    ("liu2009_34m", "yes", "torsional frequency"),    # 300 km/h, n0 3.8-4.2 in 2.9-6.8 Hz
    ("short_15m", "yes", "torsional frequency"),      # 300 km/h, n0 6.2-6.9 in 5.3-12.9 Hz
    ("two_span_2x20", "yes", "torsional frequency"),  # 250 km/h; L = L_Phi = 24 m
    ("span_7_5m", "yes", "torsional frequency"),      # 250 km/h, n0 18.1-20.0 in 10.7-21 Hz
])  # fmt: skip
def test_the_decision_of_the_example_checks(name, answer, why):
    check = checks.load_check(f"config/checks/{name}.yaml")
    rows = checks.decision_rows(check)
    assert rows[0]["criterion"].startswith(f"dynamic analysis required: {answer}")
    assert why in rows[0]["criterion"]
    upper, lower = rows[1], rows[2]
    assert upper["margin"] > 0 and lower["margin"] > 0  # n0 within Figure 6.10's limits
    assert "valid" in rows[3]["criterion"] and "not valid" not in rows[3]["criterion"]
