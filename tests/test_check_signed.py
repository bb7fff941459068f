"""Nothing signed that lifts off or was only estimated (issue 35): the design support
reactions of EN 1991-2 6.4.6.5(3) with the uplift as a static equilibrium (EN 1990 EQU), a
first pass calibrated beyond the example line, exemptions that say what was computed,
reversal reserves with the least favourable own weight, the scope stated (real trains,
tracks, fatigue), one reading per speed cell, and inputs no bridge can have refused. Each
test failed on a48596b."""

import math
import re
from pathlib import Path

import numpy as np
import pytest
import yaml

import trainbridge.eurocode as checks
from trainbridge.cli import main
from trainbridge.errors import InputError
from trainbridge.eurocode import firstpass
from trainbridge.eurocode import rules as eurocode
from trainbridge.eurocode.line import check_of, read_line, run_bridge
from trainbridge.io import to_dataset

ROOT = Path(__file__).resolve().parents[1]
SHORT = ROOT / "config/bridges/short_15m.yaml"


def _write(path: Path, data: dict) -> Path:
    path.write_text(yaml.safe_dump(data))
    return path


def _deck(tmp_path: Path, spans, mass=10000.0, ei=4.0e10) -> Path:
    return _write(tmp_path / "deck.yaml", {
        "model": "fe", "name": "deck", "spans": list(spans), "mass_per_length": mass,
        "bending_stiffness": ei, "supports": ["pinned"] * (len(spans) + 1),
        "damping_ratio": 0.01})  # fmt: skip


def _check(tmp_path: Path, bridge: Path, **edits):
    data = {"bridge": str(bridge), "mass_factor": {"lower": 0.9, "upper": 1.1},
            "track": "ballasted", "line_speed_kmh": 250, "trains": ["hslm-a1"],
            "damping": {"en1991-2": "prestressed_concrete"}, **edits}  # fmt: skip
    path = _write(tmp_path / f"check{len(list(tmp_path.glob('check*.yaml')))}.yaml",
                  {k: v for k, v in data.items() if v is not None})  # fmt: skip
    check = checks.load_check(path)
    envelopes = {(v, t): to_dataset(checks.envelope_job(check, v, t)) for v in check.variants
                 for t in check.train_labels}  # fmt: skip
    return check, envelopes, checks.summary(check, envelopes)


# --- design reactions: hand influence lines of a continuous beam (three-moment equation)


def _support_moments(spans, rhs) -> np.ndarray:
    """The interior support moments (sagging positive) of a continuous beam of equal EI
    from Clapeyron's three-moment equations L_l M_l + 2 (L_l + L_r) M_i + L_r M_r = rhs_i."""
    n = len(spans) - 1
    a = np.zeros((n, n))
    for i in range(n):
        a[i, i] = 2 * (spans[i] + spans[i + 1])
        if i > 0:
            a[i, i - 1] = spans[i]
        if i < n - 1:
            a[i, i + 1] = spans[i + 1]
    return np.linalg.solve(a, rhs)


def _end_reaction_line(spans, s: np.ndarray) -> np.ndarray:
    """R_1 for a unit load at each s (hand: the three-moment equation, then span 1's
    equilibrium R_1 = b / L_1 + M_1 / L_1 for a load in span 1, M_1 / L_1 otherwise)."""
    ends = np.concatenate([[0.0], np.cumsum(spans)])
    out = np.zeros(s.size)
    for k, x in enumerate(s):
        j = min(int(np.searchsorted(ends, x, side="right")) - 1, len(spans) - 1)
        a_, length = x - ends[j], spans[j]
        b_ = length - a_
        rhs = np.zeros(len(spans) - 1)
        if j >= 1:  # the support at the span's left end (interior support j)
            rhs[j - 1] -= a_ * b_ * (length + b_) / length
        if j <= len(spans) - 2:  # at its right end (interior support j + 1)
            rhs[j] -= a_ * b_ * (length + a_) / length
        m1 = _support_moments(spans, rhs)[0]
        out[k] = (b_ / length if j == 0 else 0.0) + m1 / spans[0]
    return out


def _end_reaction_of_uniform_load(spans, w: float) -> float:
    """R_1 under a uniform load w (N/m) over the whole deck (three-moment equation)."""
    rhs = np.array([-w * (spans[i] ** 3 + spans[i + 1] ** 3) / 4 for i in range(len(spans) - 1)])
    return w * spans[0] / 2 + _support_moments(spans, rhs)[0] / spans[0]


def _lm71_most_negative(eta: np.ndarray, step: float, alpha: float) -> float:
    """LM71 x alpha placed by hand for the most negative value of an influence line on a
    grid of `step` m: four 250 kN axles 1.6 m apart at every grid position, 80 kN/m on every
    negative part outside 0.8 m of the outer axles."""
    grid = np.arange(eta.size) * step
    negative = np.minimum(eta, 0.0)
    best = 0.0
    for start in np.arange(-4.8, grid[-1] + step / 2, 0.05):
        axles = start + 1.6 * np.arange(4)
        total = 250e3 * np.interp(axles, grid, eta, left=0.0, right=0.0).sum()
        outside = (grid < start - 0.8) | (grid > start + 4.8 + 0.8)
        total += 80e3 * np.trapezoid(np.where(outside, negative, 0.0), grid)
        best = min(best, total)
    return alpha * best


def test_a_deck_that_lifts_off_its_end_bearing_fails(tmp_path):
    """15 + 30 + 15 m, 10 t/m, EI 4e10 N m2, alpha 1.33, 250 km/h: LM71 on the middle span
    pulls the end support by 529.7 kN (the hand influence line agrees); Phi2 x that beats
    the favourable own weight 289.7 kN, and by EN 1990's EQU (0.95 G against 1.45 Q) the
    bearing must hold tension. Before: +68.8 kN and PASS, 0 warnings."""
    spans = (15.0, 30.0, 15.0)
    _, envelopes, rows = _check(tmp_path, _deck(tmp_path, spans), classification_factor=1.33)
    ds = envelopes[("lower", "hslm-a1")]
    s = np.arange(0.0, 60.0 + 1e-9, 0.01)
    hand = _lm71_most_negative(_end_reaction_line(spans, s), 0.01, 1.33)
    assert float(ds.lm71_support_reaction_min[0]) == pytest.approx(hand, rel=1e-3)
    assert hand == pytest.approx(-529.7e3, abs=0.5e3)  # the hand value
    weight = _end_reaction_of_uniform_load(spans, 0.9 * 10000.0 * 9.81)
    assert weight == pytest.approx(289.7e3, abs=0.1e3)
    (uplift,) = [r for r in rows if r["criterion"].startswith("UPLIFT at support 1 ")]
    phi = ds.attrs["dynamic_factor"]
    assert uplift["verdict"] == "FAIL" and "governs: Phi2 x alpha x LM71" in uplift["criterion"]
    assert uplift["value"] == pytest.approx(1.45 * phi * -hand, rel=1e-3)
    assert uplift["limit"] == pytest.approx(0.95 * weight, rel=1e-3)
    assert f"characteristic smallest reaction {(weight + phi * hand) / 1e3:.0f}" in (
        uplift["criterion"].replace(".", " ").replace("  ", " "))  # fmt: skip
    outcome = checks.verdict_of(rows)
    assert outcome["verdict"] == "FAIL" and outcome["failed"] >= 2  # both end supports
    answer = checks.overall_row(rows)  # no speed makes the static uplift go away
    assert math.isnan(answer["value"]) and "uplift (EQU)" in answer["criterion"]


def test_an_anchored_support_is_info_with_its_tension(tmp_path):
    spans = (15.0, 30.0, 15.0)
    _, _, rows = _check(tmp_path, _deck(tmp_path, spans), classification_factor=1.33,
                        anchored_supports=[1, 4])  # fmt: skip
    ends = [r for r in rows if r["criterion"].startswith("uplift at support")]
    assert len(ends) == 2 and all(r["verdict"] == "INFO" and "anchorage must hold" in r[
        "criterion"] and math.isnan(r["margin"]) for r in ends)  # fmt: skip
    assert checks.verdict_of(rows)["verdict"] == "PASS"
    with pytest.raises(InputError, match=r"field 'anchored_supports' must list support numbers "
                                         r"from 1 to 4"):  # fmt: skip
        _check(tmp_path, _deck(tmp_path, spans), anchored_supports=[5])


def test_the_pier_reaction_takes_sw0_and_the_upper_own_weight(tmp_path):
    """18 + 24 + 18 m, alpha 1.33: Phi2 x alpha x SW/0 = 3,752 kN at a pier (the issue's
    value), with the upper mass's own weight; the row names SW/0 as governing. Before: no
    largest reaction at all."""
    spans = (18.0, 24.0, 18.0)
    _, envelopes, rows = _check(tmp_path, _deck(tmp_path, spans), classification_factor=1.33)
    pier = next(r for r in rows if r["criterion"].startswith("largest design reaction, "
                                                             "support 2"))  # fmt: skip
    ds = envelopes[("upper", "hslm-a1")]
    phi = ds.attrs["dynamic_factor"]
    sw0 = phi * float(ds.sw0_support_reaction_max[1])
    assert sw0 == pytest.approx(3752e3, rel=2e-3)
    assert "governs: Phi2 x alpha x SW/0" in pier["criterion"]
    own = float(ds.support_reaction_self_weight[1])
    assert pier["value"] == pytest.approx(own + sw0) and "upper mass" in pier["criterion"]


def test_a_given_favourable_own_weight_sets_the_uplift_and_the_reversal(tmp_path):
    """own_weight.favourable (the deck without its removable ballast) replaces the lower
    mass's m g in the uplift and the reversed effects, and the rows say which was used."""
    spans = (15.0, 30.0, 15.0)
    _, _, rows = _check(tmp_path, _deck(tmp_path, spans), classification_factor=1.33,
                        own_weight={"favourable": 60e3})  # fmt: skip
    uplift = next(r for r in rows if r["criterion"].startswith("UPLIFT at support 1 "))
    assert uplift["limit"] == pytest.approx(0.95 * _end_reaction_of_uniform_load(spans, 60e3),
                                            rel=1e-3)  # fmt: skip
    assert "own_weight.favourable, 60 kN/m" in uplift["criterion"]
    with pytest.raises(InputError, match=r"field 'own_weight': favourable .* is above "
                                         "unfavourable"):  # fmt: skip
        _check(
            tmp_path, _deck(tmp_path, spans), own_weight={"favourable": 9e4, "unfavourable": 8e4}
        )


def test_the_equ_factors_are_the_national_annexs(tmp_path):
    _, _, rows = _check(tmp_path, SHORT, line_speed_kmh=300, trains=["hslm-a10"],
                        national_annex={"equ_gamma_g_inf": 0.9, "equ_gamma_q": 1.0},
                        damping=None)  # fmt: skip
    lift = next(r for r in rows if r["clause"].startswith("EN 1990 6.4.1(1)a"))
    g = 0.9 * 10000.0 * 9.81 * 15.0 / 2
    assert lift["limit"] == pytest.approx(0.9 * g, rel=1e-4)
    assert any("equ_gamma_q = 1 instead of the EN recommended 1.45" in r["criterion"]
               for r in rows)  # fmt: skip


def test_lm71_loads_an_axle_at_the_deck_end():
    """A simple span's LM71 x 1 support reactions are symmetric and equal the hand value
    with the first axle on the support: 250 kN x (4 - (0 + 1.6 + 3.2 + 4.8) / L) + 80 kN/m
    x (L - 5.6)^2 / (2 L) = 1075.63 kN at L = 15 m. Before, the grid of the first axle
    drifted to -1e-13 m, off the deck, and support 1 read 1074.46 kN."""
    from trainbridge.bridges import load_bridge
    from trainbridge.eurocode.jobs import reference_reactions

    length = 15.0
    hand = 250e3 * sum((length - x) / length for x in (0, 1.6, 3.2, 4.8)) + 80e3 * (
        length - 5.6) ** 2 / (2 * length)  # fmt: skip
    bridge = load_bridge(SHORT)
    got = reference_reactions(bridge, 1.0)["support_reaction_max"]
    assert got == pytest.approx([hand, hand], rel=1e-9)
    # the shear just inside each support: the same supremum (before: 1 cm off, 0.1 % low)
    from trainbridge.eurocode.jobs import reference_section_forces
    from trainbridge.sections import default_sections

    shear = reference_section_forces(bridge, default_sections(bridge), 1.0)
    assert shear["shear_force_max"][0] == pytest.approx(hand, rel=1e-9)
    assert shear["shear_force_min"][-1] == pytest.approx(-hand, rel=1e-9)
    assert shear["shear_force_max"][1] == pytest.approx(-shear["shear_force_min"][1], rel=1e-9)


def test_a_small_reference_is_named_not_called_none(tmp_path):
    """12 + 30 + 12 m: LM71 sags the first pier a little (below 5 % of the deck's largest
    moment, so no design row); the reversed-effect row says what Phi x alpha x LM71 gives
    there and takes the larger of it and the dynamic value (before: 'LM71 ... make none
    there')."""
    bridge = _deck(tmp_path, (12.0, 30.0, 12.0), mass=9000.0, ei=3.0e10)
    _, envelopes, rows = _check(tmp_path, bridge, classification_factor=1.33)
    sag = [r for r in rows if r["criterion"].startswith("reversed effect: bending moment, "
                                                        "sagging, support 2")]  # fmt: skip
    assert sag
    ds = envelopes[("lower", "hslm-a1")]
    for r in sag:
        reference = ds.attrs["dynamic_factor"] * float(ds.lm71_bending_moment_max[r["section"]])
        assert reference > 0 and f"gives only {reference / 1e3:.0f} kN m there" in r["criterion"]
        assert r["value"] >= reference * (1 - 1e-12)


# --- reversal reserves


def test_a_reversal_reserve_uses_the_favourable_own_weight(tmp_path):
    """The reserve against reversal is the lower mass's own weight less the reversed
    effect, whichever variant reversed most (before: that variant's own weight, 56 % more
    reserve on the 15 m span)."""
    _, envelopes, rows = _check(tmp_path, SHORT, line_speed_kmh=250, trains=["hslm"],
                                damping=None)  # fmt: skip
    hog = next(r for r in rows if r["criterion"].startswith(
        "reversed effect: bending moment, hogging, mid-span 1"))  # fmt: skip
    lower = float(envelopes[("lower", "hslm-a1")].bending_moment_self_weight[hog["section"]])
    assert lower == pytest.approx(0.9 * 10000 * 9.81 * 15.0**2 / 8, rel=1e-4)
    reserve = (lower - hog["value"]) / 1e3
    if hog["verdict"] == "INFO":
        assert f"({reserve:.0f} kN m short of reversing)" in hog["criterion"]
    else:
        # which number is which: the value against the own weight, and what to design for
        assert (f"REVERSES: the value (the traffic's effect) exceeds the own weight's "
                f"{lower / 1e3:.0f} kN m by {-reserve:.0f} kN m, both unfactored; design the "
                "section for the reversed sign with the value") in hog["criterion"]  # fmt: skip
    assert "favourable own weight (m g of the lower mass, 0.9 x" in hog["criterion"]


# --- the first pass, calibrated


def _line(tmp_path: Path, rows: str, **settings) -> Path:
    text = {"trains": "[hslm, real]", "line_speed_kmh": 160, "target_speed_kmh": 210,
            "mass_factor": "{lower: 0.9, upper: 1.1}", **settings}  # fmt: skip
    (tmp_path / "l.yaml").write_text("".join(f"{k}: {v}\n" for k, v in text.items()))
    (tmp_path / "l.csv").write_text("id,chainage_km,spans_m,support,mass_per_length_kg_m,"
                                    "f1_hz,damping,track\n" + rows)  # fmt: skip
    return tmp_path / "l.yaml"


def test_der_no_longer_passes_a_16_m_span_that_fails(tmp_path):
    """16 m, 7.1 t/m, f1 10.5 Hz, reinforced concrete, 210 km/h: DER estimates 2.41 m/s2
    (a 'clear pass' at the old margin 0.3); the time integration fails it: HSLM-A2 (lower
    mass) at 151.5 km/h, 3.531 m/s2 against the 3.5 m/s2 limit. DER's calibration asks for
    a pass margin above the useful one: it decides clear fails only, and the time
    integration decides this bridge. (The 1 km/h grid alone read 3.463 at 151 km/h, a
    PASS on the unsafe side: the resonance lobe peaks between 151 and 152 km/h, 3.532 at
    151.44 km/h at a 16th of the step; the search between the grid's speeds finds it.
    Newmark's recursion at the check's 1 ms, 10 steps per period of f_max = 99.6 Hz, had
    read 3.58 on the grid, its period error.)"""
    line = read_line(_line(tmp_path, "S16,1,16,simply_supported,7100,10.5,reinforced_concrete,"
                           "ballasted\n", method="der"), quiet=True)  # fmt: skip
    margins = line.settings["first_pass_margin"]
    assert margins["pass"] is None and margins["fail"] == firstpass.calibrated_margins("der")[
        "fail"]  # fmt: skip
    check = check_of(line, line.rows[0])
    estimate = firstpass.classify(check, firstpass.estimate_envelopes(check, "der"), margins)
    assert estimate["value"] == pytest.approx(2.41, abs=0.01)
    assert estimate["outcome"] == "near the limit"
    rows = run_bridge(check, tmp_path / "out", method="der", margin=margins)
    deck = checks.deck_row(rows)
    assert deck["verdict"] == "FAIL" and deck["value"] == pytest.approx(3.531, abs=0.003)
    assert deck["train"] == "hslm-a2" and 151.0 < deck["speed_kmh"] < 152.0
    near = next(r for r in rows if r["criterion"].startswith("first pass by DER"))
    assert "decides clear fails only" in near["criterion"]
    assert "worst bridge-level ratio estimate / time integration" in near["criterion"]


def test_the_calibrated_margins_and_a_lower_given_one(tmp_path):
    lir = firstpass.calibrated_margins("lir")
    low, high = firstpass.CALIBRATION["lir"]
    # the margin covers the worst ratio with the reserve, rounded up to 0.05
    assert 1.0 - lir["pass"] <= low - firstpass.RESERVE + 1e-12
    assert 1.0 + lir["fail"] >= high + firstpass.RESERVE - 1e-12
    assert lir["pass"] <= firstpass.USEFUL_PASS
    given = firstpass.margin_of(0.1, "line", "lir")
    assert given["pass"] == 0.1 and given["given"]
    assert "below the calibrated" in firstpass.margin_rows("lir", given)[0]["criterion"]
    assert firstpass.margin_rows("lir", lir) == []
    # a first-pass verdict row states the margin and its calibration
    line = read_line(_line(tmp_path, "C1,1,25,simply_supported,60000,4.6,1.5,ballasted\n",
                           method="lir", trains="[hslm-a1]"), quiet=True)  # fmt: skip
    rows = run_bridge(check_of(line, line.rows[0]), tmp_path / "o", method="lir",
                      margin=line.settings["first_pass_margin"])  # fmt: skip
    deck = checks.deck_row(rows)
    assert deck["model"] == "lir" and deck["verdict"] == "PASS"
    assert f"clear pass at most {100 * (1 - lir['pass']):g} % of the limit" in deck["criterion"]
    assert "240 generated simply supported spans" in deck["criterion"]


# --- exemptions that say what was computed


def _span15(tmp_path: Path) -> Path:
    ei = (7.0 * 2 * 15.0**2 / math.pi) ** 2 * 11000.0  # f1 = 7 Hz at 11 t/m
    return _write(tmp_path / "s15.yaml", {"name": "s15", "length": 15.0,
                                          "mass_per_length": 11000.0, "bending_stiffness": ei,
                                          "damping_ratio": 0.01})  # fmt: skip


def test_an_exempt_span_warns_what_its_analysis_found(tmp_path):
    """15 m, 11 t/m, 7 Hz, 200 km/h: Figure 6.9 note (6) exempts it (PASS), but the
    analysis finds the deck acceleration far above the limit inside the design speeds: a
    WARN row with the value, the ratio, the train and the speed, counted in the headline.
    A National Annex that withdraws the note makes the analysis decide (FAIL)."""
    _, _, rows = _check(tmp_path, _span15(tmp_path), line_speed_kmh=200, trains=["hslm"],
                        damping=None)  # fmt: skip
    deck = checks.deck_row(rows)
    assert deck["verdict"] == "FAIL" and deck["value"] > 2 * 3.5
    warns = [r for r in rows if r["criterion"].startswith("exempt, yet the dynamic analysis "
                                                          "fails: ")]  # fmt: skip
    (warn,) = [r for r in warns if r["clause"].endswith("EN 1990 A2.4.4.2.1(4)P")]
    assert warn["verdict"] == "WARN" and warn["value"] == deck["value"]
    said = f"{deck['value'] / 3.5:.2f} x the limit within the design speeds ({deck['train']}, "
    assert said + f"{deck['speed_kmh']:g} km/h" in warn["criterion"]
    assert deck["speed_kmh"] <= 240.0  # inside the design speeds
    outcome = checks.verdict_of(rows)
    assert outcome["verdict"] == "PASS" and outcome["warnings"] >= 1
    assert f"{outcome['warnings']} warning" in outcome["headline"]
    assert outcome["warnings"] >= len(warns)
    _, _, rows = _check(tmp_path, _span15(tmp_path), line_speed_kmh=200, trains=["hslm"],
                        damping=None, national_annex={"figure_6_9_exemption": False})  # fmt: skip
    assert rows[0]["criterion"].startswith("dynamic analysis required: yes")
    assert "figure_6_9_exemption: false" in rows[0]["criterion"]
    assert checks.verdict_of(rows)["verdict"] == "FAIL"
    assert not [r for r in rows if r["criterion"].startswith("exempt, yet")]
    answer = checks.overall_row(rows)  # the dynamic analysis's speed, not note (6)'s 200
    assert answer["value"] < 200.0 and "Figure 6.9 note (6)" not in answer["criterion"]
    assert math.isnan(eurocode.exempt_up_to([7.0], 15.0, True, exemption=False))


def test_a_permissible_speed_by_exemption_warns_what_the_analysis_found(tmp_path):
    """The same 15 m span checked at 250 km/h (a dynamic analysis required): its
    permissible speed is note (6)'s 200 km/h, while its own analysis allows 131 km/h.
    Before: only an INFO row said so ('for information'), and nothing among the warnings;
    a line of 200 bridges had 83 such speeds. Now a WARN row per dynamic criterion that
    allows less, with the largest value within 1.2 x 200 km/h, from the envelopes."""
    check, envelopes, rows = _check(tmp_path, _span15(tmp_path), trains=["hslm"],
                                    damping=None)  # fmt: skip
    answer = checks.overall_row(rows)
    assert answer["value"] == 200.0 and "Figure 6.9 note (6)" in answer["criterion"]
    assert checks.decision_rows(check)[0]["criterion"].startswith("dynamic analysis required: yes")
    warns = [r for r in rows if r["criterion"].startswith("permissible speed by exemption only")]
    assert {r["verdict"] for r in warns} == {"WARN"} and len(warns) == 2  # a and the uplift
    deck = next(r for r in warns if r["clause"].endswith("EN 1990 A2.4.4.2.1(4)P"))
    # its value: the largest deck acceleration up to 240 km/h, recomputed from the envelopes
    best = max(
        (float(ds.a_deck_max.sel(model="moving", train=t, speed_kmh=v)), t, var, float(v))
        for (var, t), ds in envelopes.items()
        for v in ds.speed_kmh.values
        if v <= 240.0 + 1e-9
    )
    assert (deck["value"], deck["train"], deck["variant"], deck["speed_kmh"]) == best
    assert deck["value"] > deck["limit"] == 3.5 and deck["margin"] < 0
    assert f"{best[0] / 3.5:.2f} x the limit" in deck["criterion"]
    assert "up to 1.2 x 200 = 240 km/h" in deck["criterion"]
    dynamic = next(r for r in rows if r["criterion"].startswith(
        "maximum permissible line speed by the peak deck"))  # fmt: skip
    assert dynamic["value"] < 200.0
    assert f"this criterion alone allows {dynamic['value']:g} km/h" in deck["criterion"]
    uplift = next(r for r in warns if "uplift" in r["criterion"])
    by = next(r for r in rows if r["criterion"].startswith(
        "maximum permissible line speed by the uplift"))  # fmt: skip
    assert by["value"] < 200.0 and f"allows {by['value']:g} km/h" in uplift["criterion"]
    assert checks.verdict_of(rows)["warnings"] == sum(r["verdict"] == "WARN" for r in rows)
    # at 200 km/h the exemption's own rows say it (the same design speeds): not twice
    _, _, rows = _check(tmp_path, _span15(tmp_path), line_speed_kmh=200, trains=["hslm"],
                        damping=None)  # fmt: skip
    assert [r for r in rows if r["criterion"].startswith("exempt, yet")]
    assert not [r for r in rows if r["criterion"].startswith("permissible speed by exemption")]
    # at 160 km/h the exemption's rows read 144-192 km/h and the scan stops there: one row
    # says that 200 km/h's design speeds were scanned in part (not the same numbers again)
    _, _, rows = _check(tmp_path, _span15(tmp_path), line_speed_kmh=160, trains=["hslm-a7"],
                        damping=None)  # fmt: skip
    assert [r for r in rows if r["criterion"].startswith("exempt, yet")]
    (part,) = [r for r in rows if r["criterion"].startswith("permissible speed by exemption")]
    assert part["criterion"].startswith("permissible speed by exemption only, its design "
                                        "speeds scanned in part: those of 200 km/h reach "
                                        "1.2 x 200 = 240 km/h, the scan stops at 192 "
                                        "km/h")  # fmt: skip
    assert "give the check file max_speed_kmh: 240" in part["criterion"]
    assert part["verdict"] == "WARN" and math.isnan(part["value"])
    # scanned beyond the exemption's rows but short of 240 km/h: 'at least', and where
    _, _, rows = _check(tmp_path, _span15(tmp_path), line_speed_kmh=160, trains=["hslm-a7"],
                        damping=None, max_speed_kmh=220)  # fmt: skip
    (deck,) = [r for r in rows if r["criterion"].startswith("permissible speed by exemption "
                                                            "only: peak deck")]  # fmt: skip
    assert "peak deck acceleration at least " in deck["criterion"]
    assert "up to the scan's top, 220 km/h (those up to 1.2 x 200 = 240 km/h were not " \
        "scanned" in deck["criterion"] and deck["speed_kmh"] <= 220.0  # fmt: skip
    # the permissible speed's row names no train where note (6) sets it
    answer = checks.overall_row(rows)
    assert (answer["train"], answer["variant"]) == ("", "")
    # a first pass's estimate is read against a share of the limit: the row says which
    line = read_line(_line(tmp_path, "C1,1,15,simply_supported,11000,7,1,ballasted\n",
                           method="lir", trains="[hslm-a7]", line_speed_kmh=200,
                           target_speed_kmh=250), quiet=True)  # fmt: skip
    rows = run_bridge(check_of(line, line.rows[0]), tmp_path / "lir", method="lir",
                      margin=line.settings["first_pass_margin"])  # fmt: skip
    (lir,) = [r for r in rows if r["criterion"].startswith("permissible speed by exemption")]
    share = 1.0 - firstpass.calibrated_margins("lir")["pass"]
    assert lir["limit"] == pytest.approx(share * 3.5) and lir["value"] > lir["limit"]
    said = (f"{lir['value'] / lir['limit']:.2f} x the {lir['limit']:.3g} m/s² it is read "
            f"against (LIR first pass, against {share:g} x the limit;")  # fmt: skip
    assert said in lir["criterion"]
    # a heavy deck (40 t/m, 7 Hz, 2 %) that its analysis passes: the analysis sets the speed
    ei = (7.0 * 2 * 15.0**2 / math.pi) ** 2 * 40000.0
    heavy = _write(tmp_path / "heavy.yaml", {"name": "heavy", "length": 15.0,
                                             "mass_per_length": 40000.0, "bending_stiffness": ei,
                                             "damping_ratio": 0.02})  # fmt: skip
    _, _, rows = _check(tmp_path, heavy, trains=["hslm-a1"], damping=None)
    assert checks.overall_row(rows)["value"] >= 250.0
    assert not [r for r in rows if r["criterion"].startswith("permissible speed by exemption")]


# --- scope stated


def test_hslm_alone_names_the_real_trains_it_does_not_cover(tmp_path):
    _, _, rows = _check(tmp_path, _span15(tmp_path), line_speed_kmh=200, trains=["hslm"],
                        damping=None)  # fmt: skip
    (real,) = [r for r in rows if r["criterion"].startswith("real trains (only HSLM trains ran)")]
    assert real["verdict"] == "NOT CHECKED" and real["clause"] == "EN 1991-2 6.4.6.1.1"
    assert "ice3 2." in real["criterion"] and "talgo350" in real["criterion"]
    # with a real train run, no such row
    _, _, rows = _check(tmp_path, _span15(tmp_path), line_speed_kmh=200,
                        trains=["hslm-a1", "ice3"], damping=None)  # fmt: skip
    assert not [r for r in rows if r["criterion"].startswith("real trains")]


def test_the_tracks_and_the_fatigue_of_an_exempt_bridge_are_stated(tmp_path):
    _, _, rows = _check(tmp_path, _span15(tmp_path), line_speed_kmh=200, damping=None)
    track = next(r for r in rows if r["criterion"].startswith("the deck carries 1 track"))
    assert track["verdict"] == "INFO"
    fatigue = next(r for r in rows if r["criterion"].startswith("fatigue"))
    assert fatigue["verdict"] == "NOT CHECKED" and "with Phi" in fatigue["criterion"]
    _, _, rows = _check(tmp_path, _span15(tmp_path), line_speed_kmh=250, tracks=2,
                        damping=None)  # fmt: skip
    two = next(r for r in rows if r["criterion"].startswith("the deck carries 2 tracks"))
    assert two["verdict"] == "WARN" and "unconservative" in two["criterion"]
    fatigue = next(r for r in rows if r["criterion"].startswith("fatigue"))
    assert fatigue["clause"] == "EN 1991-2 6.4.6.6"
    with pytest.raises(InputError, match=r"field 'tracks' must be the number of tracks"):
        _check(tmp_path, _span15(tmp_path), tracks=0)


# --- text


def test_the_header_reads_the_scan_and_a_speed_cell_one_reading(tmp_path):
    path = _write(tmp_path / "c.yaml", {"bridge": str(SHORT), "track": "ballasted",
                                        "mass_factor": {"lower": 0.9, "upper": 1.1},
                                        "line_speed_kmh": 300, "trains": ["hslm-a10"],
                                        "national_annex": {"lowest_speed_kmh": 120}})  # fmt: skip
    out = tmp_path / "out"
    assert main(["check", str(path), "--out-dir", str(out)]) == 0
    md = (out / "summary.md").read_text()
    assert "design speeds 120 to 360 km/h" in md and "design speeds 144" not in md
    for r in checks.read_summary(out / "summary.csv"):
        if r["criterion"].startswith("maximum permissible line speed by"):
            readings = [w for w in ("none (", "passes", ">= ") if w in r["criterion"]]
            assert not ("none (" in readings and "passes" in readings), r["criterion"]


# --- inputs no bridge can have


def test_an_input_no_bridge_can_have_is_refused_and_names_are_case_blind(tmp_path):
    good = "G1,1,15,SIMPLY_SUPPORTED,10000,6.5,Filler_Beam,Ballasted\n"
    rows = (good + "M1,2,15,simply_supported,1e30,6.5,filler_beam,ballasted\n"
            "F1,3,15,simply_supported,10000,1e9,filler_beam,ballasted\n"
            "K1,4,15,simply_supported,167,6.5,filler_beam,ballasted\n")  # fmt: skip
    with pytest.raises(InputError) as info:
        read_line(_line(tmp_path, rows), quiet=True)
    text = str(info.value)
    assert "3 bad row(s)" in text
    assert "line 3: field 'mass_per_length_kg_m' must be from 300 to 300000 kg/m" in text
    assert "line 4: field 'f1_hz' must be from 0.1 to 1000 Hz" in text
    assert "line 5: field 'mass_per_length_kg_m'" in text and "kN/m typed as kg/m?" in text
    line = read_line(_line(tmp_path, good), quiet=True)
    row = line.rows[0]
    assert (row.support, row.track, row.damping) == ("simply_supported", "ballasted",
                                                     "filler_beam")  # fmt: skip
    bridge = tmp_path / "b.yaml"
    _write(bridge, {"length": 15.0, "mass_per_length": 1e30, "bending_stiffness": 8.7e9,
                    "damping_ratio": 0.01})  # fmt: skip
    with pytest.raises(InputError, match=r"field 'mass_per_length' must be from 300 to"):
        checks.load_check(
            _write(
                tmp_path / "c.yaml",
                {
                    "bridge": str(bridge),
                    "track": "ballasted",
                    "line_speed_kmh": 200,
                    "mass_factor": {"lower": 1, "upper": 1},
                },
            )
        )


def test_a_verdict_on_a_warned_input_says_so_in_the_line_summary(tmp_path):
    from trainbridge.eurocode.line import line_markdown, write_line_summary

    rows = "W1,1,15,simply_supported,1500,6.5,filler_beam,ballasted\n"
    path = _line(tmp_path, rows, trains="[hslm-a1]", target_speed_kmh=160)
    line = read_line(path, quiet=True)
    assert line.rows[0].warnings  # 1.5 t/m: plausible? warned
    run_bridge(check_of(line, line.rows[0]), tmp_path / "bridges" / "W1")
    summary = write_line_summary(line, tmp_path, figures=False)
    assert summary[0]["input_warnings"] == 1
    md = line_markdown(line, summary, figures=False)
    assert "(on a warned input)" in md
    assert (
        "verdicts that rest on an input the inventory warned about (marked 'on a warned "
        "input'): 1" in md
    )


def test_ice3_is_not_covered_by_hslm_a_and_not_because_it_is_a_double_unit():
    """docs/checks.md 6c: under the tool's signature test (DER, zeta = 1 %, 4-30 m) the
    library's ICE3 exceeds the HSLM-A envelope about twice near the third harmonic of its
    car pitch (24.775 / 3 = 8.26 m); one 8-car unit gives the same ratio."""
    from trainbridge.signatures import WAVELENGTHS, hslm_exceedances
    from trainbridge.trains import AxleTrain, load_train

    ice3 = load_train("ice3")
    one = AxleTrain("one unit", np.asarray(ice3.axle_offsets)[:32],
                    np.asarray(ice3.axle_loads)[:32], ice3.characteristic_length)  # fmt: skip
    both, single = hslm_exceedances([("ice3", ice3), ("one", one)], WAVELENGTHS, 0.01)
    assert both["ratio"] == pytest.approx(2.07, abs=0.01)
    assert 8.1 <= both["wavelength_m"] <= 8.4 and not both["covered"]
    assert single["ratio"] == pytest.approx(both["ratio"], rel=1e-3)
    etr = hslm_exceedances([("etr500y", load_train("etr500y"))], WAVELENGTHS, 0.01)[0]
    assert etr["covered"] and etr["ratio"] == pytest.approx(0.963, abs=0.002)


@pytest.mark.parametrize("own_weight", [None, {"favourable": 60e3}])
def test_the_refinements_lift_off_reaction_is_the_uplift_rows(tmp_path, own_weight):
    """jobs.uplift_limits, where a check runs a passage near lift-off again, holds the same
    own weight and EQU factors as the uplift rows judge with (verdicts.reaction_rows): its
    limit x gamma_Q is each row's limit gamma_G,inf G, for m g of the lower mass and for a
    given own_weight.favourable, at every support of a 15 + 30 + 15 m deck."""
    from trainbridge.eurocode.jobs import uplift_limits

    check, _, rows = _check(tmp_path, _deck(tmp_path, (15.0, 30.0, 15.0)),
                            own_weight=own_weight)  # fmt: skip
    limit = uplift_limits(check, np.zeros(4))
    head = re.compile(r"(?:no )?uplift at support (\d+) ")
    uplift = {int(m.group(1)) - 1: r for r in rows
              if (m := head.match(r["criterion"].lower()))}  # fmt: skip
    assert sorted(uplift) == [0, 1, 2, 3]
    for j, row in uplift.items():
        assert limit[j] * check.national_annex.equ_gamma_q == pytest.approx(row["limit"],
                                                                             rel=1e-9)  # fmt: skip
