"""The search between the speeds of a check's grid (EN 1991-2 6.4.6.2: smaller steps near
resonance; envelope.moving_sweep's peaks, rules.peak_targets, jobs.peak_search)."""

import numpy as np
import pytest

from trainbridge.envelope import _climb_peaks, moving_sweep
from trainbridge.eurocode import rules
from trainbridge.parameters import kmh_to_ms


def _lobes(v: np.ndarray) -> np.ndarray:
    """Two resonance lobes (sinc^2, m/s): a sharp one at 52.713 m/s, 0.7 m/s to its first
    zero, and one of 0.3 of its height at 70.05 m/s."""
    return np.sinc((v - 52.713) / 0.7) ** 2 + 0.3 * np.sinc((v - 70.05) / 2.0) ** 2


def _synthetic(v: np.ndarray) -> list[np.ndarray]:
    """The kernel's arrays (u_max, a_max, a_deck, effects' largest and smallest) of a
    made-up sweep whose deck acceleration is _lobes."""
    a = _lobes(np.asarray(v, float))
    n = a.size
    return [0.1 * a, a, a[:, None], np.zeros((n, 0)), np.zeros((n, 0))]


def _collect(raw):
    return {"u_max": raw[0], "a_deck_max": raw[2][:, 0]}


def _targets(out, _speeds):
    a = np.asarray(out["a_deck_max"])[:, None]
    return a, np.array([0.5 * a.max()])


def test_the_search_climbs_a_lobe_between_the_grid_speeds_to_an_eighth_of_its_step():
    grid = np.arange(40.0, 80.0 + 1e-9, 0.5)  # a 0.5 m/s grid, the sharp lobe between two
    speeds, raw, added, probes = _climb_peaks(grid, _synthetic(grid), _synthetic, _collect,
                                              (_targets, 3))  # fmt: skip
    assert added.sum() == 1  # the lower lobe, below half the largest, is not searched
    found = speeds[added][0]
    assert abs(found - 52.713) <= 0.5 / 16 + 1e-12  # the climb's last half step
    assert probes <= 6  # two neighbours a level
    best_grid = _lobes(grid).max()
    assert best_grid < 0.9  # the grid reads the lobe more than 10 % low...
    # ... the search within the sinc's curvature over 1/16 of the step: 1 - (pi x / 0.7)^2 / 3
    assert raw[2][added, 0][0] >= 1.0 - (np.pi * (0.5 / 16) / 0.7) ** 2 / 3
    # the output is the grid and the speed found, sorted, each row its speed's
    assert np.all(np.diff(speeds) > 0) and np.isin(grid, speeds).all()
    np.testing.assert_array_equal(raw[1], _lobes(speeds))


def test_a_search_stays_within_the_speeds_given_and_adds_nothing_where_the_grid_is_best():
    grid = np.arange(52.0, 53.0 + 1e-9, 0.25)  # the lobe's top on the grid's last speed
    shifted = lambda v: _synthetic(np.asarray(v) - 53.0 + 52.713)  # noqa: E731
    speeds, _, added, _ = _climb_peaks(grid, shifted(grid), shifted, _collect, (_targets, 3))
    assert not added.any() and speeds.min() >= 52.0 and speeds.max() <= 53.0


def test_peak_targets_floors_are_the_limits_the_largest_values_and_the_references():
    out = {"a_deck_max": np.array([2.0, 3.0, 2.5]), "u_max": np.array([1e-3, 2e-3, 4e-3]),
           "bending_moment_max": np.array([[1.0, 5.0], [2.0, 4.0], [3.0, 1.0]]),
           "bending_moment_max_static": np.array([1.0, 1.0])}  # fmt: skip
    refs = {"bending_moment_max": np.array([10.0, 2.0])}
    values, floors = rules.peak_targets(out, 0.1, deck_limit=3.5, references=refs,
                                        share_pp=0.5)  # fmt: skip
    # the deck acceleration: 0.9 x min(limit 3.5, largest 3.0); the moments + phi''/2 x the
    # static: 0.9 x max(their largest, the reference); u_max: 0.9 x its largest
    np.testing.assert_allclose(floors, [2.7, 9.0, 0.9 * 5.5, 0.9 * 4e-3])
    np.testing.assert_allclose(values[:, 1:3], out["bending_moment_max"] + 0.5)
    # a limit below the largest: the peaks that could reach it (and every larger one)
    _, floors = rules.peak_targets(out, 0.1, deck_limit=2.2)
    assert floors[0] == pytest.approx(0.9 * 2.2)


def test_a_light_long_span_read_four_per_cent_low_between_the_grid_speeds_is_found():
    """B0002 of the example line (35 m steel composite, zeta 0.5 %), HSLM-A1, lower mass:
    its second-order resonance lobe near 189.5 km/h; on the 1 km/h grid the deck
    acceleration is read 4 % below the same passages every 0.05 km/h."""
    from trainbridge.eurocode.jobs import variant_deck
    from trainbridge.eurocode.line.bridges import check_of
    from trainbridge.eurocode.line.linefile import read_line

    line = read_line("config/lines/example.yaml", quiet=True)
    check = check_of(line, line.row("B0002"))
    deck, train = variant_deck(check, "lower"), check.train("hslm-a1")
    options = dict(dt=check.dt, recursion=rules.CHECK_RECURSION,
                   crossings=rules.CHECK_CROSSINGS)  # fmt: skip
    grid = np.arange(185.0, 195.0 + 1e-9, 1.0)
    dense = np.arange(188.0, 191.0 + 1e-9, 0.05)
    truth = moving_sweep(deck, train, kmh_to_ms(dense), **options)["a_deck_max"].max()
    plain = moving_sweep(deck, train, kmh_to_ms(grid), **options)["a_deck_max"].max()
    searched = moving_sweep(deck, train, kmh_to_ms(grid), peaks=(_targets, 3), **options)
    assert plain < 0.97 * truth  # the grid misses the lobe's top by more than 3 %
    # within 0.5 %: the dense scan's largest is also the luckiest of 61 samplings in time
    # at the check's step (each speed's peak read at its steps, up to the refinement's
    # window low), the search's at an eighth of a km/h
    assert searched["a_deck_max"].max() >= 0.995 * truth
    assert searched["peak_speed"].sum() >= 1 and searched["speed"].size == grid.size + int(
        searched["peak_speed"].sum())  # fmt: skip


def test_a_deck_with_torsion_runs_every_speed_a_search_added_on_every_track():
    from trainbridge.eurocode.checkfile import load_check
    from trainbridge.eurocode.jobs import envelope_job

    check = load_check("config/checks/two_track_25m.yaml")
    record = envelope_job(check, check.variants[0], "hslm-a4")
    added = record.data["peak_speed"][1][0, 0] == 1.0
    assert added.sum() >= 1
    per_track = record.data["a_deck_max_line"][1][0, 0]  # (speed, track, line)
    assert np.isfinite(per_track).all()  # no speed left out on a track
    grid = record.coords["speed_kmh"][1][~added]
    assert set(np.round(np.diff(grid), 9)) == {1.0}


def _short_stiff_span(tmp_path):
    """A deck built to break a fixed window: a 6 m simple span of 28 t/m, f1 25 Hz, zeta
    0.5 % (below Table 6.6), ballasted (3.5 m s-2), as a user's line file and inventory."""
    from trainbridge.eurocode.line.bridges import check_of
    from trainbridge.eurocode.line.linefile import read_line

    (tmp_path / "short.yaml").write_text(
        "description: a short stiff span\ntrains: [hslm, ice3]\nline_speed_kmh: 200\n"
        "target_speed_kmh: 250\nmass_factor: {lower: 0.95, upper: 1.1}\n"
        "track_maintenance: careful\n"
    )
    (tmp_path / "short.csv").write_text(
        "id,chainage_km,spans_m,support,mass_per_length_kg_m,f1_hz,damping,track\r\n"
        "S6,1.0,6,simply_supported,28000,25,0.5,ballasted\r\n"
    )
    line = read_line(str(tmp_path / "short.yaml"), quiet=True)
    return check_of(line, line.row("S6"))


def test_a_lobe_the_grid_reads_15_per_cent_low_is_searched_where_the_damping_is_low(tmp_path):
    """HSLM-A6 (upper mass) on the short stiff span: a lobe at 164.52 km/h above the limit
    (3.63 m/s2, every 0.02 km/h) that the 1 km/h grid reads at 3.09 m/s2 (165 km/h), 14.8 %
    low: below a fixed 10 % window's floor (3.15), where the scan's largest is elsewhere
    (6.8 m/s2), so a 10 % window passed it, a permissible speed above a failing lobe. The
    window of the deck's damping (rules.speed_window: 2 x lobe_shortfall, 29 % there)
    searches it."""
    from trainbridge.eurocode.jobs import peak_search, statics, variant_deck

    check = _short_stiff_span(tmp_path)
    deck, train = variant_deck(check, "upper"), check.train("hslm-a6")
    static = statics(check.bridge("upper"), train, check)
    limit = check.national_annex.deck_acceleration_limit[check.track]
    options = dict(dt=check.dt, recursion=rules.CHECK_RECURSION,
                   crossings=rules.CHECK_CROSSINGS)  # fmt: skip
    scan = kmh_to_ms(check.speeds(check.bridge("upper"), train, "moving"))
    dense = np.arange(164.0, 165.2 + 1e-9, 0.02)
    truth = moving_sweep(deck, train, kmh_to_ms(dense), **options)["a_deck_max"].max()
    assert truth > limit

    def near(out):
        kmh = out["speed"] * 3.6
        return out["a_deck_max"][(kmh > 163.0) & (kmh < 167.0)].max()

    fixed = (lambda out, _v: rules.peak_targets(out, rules.SPEED_REFINE_WINDOW, limit), 3)
    old = moving_sweep(deck, train, scan, peaks=fixed, **options)
    assert near(old) < (1 - rules.SPEED_REFINE_WINDOW) * limit < old["a_deck_max"].max()
    new = moving_sweep(deck, train, scan, peaks=peak_search(check, "upper", static), **options)
    assert near(new) >= max(limit, 0.995 * truth)  # the lobe found: a FAIL at 164.5 km/h
    # the grid's shortfall there lies inside the window of that speed
    short = 1.0 - near(old) / truth
    assert short > 0.14
    assert short < rules.speed_window(np.arange(144.0, 301.0), 0.005)[165 - 144]


def test_speed_window_and_levels_follow_the_damping_and_the_speed():
    v = np.arange(144.0, 301.0)  # a check's grid, km/h
    # the bound: 1 - 1/sqrt(1 + (offset / (zeta v))^2), 1 - 1/sqrt(2) at offset zeta v
    assert rules.lobe_shortfall(0.8, 160.0, 0.005) == pytest.approx(1 - 2**-0.5)
    low, high = rules.speed_window(v, 0.005), rules.speed_window(v, 0.02)
    assert np.all(high == rules.SPEED_REFINE_WINDOW)  # wide lobes: the fixed window
    assert low[0] == pytest.approx(2 * rules.lobe_shortfall(0.5, 144.0, 0.005))  # 36 %
    assert np.all(np.diff(low) <= 0) and low[-1] >= rules.SPEED_REFINE_WINDOW
    levels = rules.speed_levels(v, np.full(v.size, 0.5), 0.005)
    assert levels[0] == 4 and levels[-1] == 3 and np.all(np.diff(levels) <= 0)

    # after them, the climb's end lies within 1/2^(levels+1) km/h of the lobe's top, read
    # at most SPEED_RESIDUAL low by twice the bound; one halving fewer would not be
    def residual(k):
        return rules.LOBE_MARGIN * rules.lobe_shortfall(0.5 / 2.0**k, v, 0.005)

    assert np.all(residual(levels) <= rules.SPEED_RESIDUAL)
    deeper = levels > rules.SPEED_REFINE_LEVELS
    assert deeper.any() and np.all(residual(levels - 1)[deeper] > rules.SPEED_RESIDUAL)
    assert rules.speed_levels(np.array([40.0]), np.array([0.5]), 0.005)[0] == 6  # the most
    assert np.all(rules.speed_levels(v, np.full(v.size, 0.5), 0.02) == 3)
