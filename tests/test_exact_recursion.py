"""The fast path's exact modal recursion and its section forces read at the axles'
crossings (issue 37): a closed-form oscillator response, convergence against a fine
Newmark sweep, a shear's jump caught between steps, the two kernels alike, the check's
choice recorded, bad input refused."""

import itertools

import numpy as np
import pytest

from trainbridge.bridges import Bridge, load_bridge
from trainbridge.envelope import Deck, envelope_record, moving_sweep
from trainbridge.errors import InputError
from trainbridge.integrator import modal_recursion
from trainbridge.trains import AxleTrain, hslm_a


def _ramp_response(t, omega, zeta):
    """x, x'' of x'' + 2 zeta omega x' + omega^2 x = t from rest (closed form, zeta < 1)."""
    wd = omega * np.sqrt(1.0 - zeta**2)
    s = -zeta * omega
    a, b = 2.0 * zeta / omega, (2.0 * zeta**2 - 1.0) / wd
    e, c, si = np.exp(s * t), np.cos(wd * t), np.sin(wd * t)
    x = (t - a + e * (a * c + b * si)) / omega**2
    xdd = e * ((a * (s * s - wd * wd) + 2 * s * wd * b) * c
               + (b * (s * s - wd * wd) - 2 * s * wd * a) * si) / omega**2  # fmt: skip
    return x, xdd


def _run(coef, f):
    """The kernel's two recursions (integrator.modal_recursion) over samples f, from rest."""
    b0, b1, b2, d0, d1, d2, c1, c2 = coef
    q, a = np.zeros(f.size), np.zeros(f.size)
    for k in range(1, f.size):
        f1, f2 = f[k - 1], f[k - 2] if k >= 2 else 0.0
        q1, q2 = q[k - 1], q[k - 2] if k >= 2 else 0.0
        a1, a2 = a[k - 1], a[k - 2] if k >= 2 else 0.0
        q[k] = b0 * f[k] + b1 * f1 + b2 * f2 - c1 * q1 - c2 * q2
        a[k] = d0 * f[k] + d1 * f1 + d2 * f2 - c1 * a1 - c2 * a2
    return q, a


@pytest.mark.parametrize("zeta", [0.005, 0.02, 0.3])
def test_the_exact_recursion_is_the_closed_form_response_to_a_ramped_step(zeta):
    """f rises linearly over the first step and then stays: the response is the ramp's
    response minus the ramp's shifted by a step, over h (superposition); the recursion
    is exact for a load linear between steps, at any step (here 8 per period)."""
    omega, h = 2 * np.pi * 4.0, 1.0 / 32.0
    t = np.arange(200) * h
    f = np.minimum(t / h, 1.0)
    x0, a0 = _ramp_response(t, omega, zeta)
    x1, a1 = _ramp_response(np.maximum(t - h, 0.0), omega, zeta)
    x, a = (x0 - x1) / h, (a0 - np.where(t >= h, a1, 0.0)) / h
    q, qdd = _run(modal_recursion([omega], [zeta], h, "exact")[0], f)
    np.testing.assert_allclose(q, x, rtol=0, atol=1e-11 * np.abs(x).max())
    np.testing.assert_allclose(qdd[1:], a[1:], rtol=0, atol=1e-10 * np.abs(a).max())
    # Newmark at this step: its period error (omega h)^2 / 12 = 5 % moves the response
    q_n, _ = _run(modal_recursion([omega], [zeta], h, "newmark")[0], f)
    assert np.abs(q_n - x).max() > 1e-2 * np.abs(x).max()


def test_an_overdamped_mode_settles_at_the_static_value():
    """Real roots (zeta > 1): a constant load's response tends to f / omega^2 without
    overshoot; the recursion's static gain is exactly 1 / omega^2."""
    omega, zeta, h = 50.0, 1.5, 1e-3
    coef = modal_recursion([omega], [zeta], h, "exact")[0]
    q, _ = _run(coef, np.ones(20000))
    assert q[-1] == pytest.approx(1.0 / omega**2, rel=1e-9)
    assert q.max() <= 1.0 / omega**2 * (1 + 1e-9)
    assert (coef[0] + coef[1] + coef[2]) / (1 + coef[6] + coef[7]) == pytest.approx(
        1.0 / omega**2, rel=1e-10)  # fmt: skip


def test_the_exact_sweep_converges_where_newmark_at_the_same_step_does_not():
    """The paper's bridge, HSLM-A3: the exact recursion at 2 ms against Newmark at 0.125 ms
    (period error 1 / 256 of its own at 2 ms): the displacement within 0.05 %, the
    accelerations within 0.35 % (what is left: the peaks sampled every 2 ms); Newmark at 2
    ms is several times further off."""
    deck = Deck.of(load_bridge("config/bridges/liu2009.yaml"))
    train, speeds = hslm_a("hslm-a3"), np.arange(200.0, 330.0, 10.0) / 3.6
    fine = moving_sweep(deck, train, speeds, 1.25e-4)
    exact = moving_sweep(deck, train, speeds, 2e-3, recursion="exact")
    newmark = moving_sweep(deck, train, speeds, 2e-3)
    for key, tol in (("u_max", 5e-4), ("a_max", 3.5e-3), ("a_deck_max", 3.5e-3)):
        err = np.abs(exact[key] / fine[key] - 1).max()
        assert err < tol, (key, err)
        assert np.abs(newmark[key] / fine[key] - 1).max() > 3 * err, key


def _span():
    return Bridge(length=10.0, mass_per_length=1e4, damping_ratio=0.02,
                  bending_stiffness=1e4 * (200 * 5.0 / np.pi) ** 2)  # fmt: skip


def test_a_shear_jump_between_two_steps_is_read_at_the_crossing():
    """One axle over a 10 m span at 37.3 m/s, steps of 2 ms (7.5 cm): a shear's extreme
    sits right where the axle crosses its section, between two steps. Read at the steps
    the support's shear is 5 % low and mid-span's 2 %; read at the crossing, both are
    within 0.1 % of a 20 microsecond sweep; every extreme is at least the steps' one."""
    deck = Deck.of(_span())
    one = AxleTrain("one axle", np.array([0.0]), np.array([1e5]), 10.0)
    speed = np.array([37.3])
    fine = moving_sweep(deck, one, speed, 2e-5)
    steps = moving_sweep(deck, one, speed, 2e-3, recursion="exact")
    cross = moving_sweep(deck, one, speed, 2e-3, recursion="exact", crossings=True)
    x = deck.sections.sections.x
    at = [int(np.argmin(np.abs(x - 0.0))), int(np.argmin(np.abs(x - 5.0)))]
    v_fine, v_steps = fine["shear_force_max"][0, at], steps["shear_force_max"][0, at]
    v_cross = cross["shear_force_max"][0, at]
    assert np.all(v_steps / v_fine - 1 < -0.015)
    np.testing.assert_allclose(v_cross, v_fine, rtol=1e-3)
    for key in ("shear_force_max", "bending_moment_max", "support_reaction_max"):
        assert np.all(cross[key] >= steps[key]), key
    for key in ("shear_force_min", "bending_moment_min", "support_reaction_min"):
        assert np.all(cross[key] <= steps[key]), key


@pytest.mark.parametrize("bridge", [None, "config/bridges/two_span_2x20.yaml"])
def test_the_c_and_numba_kernels_agree_on_the_exact_sweep(monkeypatch, bridge):
    pytest.importorskip("trainbridge._ckernel")
    deck = Deck.of(load_bridge(bridge or "config/bridges/liu2009.yaml"))
    speeds = np.arange(150.0, 330.0, 19.0) / 3.6
    runs = {}
    for name in ("c", "numba"):
        monkeypatch.setenv("TRAINBRIDGE_KERNEL", name)
        runs[name] = moving_sweep(deck, hslm_a("hslm-a6"), speeds, 1e-3, recursion="exact",
                                  crossings=True)  # fmt: skip
    for key, value in runs["c"].items():
        np.testing.assert_allclose(value, runs["numba"][key], rtol=1e-12, atol=1e-9,
                                   err_msg=key)  # fmt: skip


def test_a_check_runs_the_exact_recursion_with_crossings_and_says_so():
    from trainbridge.eurocode.checkfile import load_check
    from trainbridge.eurocode.jobs import envelope_job

    check = load_check("config/checks/short_15m.yaml")
    record = envelope_job(check, check.variants[0], "hslm-a1")
    assert record.attrs["fast_path_recursion"] == "exact"
    assert record.attrs["fast_path_crossings"] == 1
    # the summary says how the speeds were chosen, and they were so chosen: the grid every
    # 1 km/h, the peaks searched between its speeds at multiples of 1/8 km/h, or of a
    # finer halving where the damping allows a sharper lobe (rules.speed_levels)
    from trainbridge.eurocode import rules
    from trainbridge.eurocode.jobs import variant_deck

    speeds = record.coords["speed_kmh"][1]
    added = record.data["peak_speed"][1][0, 0] == 1.0
    assert set(np.round(np.diff(speeds[~added]), 9)) == {1.0}
    assert 0 < added.sum() < 0.2 * speeds.size
    zeta = float(variant_deck(check, check.variants[0]).basis.zeta.min())
    # a climb started within 1/2 km/h below at the most: the most halvings it could take
    levels = rules.speed_levels(speeds[added] - 0.5, np.full(added.sum(), 0.5), zeta)
    steps = 2.0**levels * speeds[added]  # the last probe's step: 1 / 2^levels km/h
    np.testing.assert_allclose(steps, np.round(steps), atol=1e-6)
    assert not np.isin(speeds[added], speeds[~added]).any()
    assert check.speed_steps.startswith(
        "every 1 km/h for the moving loads, and more speeds between those near each peak "
        "that could decide a verdict or a design value, halving the 1 km/h step down to 1/8 "
        "of it (to 1/64 where the deck's smallest damping ratio allows a sharper resonance "
        "lobe)"
    )
    assert check.speed_steps.endswith(
        "where that is more (EN 1991-2 6.4.6.2: smaller steps near resonance; the steps are "
        "the tool's choice)"
    )
    with_vehicles = load_check("config/checks/liu2009_34m.yaml")
    assert "every 5 km/h for vehicle model c" in with_vehicles.speed_steps


def test_an_unknown_recursion_is_one_clear_line():
    with pytest.raises(InputError, match="'recursion' must be one of newmark, exact, got 'rk4'"):
        envelope_record(None, ["hslm-a1"], [200.0], recursion="rk4")
    with pytest.raises(InputError, match="'recursion' must be one of"):
        modal_recursion([10.0], [0.02], 1e-3, "Exact")


def test_the_cli_envelope_runs_the_exact_recursion_when_asked(tmp_path):
    from trainbridge.cli import main
    from trainbridge.io import open_result

    out = tmp_path / "env.nc"
    assert main(["envelope", "--train", "hslm-a1", "--speed-kmh", "250:260:5", "--recursion",
                 "exact", "--crossings", "--out", str(out)]) == 0  # fmt: skip
    with open_result(out) as ds:
        assert ds.attrs["fast_path_recursion"] == "exact"
        assert ds.attrs["fast_path_crossings"] == 1


@pytest.mark.parametrize("kernel", ["c", "numba"])
def test_the_section_sums_skip_exact_zeros_only(monkeypatch, kernel):
    """A deck with torsion: a bending effect has no share of a torsional mode, a twist
    none of a bending mode. The kernel sums each block of effects over its modes only
    (envelope.block_modes); with every mode in every block the numbers are bitwise the
    same, and the blocks do skip (about half of the two-track example's products)."""
    from trainbridge import envelope
    from trainbridge.eurocode.checkfile import load_check
    from trainbridge.eurocode.jobs import variant_deck

    if kernel == "c":
        pytest.importorskip("trainbridge._ckernel")
    monkeypatch.setenv("TRAINBRIDGE_KERNEL", kernel)
    check = load_check("config/checks/two_track_25m.yaml")
    deck = variant_deck(check, "lower")[0]
    ptr, modes = envelope.block_modes(deck.sweep_units.e_modal)
    n_blocks, n = ptr.size - 1, deck.basis.n_modes
    assert modes.size < 0.6 * n_blocks * n
    speeds = np.arange(160.0, 300.0, 23.0) / 3.6
    args = (deck, hslm_a("hslm-a5"), speeds, check.dt)
    skipped = moving_sweep(*args, recursion="exact", crossings=True)

    def every_mode(e_modal):
        blocks = e_modal.shape[0] // 4
        return (np.arange(blocks + 1, dtype=np.int64) * n,
                np.tile(np.arange(n, dtype=np.int64), blocks))  # fmt: skip

    monkeypatch.setattr(envelope, "block_modes", every_mode)
    full = moving_sweep(*args, recursion="exact", crossings=True)
    for key, value in skipped.items():
        np.testing.assert_array_equal(value, full[key], err_msg=key)


def test_the_section_extremes_end_with_the_passage_in_every_lane(monkeypatch):
    """The compiled sweep reads the section forces of several speeds at once, each lane up
    to its own passage's end (the free vibration `free_time` after the last axle), not in
    the filter's tail after it nor while a longer passage of its pack goes on. With no
    free vibration counted, the simple span's hogging moments that only its free vibration
    makes are left out, and C agrees with the numba twin (speed by speed)."""
    pytest.importorskip("trainbridge._ckernel")
    deck = Deck.of(load_bridge("config/bridges/liu2009.yaml"))
    speeds = np.array([150.0, 331.0, 212.0, 270.0, 180.5, 299.0, 244.0]) / 3.6
    runs = {}
    for name in ("c", "numba"):
        monkeypatch.setenv("TRAINBRIDGE_KERNEL", name)
        runs[name] = moving_sweep(deck, hslm_a("hslm-a6"), speeds, 1e-3, free_time=0.0,
                                  recursion="exact", crossings=True)  # fmt: skip
    free = moving_sweep(deck, hslm_a("hslm-a6"), speeds, 1e-3, recursion="exact",
                        crossings=True)  # fmt: skip
    # the premise: the free vibration sets some extremes (else this test could not fail)
    hogging = runs["numba"]["bending_moment_min"]
    assert np.any(free["bending_moment_min"] < hogging * (1 + 1e-3) - 1.0)
    for key, value in runs["c"].items():
        np.testing.assert_allclose(value, runs["numba"][key], rtol=1e-12, atol=1e-9,
                                   err_msg=key)  # fmt: skip


def test_the_summary_states_the_sampling_shortfall_seen_at_its_steps_a_period():
    from trainbridge.eurocode import rules
    from trainbridge.eurocode.checkfile import load_check

    rows = rules.SAMPLING_SHORTFALL
    # more samples a period: a row over fewer decks, so never a larger shortfall
    assert [r[0] for r in rows] == sorted(r[0] for r in rows)
    assert all(a[1] >= b[1] and a[2] >= b[2] for a, b in itertools.pairwise(rows))
    assert rules.sampling_shortfall(10.3) == rows[0]
    assert rules.sampling_shortfall(12.0) == rows[1]  # on a row's edge: that row
    assert rules.sampling_shortfall(66.7) == rows[-1]
    check = load_check("config/checks/short_15m.yaml")
    samples = 1.0 / (check.f_max * check.dt)
    note = rules.integration_note(None, check.dt, check.f_max)
    n, acc, forces = rules.sampling_shortfall(samples)
    assert f"({samples:.3g} steps a period of f_max = {check.f_max:.4g} Hz)" in note
    assert f"at {n} or more steps a period" in note
    assert f"up to {acc:.2f} %" in note and f"up to {forces:.2f} %" in note


def test_a_deck_sampled_ten_times_a_period_reads_its_peaks_low_within_the_stated_shortfall():
    """The example line's B0075 (12.5 m, f1 10.5 Hz, f_max 96.8 Hz at 1 ms: 10.3 steps a
    period): HSLM-A6 on the lower mass at 257-258 km/h reads 3.48 / 3.47 m/s2 at the step,
    under the 3.5 m/s2 limit, where a quarter of the step reads 3.50: below, but within
    the shortfall the summary states for 10 steps a period (and more than the 0.5 % bar,
    so the statement is needed)."""
    from trainbridge.eurocode import rules
    from trainbridge.eurocode.jobs import variant_deck
    from trainbridge.eurocode.line.bridges import check_of
    from trainbridge.eurocode.line.linefile import read_line

    line = read_line("config/lines/example.yaml", quiet=True)
    check = check_of(line, line.row("B0075"))
    deck = variant_deck(check, "lower")
    speeds = np.array([257.0, 258.0]) / 3.6
    train = check.train("hslm-a6")
    at_step = moving_sweep(deck, train, speeds, check.dt, recursion="exact", crossings=True)
    finer = moving_sweep(deck, train, speeds, check.dt / 4, recursion="exact", crossings=True)
    _, acc, forces = rules.sampling_shortfall(1.0 / (check.f_max * check.dt))
    a, a_ref = at_step["a_deck_max"].ravel(), finer["a_deck_max"].ravel()
    shortfall = 100 * (a_ref - a) / a_ref
    assert np.all(a < 3.5) and np.all(a_ref > 3.5)  # a verdict the step gets wrong
    assert np.all(shortfall > 0.5) and np.all(shortfall <= acc)
    for key in ("shear_force_max", "bending_moment_max"):
        v, ref = np.abs(at_step[key]), np.abs(finer[key])
        assert np.all(100 * (ref - v) / np.maximum(ref, 1e-9 * ref.max()) <= forces), key


def test_a_pass_near_the_limit_is_decided_at_a_quarter_of_the_step():
    """B0075 again: the speeds whose deck acceleration lies within the refinement window
    below the limit are run again at a quarter of the step (every speed-wise value that
    passage's, the others untouched, passage_dt says which), so 257 and 258 km/h, under the
    limit at the step, fail as they do at the finer step; the check's job does it."""
    from trainbridge.envelope import REFINE_STEPS
    from trainbridge.eurocode import rules
    from trainbridge.eurocode.jobs import envelope_job, variant_deck
    from trainbridge.eurocode.line.bridges import check_of
    from trainbridge.eurocode.line.linefile import read_line

    line = read_line("config/lines/example.yaml", quiet=True)
    check = check_of(line, line.row("B0075"))
    deck, train, dt = variant_deck(check, "lower"), check.train("hslm-a6"), check.dt
    kmh = np.arange(200.0, 262.0)
    speeds = kmh / 3.6
    coarse = moving_sweep(deck, train, speeds, dt, recursion="exact", crossings=True)
    window = rules.refinement_window(check.f_max, dt)
    assert window == pytest.approx(2 * (1 - np.cos(np.pi * check.f_max * dt)))
    refined = moving_sweep(deck, train, speeds, dt, recursion="exact", crossings=True,
                           refine=(3.5, window))  # fmt: skip
    a = coarse["a_deck_max"]
    near = (a >= (1 - window) * 3.5) & (a < 3.5)
    assert near.any() and (~near).any()
    fine = moving_sweep(deck, train, speeds[near], dt / REFINE_STEPS, recursion="exact",
                        crossings=True)  # fmt: skip
    for key, values in coarse.items():
        if key.endswith("_static"):
            np.testing.assert_array_equal(refined[key], values, err_msg=key)
            continue
        np.testing.assert_array_equal(refined[key][near], fine[key], err_msg=key)
        np.testing.assert_array_equal(refined[key][~near], values[~near], err_msg=key)
    np.testing.assert_array_equal(refined["passage_dt"], np.where(near, dt / REFINE_STEPS, dt))
    pair = np.isin(kmh, [257.0, 258.0])
    assert np.all(a[pair] < 3.5) and np.all(refined["a_deck_max"][pair] > 3.5)
    record = envelope_job(check, "lower", "hslm-a6")
    on_grid = np.isin(record.coords["speed_kmh"][1], [257.0, 258.0])
    assert np.all(record.data["passage_dt"][1][0, 0, on_grid] == dt / REFINE_STEPS)
    assert np.all(record.data["a_deck_max"][1][0, 0, on_grid] > 3.5)
    assert np.nanmax(record.data["passage_dt"][1]) == dt  # the rest at the check's step


def test_the_passages_that_could_decide_a_design_value_or_a_verdict_are_picked():
    """rules.decisive_passages on five speeds, a 10 % window: the deck acceleration within
    the window below its limit; a sagging moment whose train's largest design effect
    (dynamic + phi''/2 x static) beats Phi x LM71 picks every speed within the window of
    the larger of the two, one that Phi x LM71 governs by more than the window none; the
    uplift's (1 + phi''/2) on the dynamic reaction; the twist within the window below its
    limit."""
    from trainbridge.eurocode.rules import decisive_passages

    none = np.zeros(5)
    out = {"a_deck_max": np.array([3.0, 3.2, 3.4, 3.6, 2.0]),
           "bending_moment_max": np.array([[80.0, 1.0], [90.0, 1.0], [96.0, 1.0],
                                           [100.0, 1.0], [50.0, 1.0]]),
           "bending_moment_max_static": np.array([40.0, 1.0]),
           "support_reaction_min": -np.array([[0.0], [0.0], [0.0], [0.0], [9.5]]),
           "support_reaction_min_static": np.zeros(1)}  # fmt: skip
    pick = decisive_passages(out, 0.1, deck_limit=3.5)
    np.testing.assert_array_equal(pick, [False, True, True, False, False])
    # share_pp 0.05: design effects 82, 92, 98, 102, 52 against Phi x LM71 = 101 -> 90.9
    refs = {"bending_moment_max": np.array([101.0, 5.0])}
    got = decisive_passages({**out, "a_deck_max": none}, 0.1, references=refs, share_pp=0.05)
    np.testing.assert_array_equal(got, [False, True, True, True, False])
    refs = {"bending_moment_max": np.array([120.0, 5.0])}  # 102 < 0.9 x 120: LM71 governs
    got = decisive_passages({**out, "a_deck_max": none}, 0.1, references=refs, share_pp=0.05)
    assert not got.any()
    # the uplift: (1 + 0.05) x 9.5 = 9.975 against Phi x LM71's 10.5 -> 9.45: decisive;
    # against 11.5 -> 10.35: LM71 governs
    for ref, expected in ((10.5, True), (11.5, False)):
        got = decisive_passages({**out, "a_deck_max": none}, 0.1, share_pp=0.05,
                                references={"support_reaction_min": np.array([ref])})  # fmt: skip
        np.testing.assert_array_equal(got, [False] * 4 + [expected])
    twist = {"a_deck_max": none, "twist_max": np.array([[1.0], [1.4], [1.6], [0.2], [0.0]]),
             "twist_min": -np.array([[0.0], [0.0], [0.0], [1.45], [0.0]])}  # fmt: skip
    got = decisive_passages(twist, 0.1, share_pp=0.0, twist_limit=1.5)
    np.testing.assert_array_equal(got, [False, True, False, True, False])


def test_an_uplift_passed_at_the_step_within_the_window_is_decided_at_a_quarter_of_it():
    """The example line's B0082 (10 m, upper mass, HSLM-A7): at 282 km/h (the design speed
    of 235 km/h) (1 + phi''/2) x the smallest end reaction is 0.9992 of where the support
    lifts off by the EQU (gamma_G,inf G / gamma_Q) at the check's step, 1.0001 at a quarter
    and a sixteenth of it: the check's job runs that speed again at a quarter of the step
    (rules.decisive_passages' uplift), so the uplift fails there as it does at the finer
    steps; a speed far below the limit and far from every design value is not run again."""
    from trainbridge.envelope import REFINE_STEPS
    from trainbridge.eurocode import rules
    from trainbridge.eurocode.jobs import envelope_job, statics, uplift_limits, variant_deck
    from trainbridge.eurocode.line.bridges import check_of
    from trainbridge.eurocode.line.linefile import read_line

    line = read_line("config/lines/example.yaml", quiet=True)
    check = check_of(line, line.row("B0082"))
    train, dt = check.train("hslm-a7"), check.dt
    c = rules.irregularity_share(check.track_maintenance) * statics(
        check.bridge("upper"), train, check)["phi_pp"]  # fmt: skip
    limit = uplift_limits(check, np.zeros(2))
    # gamma_G,inf G / gamma_Q with G = m g of the lower mass at each end of a simple span
    weight = variant_deck(check, "lower").bridge.mass * 9.81 / 2  # mass: the span's, kg
    np.testing.assert_allclose(limit, 0.95 * weight / 1.45, rtol=1e-3)
    deck = variant_deck(check, "upper")
    speeds = np.array([282.0]) / 3.6
    lift = {div: (1 + c) * -moving_sweep(deck, train, speeds, dt / div, recursion="exact",
                                         crossings=True)["support_reaction_min"][0] / limit
            for div in (1, 16)}  # fmt: skip
    assert lift[1].max() < 1.0 < lift[16].max()  # the step passes what the finer step fails
    record = envelope_job(check, "upper", "hslm-a7")
    kmh = record.coords["speed_kmh"][1]
    passage_dt = record.data["passage_dt"][1][0, 0]
    at = kmh == 282.0
    assert passage_dt[at] == dt / REFINE_STEPS
    got = (1 + c) * -record.data["support_reaction_min"][1][0, 0][at][0] / limit
    assert got.max() > 1.0
    np.testing.assert_allclose(got, lift[16], rtol=2e-4)
    # 281 km/h reads 0.94 of the limit, within the window (8.9 %) below it, and is no
    # design value's (0.87 of the train's largest): run again by the uplift's rule alone
    assert passage_dt[kmh == 281.0] == dt / REFINE_STEPS
    assert passage_dt[kmh == 200.0] == dt  # away from every limit and design value


def test_a_passage_still_deciding_at_the_finer_step_runs_at_a_sixteenth_of_it():
    """moving_sweep's refine as a function of (output, step): a speed picked at the step
    runs again at a quarter of it; one picked again there at a sixteenth, every value that
    passage's; one picked at the step only stays at the quarter; a speed picked at every
    step stops at REFINE_LEVELS (3) quarterings, a 64th of the step."""
    from trainbridge.envelope import REFINE_LEVELS, REFINE_STEPS

    deck = Deck.of(_span())
    train = hslm_a("hslm-a3")
    speeds = np.array([60.0, 65.0, 70.0])
    dt = 2e-3
    asked = []

    def pick(out, step):
        asked.append(step)
        return {dt: np.array([False, True, True]),
                dt / 4: np.array([False, False, True])}.get(step, np.zeros(3, bool))  # fmt: skip

    got = moving_sweep(deck, train, speeds, dt, recursion="exact", crossings=True,
                       refine=pick)  # fmt: skip
    assert REFINE_STEPS == 4 and asked == [dt, dt / 4, dt / 16]
    np.testing.assert_array_equal(got["passage_dt"], [dt, dt / 4, dt / 16])
    always = moving_sweep(deck, train, speeds[:1], dt, recursion="exact", crossings=True,
                          refine=lambda out, step: np.ones(1, bool))  # fmt: skip
    assert REFINE_LEVELS == 3 and always["passage_dt"][0] == dt / 64
    for k, step in enumerate((dt, dt / 4, dt / 16)):
        one = moving_sweep(deck, train, speeds[k : k + 1], step, recursion="exact",
                           crossings=True)  # fmt: skip
        for key in ("a_deck_max", "u_max", "shear_force_max", "bending_moment_min"):
            np.testing.assert_array_equal(got[key][k], one[key][0], err_msg=f"{key} {step}")
