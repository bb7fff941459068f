"""EN 1991-2 / EN 1990 rules against hand calculations; check files and their summary."""

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

import trainbridge.eurocode as checks
from trainbridge.bridges import Bridge, load_bridge
from trainbridge.cli import main
from trainbridge.eurocode import rules as eurocode
from trainbridge.io import to_dataset


@pytest.mark.parametrize(("span", "phi2", "phi3"), [
    (10.0, 1.3061, 1.4592),  # 1.44 / (sqrt(10) - 0.2) + 0.82, 2.16 / (...) + 0.73
    (34.0, 1.0757, 1.1136),
    (3.0, 1.67, 2.0),      # both clamped at their upper bounds
    (200.0, 1.0, 1.0),     # and lower bounds
])  # fmt: skip
def test_dynamic_factors_against_hand_values(span, phi2, phi3):
    assert eurocode.phi2(span) == pytest.approx(phi2, abs=1e-4)
    assert eurocode.phi3(span) == pytest.approx(phi3, abs=1e-4)


def test_phi_irregularity_annex_c_hand_values():
    # L = 10 m, n0 = 8 Hz: the second term vanishes (n0 L / 80 = 1): 0.56 e^-1
    assert eurocode.phi_irregularity(10.0, 8.0, 50.0) == pytest.approx(0.56 * math.exp(-1))
    # L = 34 m, n0 = 4 Hz: 0.56 e^-11.56 + 0.5 (1.7 - 1) e^-2.89 = 5.3e-6 + 0.019452
    assert eurocode.phi_irregularity(34.0, 4.0, 50.0) == pytest.approx(0.019457, abs=1e-6)
    # a = v / 22 below 22 m/s; never negative
    assert eurocode.phi_irregularity(10.0, 8.0, 11.0) == pytest.approx(0.28 * math.exp(-1))
    assert eurocode.phi_irregularity(40.0, 0.5, 50.0) == 0.0


@pytest.mark.parametrize(("spans", "l_phi"), [
    ((34.0,), 34.0), ((20.0, 20.0), 24.0), ((10.0, 30.0), 30.0), ((20.0,) * 3, 26.0),
    ((20.0,) * 6, 30.0),
])  # fmt: skip
def test_determinant_length_table_6_2(spans, l_phi):
    assert eurocode.determinant_length(spans) == pytest.approx(l_phi)


@pytest.mark.parametrize("span", [10.0, 34.0])
def test_lm71_mid_span_deflection_against_beam_theory(span):
    """Four 250 kN axles centred, 80 kN/m from each support to 0.8 m of the outer axles:
    delta = sum P a (3 L^2 - 4 a^2) / (48 EI) + 2 q (3 L^2 c^2 / 2 - c^4) / (48 EI)."""
    ei = 1e10
    bridge = Bridge(length=span, mass_per_length=1e4, bending_stiffness=ei)
    axles = span / 2 + np.array([-2.4, -0.8, 0.8, 2.4])
    a = np.minimum(axles, span - axles)
    point = np.sum(250e3 * a * (3 * span**2 - 4 * a**2)) / (48 * ei)
    c = max(0.0, span / 2 - 3.2)
    udl = 2 * 80e3 * (1.5 * span**2 * c**2 - c**4) / (48 * ei)
    got = eurocode.lm71_static_deflection(bridge.basis(40), span / 2, step=0.005)
    assert got == pytest.approx(point + udl, rel=2e-4)
    assert eurocode.lm71_static_deflection(bridge.basis(40), span / 2, alpha=1.33,
                                           step=0.005) == pytest.approx(1.33 * got)  # fmt: skip


def test_column_interpolator_is_numpys_interp_bitwise():
    """Every column at once, as np.interp column by column: between grid points, on them,
    at the last one, before and beyond the deck (left / right, per column)."""
    rng = np.random.default_rng(7)
    step, n = 0.01, 1201
    values = np.cumsum(rng.normal(size=(n, 5)), axis=0)
    grid = np.arange(n) * step
    x = np.concatenate([rng.uniform(-3.0, 15.0, 4000), grid[::7], [grid[-1], -0.0, 12.0]])
    right = values[-1] * 2.0
    got = eurocode.column_interpolator(step, values)(x, 0.5, right)
    for e in range(values.shape[1]):
        want = np.interp(x, grid, values[:, e], left=0.5, right=right[e])
        np.testing.assert_array_equal(got[:, e], want)


def test_lm71_extreme_is_the_same_for_every_effect_alone_or_together():
    """lm71_extreme takes the effects in blocks; each effect's value is that of the plain
    per-effect placement (np.interp of each axle, the UDL from the cumulative positive
    area), bitwise, on kinked and smooth influence lines of every sign."""
    rng = np.random.default_rng(3)
    step, n = 0.01, 1501
    eta = np.concatenate([np.cumsum(rng.normal(size=(n, 70)), axis=0),
                          rng.normal(size=(n, 3)), np.zeros((n, 1))], axis=1)  # fmt: skip
    grid = np.arange(n) * step
    got = eurocode.lm71_extreme(eta, step, 1.33)
    firsts = np.unique(np.concatenate([grid - k * 1.6 for k in range(4)]))
    for e in range(eta.shape[1]):
        pos = np.where(eta[:, e] > 0, eta[:, e], 0.0)
        cum = np.concatenate([[0.0], np.cumsum(0.5 * (pos[1:] + pos[:-1]) * step)])
        axles = firsts[:, None] + 1.6 * np.arange(4)[None, :]
        axle_eta = np.interp(axles, grid, eta[:, e], left=0.0, right=0.0).sum(axis=1)
        lo = np.interp(firsts - 0.8, grid, cum, left=0.0, right=cum[-1])
        hi = np.interp(firsts + 3 * 1.6 + 0.8, grid, cum, left=0.0, right=cum[-1])
        total = 250e3 * axle_eta + 80e3 * (cum[-1] - (hi - lo))
        assert got[e] == 1.33 * max(0.0, float(total.max())), e


def test_lm71_on_a_continuous_deck_loads_only_where_it_deflects():
    """On 2 x 20 m, the UDL on span 2 lifts mid-span 1: leaving it off is what acts
    unfavourably, so the value exceeds the deflection of the fully loaded deck."""
    bridge = load_bridge("config/bridges/two_span_2x20.yaml")
    basis = bridge.basis(20)
    grid = np.linspace(0, 40, 4001)
    eta = eurocode.static_influence(basis, 10.0, grid)
    assert eta[(grid > 21) & (grid < 39)].max() < 0 < eta[(grid > 1) & (grid < 19)].min()
    full = 80e3 * np.trapezoid(eta, grid)
    assert eurocode.lm71_static_deflection(basis, 10.0) > full


def test_mass_factor_keeps_static_and_scales_frequencies():
    for path in ("config/bridges/liu2009.yaml", "config/bridges/two_span_2x20.yaml",
                 "config/bridges/modes_example.yaml"):  # fmt: skip
        bridge = load_bridge(path)
        heavy = bridge.with_mass_factor(1.21)
        np.testing.assert_allclose(heavy.frequencies(3), bridge.frequencies(3) / 1.1, rtol=1e-7)
        n = min(3, int(min(10, bridge.max_modes)))
        s1 = eurocode.static_influence(bridge.basis(n), 10.0, np.array([7.0, 12.0]))
        s2 = eurocode.static_influence(heavy.basis(n), 10.0, np.array([7.0, 12.0]))
        np.testing.assert_allclose(s1, s2, rtol=1e-7)


def test_design_speeds_cover_the_range_and_refine_near_resonance():
    speeds = eurocode.design_speeds(300.0, resonances=np.array([80.0]), step=5.0)
    assert speeds[0] == 144.0 and speeds[-1] == 360.0
    assert np.diff(speeds).max() <= 5.0
    near = speeds[(speeds >= 0.95 * 288) & (speeds <= 1.05 * 288)]
    assert np.diff(near).max() <= 1.0


def _write(tmp_path, **edits):
    data = yaml.safe_load(Path("config/test/checks/tiny.yaml").read_text())
    data["bridge"] = str(Path("config/bridges/liu2009.yaml").resolve())  # the copy moves
    data.update(edits)
    for key in [k for k, v in edits.items() if v is None]:
        del data[key]
    path = tmp_path / "check.yaml"
    path.write_text(yaml.safe_dump(data))
    return str(path)


@pytest.mark.parametrize(("edits", "message"), [
    ({"track": None}, "missing field(s) track"),
    ({"mass_factor": {"lower": 1.2, "upper": 1.0}}, "lower (1.2) is above upper (1)"),
    ({"track": "slab"}, "'track' must be one of ballasted, direct_fastening"),
    ({"trains": ["hslm-a12"]}, "known: etr500y, ave, ice2"),
    ({"line_speed_kmh": 100}, "'line_speed_kmh' must be a speed in (120, 1000]"),
    ({"vehicle_model": "e"}, "'vehicle_model' must be one of a, b, c, d"),
    ({"speed": 3}, "unknown field(s) speed"),
    ({"classification_factor": 1.05},
     "'classification_factor' must be one of 0.75, 0.83, 0.91, 1, 1.1, 1.21, 1.33, 1.46"),
    ({"damping": {"en1991-2": "filler_beam"}, "deck_type": "steel_composite"},
     "'deck_type' is 'steel_composite', but the damping rule is Table 6.6 for 'filler_beam'"),
    ({"deck_type": "timber"}, "'deck_type' must be one of steel_composite"),
])  # fmt: skip
def test_bad_check_files_are_one_clear_line(tmp_path, capsys, edits, message):
    path = _write(tmp_path, **edits)
    assert main(["check", path, "--out-dir", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1, err
    assert not (tmp_path / "out").exists()


def test_check_summary_rows_follow_from_the_envelopes(tmp_path):
    check = checks.load_check(_write(tmp_path))
    envelopes = {(v, t): to_dataset(checks.envelope_job(check, v, t)) for v in check.variants
                 for t in check.train_labels}  # fmt: skip
    rows = checks.summary(check, envelopes)
    clauses = [r["clause"] for r in rows]
    # first the Figure 6.9 decision, the Figure 6.10 limits and Phi's validity (INFO)
    assert clauses[:4] == [
        "EN 1991-2 6.4.4, Figure 6.9",
        "EN 1991-2 6.4.4, Figure 6.10",
        "EN 1991-2 6.4.4, Figure 6.10",
        "EN 1991-2 6.4.5, Figure 6.10",
    ]
    assert rows[0]["criterion"].startswith("dynamic analysis required: no")  # 160 km/h
    assert all(r["verdict"] == "INFO" for r in rows[:4])
    assert clauses[4:9] == [
        "EN 1990 A2.4.4.2.1(4)P",
        "EN 1990 A2.4.4.2.1(4)P (information; EN 1991-2 6.4.6.1.1: real trains)",
        "EN 1990 A2.4.4.2.1(4)P (information)",
        "EN 1991-2 6.4.6.5(3)",
        "EN 1990 A2.4.4.3.1, Table A2.9",
    ]
    real = rows[5]  # the governing real train, named beside HSLM-A's row
    assert real["train"] == "etr500y" and real["verdict"] == "INFO"
    assert clauses[9] == "EN 1990 A2.4.4.2.3(1)"  # L / 600, one span
    rest = rows[10:]
    design = [r for r in rest if r["verdict"] == "INFO" and "6.4.6.5(3)" in r["clause"]]
    assert design and all("6.4.6.5(3), eq. (6.15)" in r["clause"] for r in design)
    assert {r["unit"] for r in design} == {"N", "N m"}
    # last the permissible line speeds: deck acceleration, comfort (model c), the uplift,
    # then the one answer over every criterion
    assert [r["unit"] for r in rest[-4:]] == ["km h-1"] * 4
    assert rest[-4]["criterion"].startswith("maximum permissible line speed by the peak deck")
    assert rest[-2]["criterion"].startswith("maximum permissible line speed by the uplift")
    assert rest[-1]["criterion"].startswith("maximum permissible line speed, every criterion")
    rows = rows[4:]
    deck = rows[0]
    worst = max(float(ds.a_deck_max.sel(model="moving").max()) for ds in envelopes.values())
    assert deck["value"] == worst and deck["limit"] == 3.5
    assert deck["margin"] == pytest.approx(1 - worst / 3.5)
    assert deck["verdict"] == ("PASS" if worst <= 3.5 else "FAIL")
    ds = envelopes[(deck["variant"], deck["train"])]
    assert float(ds.a_deck_max.sel(model="moving", speed_kmh=deck["speed_kmh"]).squeeze()) == worst
    # the lower mass gives the higher frequency, the upper the same static deflection
    lo, hi = envelopes[("lower", "etr500y")], envelopes[("upper", "etr500y")]
    assert lo.attrs["f1_hz"] == pytest.approx(hi.attrs["f1_hz"] * math.sqrt(1.1 / 0.9))
    assert float(lo.u_static_full[0]) == pytest.approx(float(hi.u_static_full[0]), rel=1e-7)
    enh = rows[3]
    assert enh["verdict"] == "INFO"  # eqs. (6.15)/(6.16) give a design value, not a limit
    assert enh["limit"] == pytest.approx(
        lo.attrs["dynamic_factor"] * lo.attrs["reference_u_static_m"]
    )
    assert lo.attrs["reference_u_static_load"] == "LM71"  # a simple span: no SW/0
    comfort = rows[4]
    assert comfort["speed_kmh"] <= check.line_speed_kmh and comfort["limit"] == 1.0
    md = checks.summary_markdown(check, rows, check.base_bridge())
    assert "| criterion | clause | value | limit | margin | verdict | governing |" in md
    csv = checks.summary_csv(rows)
    assert csv.splitlines()[0].startswith("criterion,clause,value,limit,unit,margin,verdict")


def test_additional_damping_goes_to_the_moving_load_runs_only(tmp_path):
    """EN 1991-2 eq. (6.13) is an allowance for interaction in a moving-load analysis; a run
    that models the interaction (vehicle model c) gets the structural damping alone. Before,
    both runs got 1.85 % + 0.653 %."""
    from trainbridge.bridges.damping import additional_damping
    from trainbridge.envelope import Deck, newmark_sweep

    path = tmp_path / "check.yaml"
    path.write_text(yaml.safe_dump({
        "bridge": str(Path("config/bridges/short_15m.yaml").resolve()),
        "mass_factor": {"lower": 1.0, "upper": 1.0}, "track": "ballasted",
        "line_speed_kmh": 125, "trains": ["etr500y"], "vehicle_model": "c",
        "damping": {"en1991-2": "filler_beam", "additional": True}}))  # fmt: skip
    check = checks.load_check(path)
    ds = to_dataset(checks.envelope_job(check, "nominal", "etr500y"))
    structural, extra = 0.01 * (1.5 + 0.07 * 5.0), additional_damping(15.0)
    assert float(ds.mode_damping_ratio[0]) == pytest.approx(structural + extra, rel=1e-12)
    assert "eq. (6.13)" in ds.attrs["damping_moving_load"]
    assert "eq. (6.13)" not in ds.attrs["damping_vehicle_models"]
    c = ds.a_deck_max.sel(model="c", train="etr500y")
    speed = float(c.speed_kmh[np.isfinite(c.values)][0])
    deck = Deck.of(check.bridge("nominal").with_damping_ratio(structural))
    expected = newmark_sweep(deck, check.train("etr500y"), np.array([speed / 3.6]), "c")
    assert float(c.sel(speed_kmh=speed)) == pytest.approx(expected["a_deck_max"][0], rel=1e-9)


# --- the defects of issue 18, each with a test that failed before its fix


def _gain_forward_backward(sos: np.ndarray, f: float, fs: float) -> float:
    """|H(e^jw)|^2 of the second-order sections at f (Hz): the gain of the filter run
    forward and backward."""
    z = np.exp(1j * 2 * np.pi * f / fs)
    h = np.prod([(b0 + b1 / z + b2 / z**2) / (1 + a1 / z + a2 / z**2)
                 for b0, b1, b2, _, a1, a2 in sos])  # fmt: skip
    return float(abs(h) ** 2)


@pytest.mark.parametrize("bridge_file", ["config/bridges/two_span_2x20.yaml",
                                         "config/bridges/short_15m.yaml"])  # fmt: skip
def test_deck_acceleration_pass_band_is_flat_to_f_max(bridge_file):
    """EN 1990 A2.4.4.2.1(4)P considers frequencies up to f_max = max(30 Hz, 1.5 f1, f3):
    the mode at f_max passes at >= 99 % on both paths (the corner at f_max gave 0.5)."""
    from trainbridge.postprocess import butterworth_sos, lowpass

    bridge = load_bridge(bridge_file)
    f_max, dt = bridge.cutoff_frequency, 0.001
    t = np.arange(0, 4.0, dt)
    kept = lowpass(np.sin(2 * np.pi * f_max * t), dt, bridge.filter_corner)
    assert np.abs(kept[1000:3000]).max() >= 0.99 - 1e-4  # Newmark path (frequency domain)
    sos = butterworth_sos(bridge.filter_corner, 1 / dt)
    assert _gain_forward_backward(sos, f_max, 1 / dt) >= 0.99 - 1e-6  # fast path (sections)
    assert _gain_forward_backward(sos, 0.9 * f_max, 1 / dt) >= 0.99


def test_the_papers_frequency_range_keeps_its_30_hz_corner():
    """The paper's studies ('liu2009' range) keep their filter: gain 1/2 at 30 Hz."""
    bridge = load_bridge("config/bridges/liu2009.yaml")
    assert bridge.filter_corner == bridge.cutoff_frequency == 30.0


def test_a_check_uses_the_en_frequency_range_whatever_the_bridge_file_says(tmp_path):
    """The bridge file's 'liu2009' (30 Hz) is the paper's reading; a check cites EN 1990
    A2.4.4.2.1(4)P and uses max(30 Hz, 1.5 f1, f3): f3 = 9 f1 = 36.1 Hz on the paper's bridge."""
    check = checks.load_check(_write(tmp_path))
    bridge = check.base_bridge()
    assert load_bridge("config/bridges/liu2009.yaml").frequency_range == "liu2009"
    assert bridge.frequency_range == "en1991-2"
    assert bridge.cutoff_frequency == pytest.approx(9 * bridge.f1) and bridge.f1 > 4.0
    assert check.bridge("lower").frequency_range == "en1991-2"
    md = checks.summary_markdown(check, [], bridge)
    assert "frequency_range 'liu2009' is not used by a check" in md


@pytest.mark.parametrize("factor", [0.9, 1.1])
def test_rayleigh_damping_ratios_are_kept_under_a_mass_factor(factor):
    """EN 1991-2 6.4.6.3.2's mass variants change the frequencies, not the damping ratios:
    Rayleigh 1 % at f1 and f3 stays 1 % there (it went to 0.96 % at mass x 0.9)."""
    from trainbridge.bridges import damping as rules

    base = load_bridge("config/bridges/two_span_2x20.yaml")
    f = base.frequencies(3)
    rule = rules.parse({"rayleigh": {"frequencies": [float(f[0]), float(f[2])],
                                     "ratios": [0.01, 0.01]}}, "test", 20.0)  # fmt: skip
    bridge = base.with_damping(rule)
    heavier = bridge.with_mass_factor(factor)
    assert heavier.f1 == pytest.approx(bridge.f1 / math.sqrt(factor))
    np.testing.assert_allclose(heavier.basis(6).zeta, bridge.basis(6).zeta, rtol=1e-8)
    assert heavier.basis(1).zeta[0] == pytest.approx(0.01, rel=1e-8)


def test_damping_above_table_6_6_is_a_warn_row(tmp_path):
    """The paper's 2 % on a 34 m prestressed span, where Table 6.6 gives 1.0 %: WARN, as
    the accelerations may be underestimated; at the table's value no WARN."""
    above = checks.load_check(_write(tmp_path, deck_type="prestressed_concrete"))
    (note,) = [n for n in above.notes if "Table 6.6" in n]
    assert "damping 2 % is above the lower limit 1 %" in note and "unconservative" in note
    at = checks.load_check(_write(tmp_path, damping={"en1991-2": "prestressed_concrete"}))
    assert not [n for n in at.notes if "Table 6.6" in n]
    from trainbridge.eurocode.verdicts import warn_row

    assert warn_row(note)["verdict"] == "WARN"


def test_a_span_below_7_m_with_hslm_a_only_is_refused_in_one_line(tmp_path, capsys):
    """HSLM-A applies to simply supported spans from 7 m (EN 1991-2 6.4.6.1.1, Table 6.4);
    HSLM-B's N and d could not be confirmed, so a 5 m span checked with HSLM-A alone is
    refused, asking for hslm-b:N:D or a train file; with HSLM-B added, HSLM-A's rows are a
    WARN (outside its validity); HSLM-B on a 34 m span is a WARN too."""
    (tmp_path / "b.yaml").write_text(yaml.safe_dump({
        "length": 5.0, "mass_per_length": 8e3, "bending_stiffness": 2.0e9,
        "damping": {"en1991-2": "filler_beam"}}))  # fmt: skip
    path = _write(tmp_path, bridge=str(tmp_path / "b.yaml"), trains=["hslm-a1"],
                  vehicle_model=None)  # fmt: skip
    assert main(["check", path, "--out-dir", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "field 'trains'" in err and "needs HSLM-B" in err
    assert "6.4.6.1.1" in err and "hslm-b:N:D" in err and "axle-load train file" in err
    both = checks.load_check(
        _write(
            tmp_path,
            bridge=str(tmp_path / "b.yaml"),
            trains=["hslm-a1", "hslm-b:10:3.5"],
            vehicle_model=None,
        )
    )
    assert both.train_labels == ("hslm-a1", "hslm-b-n10-d3.5")
    assert any("HSLM-A applies from 7 m" in n for n in both.notes)
    long = checks.load_check(_write(tmp_path, trains=["hslm-b:10:3.5"], vehicle_model=None))
    assert any("HSLM-B applies to simply supported spans below 7 m" in n for n in long.notes)
