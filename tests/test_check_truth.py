"""A check that tells the whole truth (issue 27): SW/0 on continuous decks, both signs of
every effect and the support reactions, one answer per question, every criterion not
checked named, EN 1991-2 eq. (6.13) in moving-load runs only, National Annex values, and
the metadata of point files. Each test failed on the code before its fix (dcd18b9)."""

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

import trainbridge.eurocode as checks
from trainbridge.bridges import load_bridge
from trainbridge.cli import main
from trainbridge.errors import InputError
from trainbridge.eurocode import rules as eurocode
from trainbridge.eurocode.jobs import reference_section_forces, span_deflections
from trainbridge.io import to_dataset
from trainbridge.sections import SectionModel, default_sections

ROOT = Path(__file__).resolve().parents[1]
SHORT = ROOT / "config/bridges/short_15m.yaml"


def _write(path: Path, data: dict) -> Path:
    path.write_text(yaml.safe_dump(data))
    return path


def _two_span(tmp_path, span=15.0, damping=None) -> Path:
    damping = {"damping": damping} if damping else {"damping_ratio": 0.01}
    return _write(tmp_path / "two_span.yaml", {
        "model": "fe", "name": "two-span", "spans": [span, span], "mass_per_length": 15000.0,
        "bending_stiffness": 3.5e10, "supports": ["pinned"] * 3, **damping})  # fmt: skip


def _check(tmp_path, bridge, **edits):
    data = {"bridge": str(bridge), "mass_factor": {"lower": 0.9, "upper": 1.1},
            "track": "ballasted", "line_speed_kmh": 200, "trains": ["hslm-a1"],
            "deck_type": "prestressed_concrete"}  # fmt: skip
    data.update(edits)
    data = {k: v for k, v in data.items() if v is not None}
    path = _write(tmp_path / f"check{len(list(tmp_path.glob('check*.yaml')))}.yaml", data)
    check = checks.load_check(path)
    envelopes = {(v, t): to_dataset(checks.envelope_job(check, v, t)) for v in check.variants
                 for t in check.train_labels}  # fmt: skip
    return check, envelopes, checks.summary(check, envelopes)


# --- SW/0 (EN 1991-2 6.3.3, Table 6.1)


def _sw0_by_hand(span: float) -> float:
    """The pier's hogging moment of a two-span beam (equal spans l) under SW/0: the
    influence line (l / 4) xi (1 - xi^2) on each span, integrated in closed form over the
    two loaded lengths of 15 m, 5.3 m apart, at every start position 1 mm apart."""

    def primitive(x):  # the integral of the influence line from 0 to x (m^2 per unit load)
        x = np.clip(x, 0.0, 2 * span)
        first = np.minimum(x, span) / span
        second = np.clip(x - span, 0.0, span) / span
        f = (span / 4) * span
        return f * (first**2 / 2 - first**4 / 4) + f * (
            0.25 - (1 - second) ** 2 / 2 + (1 - second) ** 4 / 4
        )

    starts = np.arange(-35.3, 2 * span, 0.001)
    loaded = (primitive(starts + 15.0) - primitive(starts)
              + primitive(starts + 35.3) - primitive(starts + 20.3))  # fmt: skip
    return 133e3 * float(loaded.max())


def test_sw0_hogging_at_the_pier_is_the_hand_influence_line_integral(tmp_path):
    """2 x 15 m: SW/0 gives 3,352 kN m at the pier, LM71 2,913 kN m (+15 %)."""
    bridge = load_bridge(_two_span(tmp_path))
    sections = default_sections(bridge)
    pier = sections.labels.index("support 2, left")
    sw0 = reference_section_forces(bridge, sections, 1.0, "SW/0")["bending_moment_min"][pier]
    lm71 = reference_section_forces(bridge, sections, 1.0, "LM71")["bending_moment_min"][pier]
    assert -sw0 == pytest.approx(_sw0_by_hand(15.0), rel=1e-3)
    assert -sw0 == pytest.approx(3352e3, rel=1e-3) and -lm71 == pytest.approx(2913e3, rel=1e-3)
    alpha = reference_section_forces(bridge, sections, 1.21, "SW/0")["bending_moment_min"][pier]
    assert alpha == pytest.approx(1.21 * sw0)  # alpha applies to SW/0 (6.3.2(3))


def test_on_a_continuous_deck_the_reference_is_the_larger_of_lm71_and_sw0(tmp_path):
    check, envelopes, rows = _check(tmp_path, _two_span(tmp_path), line_speed_kmh=250)
    ds = envelopes[("lower", "hslm-a1")]
    pier = [r for r in rows if r.get("effect") == "bending_moment_min"
            and r["criterion"].split(", ")[2].startswith("support 2")]  # fmt: skip
    assert len(pier) == 2  # both sides of the pier
    phi = ds.attrs["dynamic_factor"]
    for r in pier:
        assert "x alpha x SW/0" in r["criterion"]
        assert r["limit"] == pytest.approx(phi * -float(ds.sw0_bending_moment_min[r["section"]]))
        assert r["limit"] == pytest.approx(phi * 3352e3, rel=1e-3)  # 13 % above Phi x LM71
    # the deflection of each span: the larger of the two, named
    deflection = [r for r in rows if r["clause"] == "EN 1990 A2.4.4.2.3(1)"]
    got = span_deflections(check.base_bridge(), 1.0)
    assert [r["value"] for r in deflection] == pytest.approx([phi * d for d, _, _ in got])
    assert all(f"x alpha x {load}" in r["criterion"] for r, (_, _, load) in
               zip(deflection, got, strict=True))  # fmt: skip


def test_a_simple_span_keeps_lm71_alone(tmp_path):
    _, envelopes, rows = _check(tmp_path, SHORT)
    ds = next(iter(envelopes.values()))
    assert not [v for v in ds.data_vars if v.startswith("sw0_")]
    assert ds.attrs["reference_u_static_load"] == "LM71"
    design = [r for r in rows if r["criterion"].startswith("design ")]
    assert design and all("x alpha x LM71" in r["criterion"] for r in design)
    assert eurocode.sw0_extreme(np.zeros((11, 1)), 1.0)[0] == 0.0


# --- both signs and the support reactions


def test_a_resonating_simple_span_gets_a_hogging_row_at_mid_span(tmp_path):
    """20 m, 15 t/m, f1 = 6 Hz: HSLM-A3's second resonance on the lower mass, f1 D / 2 =
    6 sqrt(1 / 0.9) x 20 / 2 m/s = 228 km/h, makes the mid-span hog as the deck rebounds;
    LM71 makes no hogging there. The row was missing (a design value was reported only for
    an effect LM71 makes)."""
    ei = (6.0 * 2 * 20.0**2 / math.pi) ** 2 * 15000.0
    bridge = _write(tmp_path / "span20.yaml", {"name": "span20", "length": 20.0,
                                               "mass_per_length": 15000.0,
                                               "bending_stiffness": ei,
                                               "damping_ratio": 0.01})  # fmt: skip
    _, envelopes, rows = _check(tmp_path, bridge, trains=["hslm-a3"])
    hog = [r for r in rows if r["criterion"].startswith("reversed effect: bending moment, "
                                                        "hogging, mid-span 1")]  # fmt: skip
    # the deck's own weight, 0.9 x 15 t/m x g x L^2 / 8, keeps the total sagging: INFO
    assert len(hog) == 1 and hog[0]["verdict"] == "INFO"
    dead = 0.9 * 15000 * 9.81 * 20.0**2 / 8
    assert f"({(dead - hog[0]['value']) / 1e3:.0f} kN m short of reversing)" in hog[0][
        "criterion"]  # fmt: skip
    assert hog[0]["train"] == "hslm-a3" and hog[0]["variant"] == "lower"
    assert hog[0]["speed_kmh"] == pytest.approx(228.0, abs=4.0)
    ds = envelopes[("lower", "hslm-a3")]
    mid = hog[0]["section"]
    dynamic = -float(ds.bending_moment_min.sel(model="moving").isel(section=mid).min())
    assert hog[0]["value"] == pytest.approx(dynamic)  # the train's static hogging there is 0
    sag = float(ds.lm71_bending_moment_max[mid]) * ds.attrs["dynamic_factor"]
    assert hog[0]["value"] > 0.3 * sag


def test_shear_forces_keep_their_sign(tmp_path):
    """Support 1's shear is the left reaction: positive under the train's weight, negative
    only where the deck rebounds; at mid-span both signs occur statically."""
    bridge = load_bridge(SHORT)
    sec = SectionModel.of(bridge, bridge.basis(3))
    got = sec.static_extremes(np.array([0.0]), np.array([1e5]))
    assert got["shear_force_max"][0] == pytest.approx(1e5, rel=1e-3)
    assert got["shear_force_min"][0] == 0.0
    mid = sec.sections.labels.index("mid-span 1")
    assert got["shear_force_max"][mid] == pytest.approx(0.5e5, rel=1e-3)
    assert got["shear_force_min"][mid] == pytest.approx(-0.5e5, rel=1e-3)


def test_a_load_on_one_span_lifts_the_far_support_of_a_two_span_deck(tmp_path):
    """One axle P on span 1 of two equal spans: R_C = -P xi (1 - xi^2) / 4, at most
    -P / (6 sqrt 3) = -0.0962 P at xi = 1 / sqrt 3; the internal support's reaction is P
    with the axle on it."""
    bridge = load_bridge(_two_span(tmp_path, span=20.0))
    sec = SectionModel.of(bridge, bridge.basis(4))
    p = 1e5
    got = sec.static_extremes(np.array([0.0]), np.array([p]))
    assert got["support_reaction_min"][2] == pytest.approx(-p / (6 * math.sqrt(3)), rel=2e-3)
    assert got["support_reaction_max"][1] == pytest.approx(p, rel=2e-3)
    assert got["support_reaction_max"][0] == pytest.approx(p, rel=2e-3)
    weight = sec.self_weight_reactions()  # 3/8, 10/8, 3/8 of m g l
    assert weight == pytest.approx(np.array([3, 10, 3]) / 8 * 15000 * 9.81 * 20, rel=2e-3)


def test_an_uplifting_support_fails_and_newmark_agrees(tmp_path):
    """The 15 m filler-beam span at 300 km/h: HSLM-A at resonance accelerates the deck by
    about 2.5 g, so its supports lift off: gamma_Q (1 + phi''/2) |min R_dyn| exceeds
    gamma_G,inf x the favourable own weight m g L / 2 (EN 1990 Table A2.4(A), EQU), a FAIL
    row (it was a WARN that left the headline PASS), and the fast path's min R_dyn is one
    Newmark passage's (at a quarter of the check's step: the check's exact recursion has no
    period error; Newmark at the check's step differs from it by 0.1 %)."""
    from trainbridge.envelope import Deck, newmark_sweep

    check, envelopes, rows = _check(tmp_path, SHORT, line_speed_kmh=300,
                                    trains=["hslm-a10"], deck_type=None)  # fmt: skip
    lift = [r for r in rows if r["clause"].startswith("EN 1990 6.4.1(1)a")]
    assert len(lift) == 2 and all(r["verdict"] == "FAIL" and r["criterion"].startswith(
        "UPLIFT at support") for r in lift)  # fmt: skip
    r = lift[0]
    ds = envelopes[(r["variant"], "hslm-a10")]
    weight = 0.9 * 10000.0 * 9.81 * 15.0 / 2  # the lower mass: the favourable own weight
    assert float(envelopes[("lower", "hslm-a10")].support_reaction_self_weight[0]) == (
        pytest.approx(weight, rel=1e-4))  # fmt: skip
    dyn = float(ds.support_reaction_min.sel(model="moving", speed_kmh=r["speed_kmh"])
                .isel(support=0).squeeze())  # fmt: skip
    traffic = (1 + ds.attrs["phi_pp"] / 2) * dyn
    assert r["value"] == pytest.approx(1.45 * -traffic) and r["limit"] == pytest.approx(
        0.95 * weight, rel=1e-4)  # fmt: skip
    assert f"characteristic smallest reaction {(weight + traffic) / 1e3:.1f} kN" in r["criterion"]
    assert checks.verdict_of(rows)["verdict"] == "FAIL"
    deck = Deck.of(check.bridge(r["variant"]))
    ref = newmark_sweep(deck, check.train("hslm-a10"), np.array([r["speed_kmh"] / 3.6]),
                        "moving", dt=check.dt / 4)  # fmt: skip
    assert ref["support_reaction_min"][0, 0] == pytest.approx(dyn, rel=1e-3)
    # at 2.5 g the mid-span's hogging outweighs the deck's own weight: the total reverses
    hog = next(
        r
        for r in rows
        if r["criterion"].startswith("reversed effect: bending moment, hogging, mid-span 1")
    )
    assert hog["verdict"] == "WARN" and "the total REVERSES" in hog["criterion"]


# --- one answer per question


def test_an_exempt_span_has_one_permissible_speed_in_the_check(tmp_path, capsys):
    """15 m at 200 km/h: Figure 6.9 note (6) exempts it; the dynamic analysis finds a
    lower speed (HSLM-A resonances). Before: 'dynamic analysis required: no' beside
    'maximum permissible line speed 151 km/h'."""
    path = _write(tmp_path / "c.yaml", {"bridge": str(SHORT), "track": "ballasted",
                                        "mass_factor": {"lower": 0.9, "upper": 1.1},
                                        "line_speed_kmh": 200, "trains": ["hslm"]})  # fmt: skip
    out = tmp_path / "out"
    assert main(["check", str(path), "--out-dir", str(out)]) == 0
    rows = checks.read_summary(out / "summary.csv")
    assert rows[0]["criterion"].startswith("dynamic analysis required: no")
    answer = checks.overall_row(rows)
    assert answer["value"] == 200.0 and "Figure 6.9 note (6)" in answer["criterion"]
    dynamic = [r for r in rows if r["criterion"].startswith("maximum permissible line speed "
                                                            "by the peak deck")]  # fmt: skip
    assert dynamic[0]["value"] < 200.0  # reported beside it, as information
    assert f"allows {dynamic[0]['value']:g} km/h" in answer["criterion"]
    md = (out / "summary.md").read_text()
    assert md.count("maximum permissible line speed, every criterion") == 1
    # one f_max per mass variant, the highest the time step's (before: 2 numbers unexplained)
    check = checks.load_check(path)
    own = {v: check.bridge(v).cutoff_frequency for v in check.variants}
    assert own["lower"] > own["upper"] and check.f_max == max(own.values())
    each = ", ".join(f"{v} {f:.4g} Hz" for v, f in own.items())
    assert f"each mass variant to its own ({each}), the highest setting the time step" in md
    assert f"a period of f_max = {check.f_max:.4g} Hz" in md
    assert "checked for a line speed of 200 km/h, design speeds" in md
    head = md.splitlines()[0]
    assert head.startswith("# Dynamic check 'c': **PASS**")  # L / 600 decides when exempt
    # the dynamic criteria: the deck acceleration and the two supports' uplift
    assert "Figure 6.9 requires no dynamic analysis" in head and "FAIL (1 of 3" in head
    with open(out / "permissible_speed.csv") as f:
        last = f.read().splitlines()[-1]
    assert last.startswith("every criterion,") and ",200,value," in last


def test_a_continuous_deck_at_160_kmh_is_not_exempt():
    """Figure 6.9's branch for continuous bridges was not confirmed: the safe answer."""
    required, why = eurocode.dynamic_analysis_decision(160.0, [6.0], 24.0, False)
    assert required is True and "continuous" in why
    assert math.isnan(eurocode.exempt_up_to([6.0], 24.0, False))
    assert eurocode.exempt_up_to([6.0], 20.0, True) == 200.0


def test_an_l_over_600_failure_allows_no_speed(tmp_path):
    """A soft 20 m span fails L / 600: the permissible speed is 'none (L / 600)', whatever
    the accelerations (before, it ignored the deflection)."""
    bridge = _write(tmp_path / "soft.yaml", {"name": "soft", "length": 20.0,
                                             "mass_per_length": 15000.0,
                                             "bending_stiffness": 4e9,
                                             "damping_ratio": 0.02})  # fmt: skip
    _, _, rows = _check(tmp_path, bridge, line_speed_kmh=160)
    assert any(r["verdict"] == "FAIL" and r["clause"] == "EN 1990 A2.4.4.2.3(1)" for r in rows)
    answer = checks.overall_row(rows)
    assert math.isnan(answer["value"]) and "none (L / 600)" in answer["criterion"]


# --- nothing implied that was not checked


@pytest.mark.parametrize("name", ["liu2009_34m", "short_15m", "two_span_2x20", "span_7_5m"])
def test_every_criterion_not_checked_is_named_on_the_example_checks(name):
    check = checks.load_check(ROOT / f"config/checks/{name}.yaml")
    rows = checks.verdicts.not_checked_rows(check)
    clauses = [r["clause"] for r in rows]
    for clause in (
        "EN 1990 A2.4.4.2.2",
        "EN 1990 A2.4.4.2.3(2)",
        "EN 1990 A2.4.4.2.4",
        "EN 1990 A2.4.4.3.2, Figure A2.3",
        "EN 1991-2 6.4.6.6",
        "EN 1991-2 6.5.4",
    ):
        assert clause in clauses
    comfort = "EN 1990 A2.4.4.3.1, Table A2.9" in clauses  # HSLM only: comfort not checked
    assert comfort == (not check.runs_vehicles)
    assert all(r["verdict"] == "NOT CHECKED" and "not checked (" in r["criterion"] for r in rows)


def test_the_headline_counts_are_recomputed_from_the_rows():
    rows = [
        {"criterion": "a", "verdict": "PASS", "model": "moving"},
        {"criterion": "b", "verdict": "FAIL", "model": "static"},
        {"criterion": "c", "verdict": "NOT CHECKED", "model": ""},
        {"criterion": "d", "verdict": "WARN", "model": ""},
    ]
    got = checks.verdict_of(rows)
    assert got["headline"] == ("FAIL (on 2 criteria checked, 1 failed; 1 not checked: see "
                               "below; 1 warning)")  # fmt: skip
    assert got["headline"] == checks.verdict_of(list(rows))["headline"]
    rows[1]["verdict"] = "PASS"
    assert checks.verdict_of(rows)["verdict"] == "PASS"


# --- eq. (6.13) in moving-load runs only, everywhere


def _additional(tmp_path) -> Path:
    """The 15 m span with Table 6.6's damping plus eq. (6.13)'s additional damping."""
    damping = {"en1991-2": "filler_beam", "additional": True}
    data = yaml.safe_load(SHORT.read_text())
    data.pop("damping_ratio")
    return _write(tmp_path / "add.yaml", {**data, "damping": damping})


def test_envelope_and_simulate_give_the_vehicle_models_the_structural_damping(tmp_path):
    """`trainbridge envelope --model moving,c` on a bridge file with additional: true gave
    model c the extra damping too (its peak moved by 8 %)."""
    from trainbridge.envelope import speed_envelope
    from trainbridge.simulation import simulate

    add = load_bridge(_additional(tmp_path))
    plain = add.with_damping(add.damping.structural)
    kw = dict(trains=["etr500y"], speeds_kmh=[250.0], models=["moving", "c"])
    got = speed_envelope(add, **kw)
    ref = speed_envelope(plain, **kw)
    c, moving = dict(model="c", train="etr500y"), dict(model="moving", train="etr500y")
    assert got.a_deck_max.sel(**c).item() == pytest.approx(ref.a_deck_max.sel(**c).item(),
                                                           rel=1e-12)  # fmt: skip
    assert got.a_deck_max.sel(**moving).item() < ref.a_deck_max.sel(**moving).item()
    one = simulate("c", bridge=add, speed_kmh=250.0)
    assert float(one.a_max) == pytest.approx(
        float(simulate("c", bridge=plain, speed_kmh=250.0).a_max), rel=1e-12
    )
    assert float(one.mode_damping_ratio[0]) == pytest.approx(plain.damping.values[0])
    moving = simulate("moving", bridge=add, speed_kmh=250.0)
    assert float(moving.mode_damping_ratio[0]) > plain.damping.values[0]


def test_an_interaction_map_point_runs_its_vehicles_on_the_structural_damping(tmp_path):
    from trainbridge.interaction.maps import map_point
    from trainbridge.parameters import Scenario
    from trainbridge.simulation import resolve

    add = load_bridge(_additional(tmp_path))
    plain = add.with_damping(add.damping.structural)

    case = resolve(Scenario(model="moving", alpha=1.0), None, add)
    got = map_point("c", case, [1.0])
    ref = map_point("c", resolve(Scenario(model="moving", alpha=1.0), None, plain), [1.0])
    assert got["a_max"][0] == pytest.approx(ref["a_max"][0], rel=1e-12)


def test_eq_6_13_on_a_continuous_deck_is_a_warn_row(tmp_path):
    bridge = _two_span(tmp_path, damping={"en1991-2": "prestressed_concrete",
                                          "additional": True})  # fmt: skip
    path = _write(tmp_path / "c.yaml", {"bridge": str(bridge), "track": "ballasted",
                                        "mass_factor": {"lower": 1, "upper": 1},
                                        "line_speed_kmh": 250})  # fmt: skip
    notes = checks.load_check(path).notes
    assert any("eq. (6.13) on a continuous deck" in n and "Figure 6.15" in n for n in notes)


# --- National Annex values


def test_national_annex_values_set_the_limits_and_the_speeds(tmp_path):
    annex = {
        "name": "NA test",
        "deck_acceleration_limit": {"ballasted": 3.0},
        "speed_factor": 1.1,
        "lowest_speed_kmh": 120,
    }
    check, envelopes, rows = _check(tmp_path, SHORT, national_annex=annex)
    ds = next(iter(envelopes.values()))
    speeds = ds.speed_kmh.values
    assert speeds.min() == 120.0 and speeds.max() == pytest.approx(1.1 * 200)
    deck = checks.deck_row(rows)
    assert deck["limit"] == 3.0
    assert ds.attrs["na_speed_factor"] == 1.1
    assert ds.attrs["na_deck_acceleration_limit_ballasted"] == 3.0
    said = [r["criterion"] for r in rows if r["criterion"].startswith("National Annex value")]
    assert len(said) == 3 and any("speed_factor = 1.1 instead of the EN recommended 1.2" in s
                                  for s in said)  # fmt: skip
    md = checks.summary_markdown(check, rows, check.base_bridge())
    assert "NA test: deck_acceleration_limit.ballasted = 3 (EN recommended 3.5)" in md
    plain = checks.load_check(_write(tmp_path / "plain.yaml", {
        "bridge": str(SHORT), "track": "ballasted", "mass_factor": {"lower": 1, "upper": 1},
        "line_speed_kmh": 200}))  # fmt: skip
    assert plain.national_annex.describe() == "EN recommended values"


@pytest.mark.parametrize(("annex", "message"), [
    ({"speed_factor": 0.8}, "national_annex.speed_factor' must be a number in"),
    ({"comfort_levels": {"good": 0.5}}, "must not decrease from very_good"),
    ({"deck_acceleration_limit": {"balasted": 3}}, "national_annex.deck_acceleration_limit'"),
    ({"speed": 1.2}, "national_annex"),
])  # fmt: skip
def test_a_bad_national_annex_value_is_one_line(tmp_path, capsys, annex, message):
    path = _write(
        tmp_path / "c.yaml",
        {
            "bridge": str(SHORT),
            "track": "ballasted",
            "mass_factor": {"lower": 1, "upper": 1},
            "line_speed_kmh": 200,
            "national_annex": annex,
        },
    )
    assert main(["check", str(path), "--out-dir", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1
    assert not (tmp_path / "o").exists()
    with pytest.raises(InputError):
        checks.load_check(path)


# --- metadata


def test_with_a_run_in_the_time_coordinate_starts_before_the_deck(tmp_path):
    """At 300 km/h with 50 m of run-in, u_mid is zero for the first 0.6 s: the time of the
    record is now negative there, 0 where the first axle reaches the deck."""
    from trainbridge.parameters import SimulationParameters
    from trainbridge.simulation import run, simulate

    ds = run(SimulationParameters(model="c", speed_kmh=300.0), irregularity="sine:0.001:20",
             run_in=50.0)  # fmt: skip
    t = ds.time.values  # seconds (the Dataset is not CF-decoded)
    assert t[0] == pytest.approx(-50.0 / (300 / 3.6), abs=2e-3)
    assert "negative on the run-in of 50 m" in ds.time.attrs["long_name"]
    assert np.all(ds.u_mid.values[t < -1e-3] == 0.0) and np.any(ds.u_mid.values[t > 0.1] != 0)
    assert simulate("c", speed_kmh=300.0).time.values[0] == 0.0  # no run-in: from 0


def test_pitch_dofs_are_in_rad_and_pitch_inertias_come_from_the_train_file(tmp_path):
    from trainbridge.loadmodels import pitch_inertia_source, pitch_inertias
    from trainbridge.simulation import simulate
    from trainbridge.trains import load_train

    ds = simulate("d", speed_kmh=250.0, vehicle_dofs=True)
    assert ds.vehicle_displacement.attrs["units"] == "m"
    assert ds.vehicle_rotation.attrs["units"] == "rad"
    assert all(str(n).endswith("_pitch") for n in ds.vehicle_rotation_dof.values)
    assert not any(str(n).endswith("_pitch") for n in ds.vehicle_dof.values)
    data = yaml.safe_load((ROOT / "src/trainbridge/data/etr500y.yaml").read_text())
    for vehicle in data["vehicles"].values():
        vehicle.update(car_body_pitch_inertia=2.0e6, bogie_pitch_inertia=2.5e3)
    path = _write(tmp_path / "pitch.yaml", data)
    train = load_train(str(path))
    assert pitch_inertias(train.reference) == (2.5e3, 2.0e6)
    assert pitch_inertia_source(train) == "from the train file"
    assert pitch_inertia_source(load_train("etr500y")).startswith("estimated")
    given = simulate("d", train=str(path), speed_kmh=250.0)
    assert float(given.car_body_acc_max) != float(simulate("d", speed_kmh=250.0).car_body_acc_max)


def test_a_bad_pitch_inertia_is_one_line(tmp_path, capsys):
    data = yaml.safe_load((ROOT / "src/trainbridge/data/etr500y.yaml").read_text())
    next(iter(data["vehicles"].values()))["car_body_pitch_inertia"] = -1
    path = _write(tmp_path / "bad.yaml", data)
    assert main(["info", "--train", str(path)]) == 2
    err = capsys.readouterr().err
    assert "car_body_pitch_inertia" in err and err.count("\n") == 1


def test_an_envelope_file_holds_the_support_reactions_with_units(tmp_path):
    _, envelopes, _ = _check(tmp_path, SHORT)
    ds = next(iter(envelopes.values()))
    for name in (
        "support_reaction_max",
        "support_reaction_min",
        "support_reaction_self_weight",
        "shear_force_min",
        "lm71_shear_force_min",
    ):
        assert ds[name].attrs["units"] == "N", name
    assert list(ds.support_x.values) == [0.0, 15.0]


def test_the_interaction_row_names_the_trains_it_holds(tmp_path):
    """Before: 'peak deck acceleration with interaction (vehicle model c)' 1.29 m/s² below
    the FAIL row's 4.98 read as "with interaction it passes"; it holds the ETR500Y alone
    (HSLM has no vehicles). Now the row names its trains and their moving-load peak."""
    check, envelopes, rows = _check(tmp_path, SHORT, trains=["hslm-a1", "etr500y"],
                                    vehicle_model="c", line_speed_kmh=160,
                                    max_speed_kmh=200)  # fmt: skip
    (row,) = [r for r in rows if r["criterion"].startswith("peak deck acceleration with")]
    assert row["train"] == "etr500y" and "of etr500y only" in row["criterion"]
    design = checks.verdicts.at_design_speeds(check, envelopes)  # as the rows read them
    moving = max(float(design[(v, "etr500y")]["a_deck_max"].sel(model="moving").max())
                 for v in check.variants)  # fmt: skip
    assert f"{moving:.3g} m/s² as moving loads" in row["criterion"]


def test_a_lower_bound_speed_reads_as_one_in_the_tables():
    """Before: '>= 300 km/h' in the criterion, '300.000 km/h' and a margin '16.7 %' as if
    exact in the value cells."""
    from trainbridge.eurocode.report import display_value

    text = "maximum permissible line speed by x: >= 300 km/h (the top of the scan)"
    assert display_value(300.0, "km h-1", text) == ">= 300 km/h"
    assert display_value(194.0, "km h-1", "... : 194 km/h (set by ...)") == "194 km/h"
    assert display_value(4.9774, "m s-2") == "4.977 m/s²"
    assert display_value(math.nan, "N") == "—"
