"""The deck as engineers model it (issue 36): torsion, two tracks, the deck twist. Each test
checks physics that could be wrong: closed-form frequencies, a centred load's 2-D result,
the exact modal solution of an eccentric moving load, the twist against a hand formula,
an independent FE model's modes, and the check's rows."""

import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from trainbridge.bridges import damping as damping_rules
from trainbridge.bridges.analytic import Bridge
from trainbridge.bridges.fe import FIXED, FEBridge, Section, Support
from trainbridge.bridges.torsion import CrossSection, Torsion
from trainbridge.envelope import Deck, moving_sweep
from trainbridge.trains import AxleTrain, load_train

L, M, F1 = 25.0, 24000.0, 5.6
EI = (F1 * 2 * L**2 / math.pi) ** 2 * M
GJ, R = 9.0e10, 3.4
IM = M * R**2
LINES = (("edge_left", -6.5), ("edge_right", 6.5))


def _span(zeta=0.01, offset=0.0, tracks=(-2.25, 2.25)) -> Bridge:
    return Bridge(
        length=L,
        mass_per_length=M,
        bending_stiffness=EI,
        damping_ratio=zeta,
        torsion=Torsion(GJ, IM, offset),
        cross_section=CrossSection(tracks, LINES),
    )


def _fe(offset=0.0, spans=(L,)) -> FEBridge:
    ends = np.concatenate([[0.0], np.cumsum(spans)])
    return FEBridge(span_lengths=tuple(spans), sections=(Section(0.0, float(ends[-1]), M, EI),),
                    supports=tuple(Support(FIXED) for _ in ends),
                    damping=damping_rules.uniform(0.01), torsion=Torsion(GJ, IM, offset),
                    cross_section=CrossSection((-2.25, 2.25), LINES))  # fmt: skip


def test_torsional_frequencies_are_the_closed_form():
    """f_n = n / (2 L) sqrt(GJ / I_m) for fork supports; the bending ones unchanged; the FE
    deck's linear torsion elements converge to them as h^2 (0.5 m elements: 7e-4 at n = 2)."""
    bridge = _span()
    modes = bridge.deck_modes()
    torsion = modes.frequencies[modes.torsional]
    hand = np.arange(1, torsion.size + 1) / (2 * L) * math.sqrt(GJ / IM)
    assert torsion == pytest.approx(hand, rel=1e-12)
    assert modes.frequencies[~modes.torsional] == pytest.approx(bridge.frequencies(3), rel=1e-12)
    assert torsion[-1] <= bridge.cutoff_frequency < torsion[-1] + hand[0]  # every one to f_max
    fe = _fe().deck_modes()
    assert fe.frequencies[fe.torsional][:2] == pytest.approx(hand[:2], rel=1e-3)
    import dataclasses

    finer = dataclasses.replace(_fe(), element_length=0.25).deck_modes()
    errors = [abs(m.frequencies[m.torsional][1] / hand[1] - 1) for m in (fe, finer)]
    assert 3.5 < errors[0] / errors[1] < 4.5  # second order in the element length
    # a coupled deck: the analytic 2 x 2 eigenproblem per harmonic and the FE assembly agree
    coupled_an, coupled_fe = _span(offset=0.5).deck_modes(), _fe(offset=0.5).deck_modes()
    assert coupled_fe.frequencies[:4] == pytest.approx(coupled_an.frequencies[:4], rel=2e-3)
    assert not np.allclose(coupled_an.frequencies, modes.frequencies)


def test_a_centred_load_excites_no_torsion_and_gives_the_2d_result():
    """On the axis (e = 0) the torsion modes get no load: the deck maximum, the displacement
    and the section forces are the 2-D beam's (1e-12), and the deck does not twist."""
    torsion, plain = _span(), Bridge(length=L, mass_per_length=M, bending_stiffness=EI,
                                     damping_ratio=0.01)  # fmt: skip
    train, speeds = load_train("hslm-a4"), np.arange(150.0, 301.0, 5.0) / 3.6
    got = moving_sweep(Deck.of(torsion, track=0.0), train, speeds)
    ref = moving_sweep(Deck.of(plain), train, speeds)
    for key in ("u_max", "a_max", "a_deck_max", "bending_moment_max", "shear_force_min",
                "support_reaction_min"):  # fmt: skip
        assert got[key] == pytest.approx(ref[key], rel=1e-12, abs=1e-9), key
    assert np.abs(got["twist_max"]).max() == 0.0 and np.abs(got["twist_min"]).max() == 0.0


def _closed_form_edge(bridge: Bridge, e: float, y: float, x0: float, speed: float,
                      load: float, t: np.ndarray, n_bending: int,
                      n_torsion: int) -> np.ndarray:  # fmt: skip
    """The displacement at (x0, y) of one force entering at t = 0 on a track at e: the
    bending problem (modes sqrt(2 / (m L)) sin(k pi x / L)) and the torsion problem (modes
    sqrt(2 / (I_m L)) sin(k pi x / L) under the torque P e) solved apart, exactly
    (trainbridge.reference's forced and free states), and added: w + y theta."""
    from trainbridge.modal import free_state
    from trainbridge.reference import _forced_state

    out = np.zeros(t.size)
    t_exit = L / speed
    for k in range(1, max(n_bending, n_torsion) + 1):
        big_w = k * math.pi * speed / L
        problems = [((k * math.pi / L) ** 2 * math.sqrt(EI / M), math.sqrt(2 / (M * L)),
                     load)] if k <= n_bending else []  # fmt: skip
        if k <= n_torsion:
            problems.append((k * math.pi / L * math.sqrt(GJ / IM), math.sqrt(2 / (IM * L)),
                             load * e))  # fmt: skip
        for omega, amp, force in problems:
            f0 = force * amp
            q, _ = _forced_state(np.minimum(t, t_exit), omega, 0.0, f0, big_w)
            qe, qde = _forced_state(np.array(t_exit), omega, 0.0, f0, big_w)
            qf, _ = free_state(np.maximum(t - t_exit, 0.0), omega, 0.0, qe, qde)
            q = np.where(t <= t_exit, q, qf)
            shape = amp * math.sin(k * math.pi * x0 / L)
            out += q * shape * (1.0 if force is load else y)
    return out


def test_an_eccentric_moving_load_at_an_edge_is_bending_plus_torsion():
    """One force on track 2 (e = +2.25 m) crossing at 250 km/h, no damping: the edge's
    displacement (y = +6.5 m, x = L / 3) by the tool's Newmark integration over the deck's
    bending and torsion modes (15 bending, the torsional ones up to f_max) equals the two
    problems solved apart in closed form over the same harmonics to 1e-4 of its peak; the
    edge moves more than the axis."""
    from trainbridge.loadmodels import assemble
    from trainbridge.parameters import Integration
    from trainbridge.simulation import Case, integrate

    bridge = _span(zeta=0.0)
    basis = bridge.line_basis(2.25, 15)
    speed, load = 250.0 / 3.6, 1.0e5
    train = AxleTrain("one", np.array([0.0]), np.array([load]), 20.0)
    dt = 1e-4
    case = Case(bridge, train, speed, basis.n_modes, {}, basis)
    result = integrate(Integration(dt=dt, free_time=0.3), case, assemble("moving", train),
                       basis.phi(np.array([L / 3])))  # fmt: skip
    t = np.arange(result.modal_displacement.shape[0]) * dt
    edge = result.modal_displacement @ basis.at(6.5).phi(np.array([L / 3]))[0]
    n_torsion = int(basis.torsional.sum())
    assert n_torsion >= 4  # every torsional mode up to f_max = 50.6 Hz
    hand = _closed_form_edge(bridge, 2.25, 6.5, L / 3, speed, load, t, 15, n_torsion)
    assert np.max(np.abs(edge - hand)) < 1e-4 * np.max(np.abs(hand))
    axis = result.modal_displacement @ basis.at(0.0).phi(np.array([L / 3]))[0]
    assert np.max(np.abs(edge)) > 1.1 * np.max(np.abs(axis))


def _no_bounds(grids):
    """Bounds that never let the kernel skip a step or a point."""
    return np.full(len(grids), np.inf), np.full((len(grids), grids[0].shape[1]), np.inf)


@pytest.mark.parametrize("kernel", ["c", "numba"])
def test_the_best_first_deck_maximum_is_the_maximum_over_every_point(kernel, monkeypatch):
    """The kernel skips steps and points whose bound cannot beat the deck maximum so far,
    visiting blocks of steps by their largest bound. With the bounds made infinite it visits
    every step and point of every line: the maxima must be the same, bitwise (an eccentric
    track on a lightly damped two-track deck, edges far out, and a continuous 2-D deck; both
    lines in one pass). The C kernel and its numba twin agree to 1e-12."""
    import trainbridge.envelope as envelope

    if kernel == "c":
        pytest.importorskip("trainbridge._ckernel")
    monkeypatch.setenv("TRAINBRIDGE_KERNEL", kernel)
    speeds = np.arange(140.0, 330.0, 9.0) / 3.6
    decks = [Deck.of(_span(zeta=0.005), track=2.25), Deck.of(_fe(spans=(15.0, 25.0)))]
    got = {}
    for i, deck in enumerate(decks):
        for name in ("hslm-a3", "ice3"):
            train = load_train(name)
            fast = moving_sweep(deck, train, speeds)
            with monkeypatch.context() as m:
                m.setattr(envelope, "line_bounds", _no_bounds)
                every = moving_sweep(deck, train, speeds)
            for key in ("a_deck_max", "a_deck_max_line"):
                if key in every:
                    assert np.array_equal(fast[key], every[key]), (i, name, key)
                    got[(i, name, key)] = fast[key]
    assert got[(0, "hslm-a3", "a_deck_max_line")].shape == (speeds.size, 2)
    other = "numba" if kernel == "c" else "c"
    if other == "c" and importlib.util.find_spec("trainbridge._ckernel") is None:
        return
    monkeypatch.setenv("TRAINBRIDGE_KERNEL", other)
    for (i, name, key), value in got.items():
        ref = moving_sweep(decks[i], load_train(name), speeds)[key]
        np.testing.assert_allclose(value, ref, rtol=1e-12, err_msg=f"{i} {name} {key}")


def test_the_static_twist_of_a_simple_span_under_an_eccentric_load_is_the_hand_formula():
    """A torque T = P e at s on a fork-supported span: theta(x) = T x (L - s) / (GJ L) left
    of s, so the twist over the first 3 m at the gauge is t = s_g 3 P e (L - s) / (GJ L);
    the FE deck's static torsion gives the same."""
    from trainbridge.sections import TwistModel

    p, e, s = 250e3, 2.25, 12.0
    hand = 1.435 * 3.0 * p * e * (L - s) / (GJ * L)
    for bridge in (_span(), _fe()):
        basis = bridge.line_basis(e)
        twist = TwistModel.of(bridge, basis)
        got = p * twist.influence(np.array([s]))[0]
        at0 = int(np.flatnonzero(np.isclose(twist.x, 0.0))[0])
        assert -got[at0] == pytest.approx(hand, rel=1e-9)  # theta(0) = 0 < theta(3 m)


def test_the_dynamic_twist_is_the_static_one_for_a_slow_train():
    """At 5 km/h the fast path's twist extremes are the train's static ones (1e-3)."""
    bridge = _span()
    deck = Deck.of(bridge, track=2.25)
    got = moving_sweep(deck, load_train("hslm-a1"), np.array([5.0 / 3.6]))
    scale = np.abs(got["twist_min_static"]).max()
    assert got["twist_min"][0] == pytest.approx(got["twist_min_static"], abs=1e-3 * scale)
    assert got["twist_max"][0] == pytest.approx(got["twist_max_static"], abs=1e-3 * scale)


# --- the check of a two-track deck


def _write(path: Path, data: dict) -> Path:
    path.write_text(yaml.safe_dump(data))
    return path


def _two_track_check(tmp_path: Path, **edits):
    import trainbridge.eurocode as checks
    from trainbridge.io import to_dataset

    bridge = _write(tmp_path / "deck.yaml", {
        "name": "deck", "length": L, "mass_per_length": M, "bending_stiffness": EI,
        "damping_ratio": 0.01,
        "torsion": {"torsional_stiffness": GJ, "radius_of_gyration": R},
        "cross_section": {"tracks": [-2.25, 2.25], "width": 13.0}})  # fmt: skip
    data = {"bridge": str(bridge), "mass_factor": {"lower": 0.9, "upper": 1.1},
            "track": "ballasted", "line_speed_kmh": 250, "trains": ["hslm-a9"],
            "deck_type": "prestressed_concrete", **edits}  # fmt: skip
    check = checks.load_check(_write(tmp_path / "check.yaml", data))
    envelopes = {(v, t): to_dataset(checks.envelope_job(check, v, t)) for v in check.variants
                 for t in check.train_labels}  # fmt: skip
    return check, envelopes, checks.summary(check, envelopes)


def _hand_twist_line(s: np.ndarray, e: float) -> np.ndarray:
    """The twist over the first 3 m (x = 0) for a unit load at s on a track at e: t =
    s_g (theta(0) - theta(3)) = -s_g e G(3, s) / GJ, G the fork-fork span's Green function."""
    green = np.where(s >= 3.0, 3.0 * (L - s), s * (L - 3.0)) / L
    return -1.435 * e * green / GJ


def test_a_two_track_check_names_the_track_and_the_line_and_checks_the_twist(tmp_path):
    """Each track loaded in turn: the deck row names the loaded track and the outermost line
    where its maximum lies; the twist rows against Table A2.7's t3 (V > 200 km/h) and t_T,
    LM71's twist at the first 3 m equal to LM71 placed by hand on the Green function's twist
    line (1e-3); the twist's NOT CHECKED row gone; the design values hold both tracks'
    LM71 (Table 6.11 as read); a scope row says how each track was loaded."""
    from test_check_signed import _lm71_most_negative

    check, envelopes, rows = _two_track_check(tmp_path)
    deck = next(r for r in rows if r["clause"] == "EN 1990 A2.4.4.2.1(4)P")
    assert "loaded, e = " in deck["criterion"] and "largest on edge_" in deck["criterion"]
    twist = [r for r in rows if r["clause"].startswith("EN 1990 A2.4.4.2.2")]
    assert [r["verdict"] for r in twist] == ["PASS", "PASS", "PASS"]
    assert twist[0]["limit"] == pytest.approx(1.5e-3) and twist[2]["limit"] == pytest.approx(7.5e-3)
    ds = envelopes[("lower", "hslm-a9")]
    s = np.arange(0.0, L + 1e-9, 0.01)
    hand = -_lm71_most_negative(_hand_twist_line(s, 2.25), 0.01, 1.0)  # the larger sign
    at0 = int(np.flatnonzero(np.isclose(ds.twist_point.values, 0.0))[0])
    lm71 = max(float(ds.lm71_twist_max[at0]), -float(ds.lm71_twist_min[at0]))
    assert lm71 == pytest.approx(hand, rel=1e-3)
    assert twist[0]["value"] >= ds.attrs["dynamic_factor"] * lm71 * (1 - 1e-12)
    assert not [r for r in rows if r["verdict"] == "NOT CHECKED" and "twist" in r["criterion"]]
    # the twist figure draws what the rows judge: their values are its curves' maxima (the
    # dynamic curve lacked the rows' (1 + phi''/2))
    from trainbridge.plots.checks import twist_curves

    _, static, dynamic, loads = twist_curves(check, envelopes)
    assert loads == "LM71" and static.max() == pytest.approx(twist[0]["value"], rel=1e-12)
    assert dynamic.max() == pytest.approx(twist[1]["value"], rel=1e-12)
    design = [r for r in rows if r["criterion"].startswith("design bending moment, sagging")]
    assert design and "of the other tracks (2 tracks" in design[0]["criterion"]
    ref = float(ds.lm71_bending_moment_max[design[0]["section"]])
    assert design[0]["limit"] == pytest.approx(2 * ds.attrs["dynamic_factor"] * ref)
    scope = next(r for r in rows if r["criterion"].startswith("the deck carries 2 tracks"))
    assert scope["verdict"] == "INFO" and "each loaded in turn" in scope["criterion"]
    assert "governing_track" in ds and ds.a_deck_max_line.sizes["track"] == 2
    # Figure 6.9's n_T / n0 in each mass variant: both scale as 1 / sqrt(m) (I_m = m r^2)
    ratio = math.sqrt(GJ / IM) / (2 * L) / F1
    decision = rows[0]["criterion"]
    assert f"({ratio:.2f} n0 in each mass variant)" in decision, decision


def test_each_figure_of_a_two_track_check_draws_in_a_fresh_interpreter(tmp_path):
    """The workflow draws each figure in its own process (rule check_figure), where only the
    plotting module is imported: every kind of a two-track check (lines and twist among them)
    must draw from the files alone. The twist figure failed this way (a lazily imported
    module reached as an attribute) while the CLI, which had imported it, drew it."""
    import subprocess
    import sys

    import trainbridge.eurocode as checks
    from trainbridge.io import write_netcdf

    check, envelopes, rows = _two_track_check(tmp_path)
    files = []
    for (variant, train), ds in envelopes.items():
        files.append(tmp_path / "envelopes" / variant / f"{train}.nc")
        write_netcdf(ds, files[-1])
    checks.write_summary(check, rows, tmp_path, envelopes)
    write_netcdf(checks.governing_passage(check, checks.deck_row(rows)), tmp_path / "gov.nc")
    kinds = checks.figure_kinds(check)
    assert {"lines", "twist"} <= set(kinds)
    for kind in kinds:
        out = {e: str(tmp_path / f"{kind}.{e}") for e in ("pdf", "png")}
        code = ("import sys; from trainbridge.plots.checks import draw; "
                f"draw({kind!r}, {str(tmp_path / 'check.yaml')!r}, "
                f"{[str(f) for f in files]!r}, {str(tmp_path / 'summary.csv')!r}, "
                f"{str(tmp_path / 'gov.nc')!r}, {out!r})")  # fmt: skip
        done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
        assert done.returncode == 0, f"{kind}: {done.stderr[-2000:]}"
        assert Path(out["png"]).stat().st_size > 10_000


def test_a_check_files_track_count_must_match_the_bridges(tmp_path):
    from trainbridge.errors import InputError

    with pytest.raises(InputError, match=r"field 'tracks' is 3, but the bridge file's "
                                         r"cross_section.tracks has 2"):  # fmt: skip
        _two_track_check(tmp_path, tracks=3)


def test_a_line_row_with_torsion_columns_is_a_deck_with_torsion(tmp_path):
    """An inventory row with GJ, the radius of gyration, the tracks' eccentricity and the
    width checks as a deck with torsion; a row without them says torsion is not modelled;
    an eccentricity without GJ is one line."""
    from trainbridge.errors import InputError
    from trainbridge.eurocode.line import check_of, read_line

    (tmp_path / "l.yaml").write_text("trains: [hslm-a1]\nline_speed_kmh: 160\n"
                                     "target_speed_kmh: 250\ntracks: 2\n"
                                     "mass_factor: {lower: 0.9, upper: 1.1}\n")  # fmt: skip
    head = (
        "id,chainage_km,spans_m,support,mass_per_length_kg_m,f1_hz,damping,track,"
        "torsional_stiffness_Nm2,radius_of_gyration_m,eccentricity_m,width_m\n"
    )
    (tmp_path / "l.csv").write_text(head + "T1,1,25,simply_supported,24000,5.6,1.0,ballasted,"
                                    "9e10,3.4,2.25,13\nP1,2,25,simply_supported,24000,5.6,1.0,"
                                    "ballasted,,,,\n")  # fmt: skip
    line = read_line(tmp_path / "l.yaml", quiet=True)
    t1, p1 = (check_of(line, r) for r in line.rows)
    assert t1.base_bridge().has_torsion and t1.base_bridge().tracks == (-2.25, 2.25)
    assert [n for n, _ in t1.base_bridge().output_lines][-2:] == ["edge_left", "edge_right"]
    assert any(s.startswith("torsion GJ = 9e+10") for s in t1.simplifications)
    assert "torsion not modelled (a 2-D beam under one centred track)" in p1.simplifications
    (tmp_path / "l.csv").write_text(head + "E1,1,25,simply_supported,24000,5.6,1.0,ballasted,"
                                    ",,2.25,\n")  # fmt: skip
    with pytest.raises(InputError, match=r"line 2: field 'torsional_stiffness_Nm2' is needed"):
        read_line(tmp_path / "l.yaml", quiet=True)
    (tmp_path / "l.csv").write_text(head + "W1,1,25,simply_supported,24000,5.6,1.0,ballasted,"
                                    "9e10,3.4,5.8,13\n")  # fmt: skip
    off = r"line 2: field 'eccentricity_m' must put the tracks' rails on the deck: .* 6.5 m"
    with pytest.raises(InputError, match=off + r", got '5.8'"):
        read_line(tmp_path / "l.yaml", quiet=True)


@pytest.mark.parametrize(("cross", "message"), [
    ({"tracks": [-6.0, 2.0], "width": 11.0},
     r"field 'cross_section.tracks' must lie on the deck: .* \+-5.5 m; the track at -6 m"),
    ({"tracks": [-4.9, 2.0], "width": 11.0}, r"the track at -4.9 m is not"),  # a rail off
    ({"tracks": [-2.0, 2.0], "width": 11.0, "lines": {"parapet": 6.0}},
     r"field 'cross_section.lines' must lie on the deck, .* 'parapet' at \+6 m is not"),
])  # fmt: skip
def test_a_track_or_line_off_the_deck_is_refused(tmp_path, cross, message):
    """A track whose rails, or a named line, lie beyond the deck's edges (+-width/2) is
    refused in one line: the deck acceleration would be read off the deck."""
    from trainbridge.bridges import as_bridge
    from trainbridge.errors import InputError

    data = {"name": "deck", "length": L, "mass_per_length": M, "bending_stiffness": EI,
            "damping_ratio": 0.01, "cross_section": cross,
            "torsion": {"torsional_stiffness": GJ, "radius_of_gyration": R}}  # fmt: skip
    with pytest.raises(InputError, match=message):
        as_bridge(_write(tmp_path / "deck.yaml", data))
    ok = {**cross, "tracks": [-2.0, 2.0], "lines": {"parapet": 5.5}}
    assert as_bridge(_write(tmp_path / "ok.yaml", {**data, "cross_section": ok})).has_torsion


def test_imported_3d_modes_read_from_csv_columns(tmp_path):
    """A CSV with mode_K and mode_K__LINE columns gives the same deck as the NetCDF: the
    built-in beam's modes written on its lines and read back."""
    bridge = _span()
    modes = bridge.deck_modes()
    x = np.linspace(0.0, L, 101)
    cols = {"x": x}
    for k in range(modes.n_modes):
        cols[f"mode_{k + 1}"] = modes.at(0.0).phi(x)[:, k]
        for name, y in (("track_1", -2.25), ("track_2", 2.25), ("edge_left", -6.5),
                        ("edge_right", 6.5)):  # fmt: skip
            cols[f"mode_{k + 1}__{name}"] = modes.at(y).phi(x)[:, k]
    (tmp_path / "m.csv").write_text(
        ",".join(cols)
        + "\n"
        + "\n".join(",".join(f"{c[j]:.17g}" for c in cols.values()) for j in range(x.size))
        + "\n"
    )
    path = _write(tmp_path / "m.yaml", {
        "model": "modes", "file": "m.csv", "frequencies": [float(f) for f in modes.frequencies],
        "normalisation": "mass", "damping_ratio": 0.01, "tracks": ["track_1", "track_2"],
        "lines": {"track_1": -2.25, "track_2": 2.25, "edge_left": -6.5,
                  "edge_right": 6.5}})  # fmt: skip
    from trainbridge.bridges import load_bridge

    imported = load_bridge(path)
    assert imported.is_3d and imported.tracks == (-2.25, 2.25)
    train, speeds = load_train("hslm-a4"), np.arange(200.0, 301.0, 5.0) / 3.6
    got = moving_sweep(Deck.of(imported, track="track_2"), train, speeds)["a_deck_max"]
    ref = moving_sweep(Deck.of(bridge, track=2.25), train, speeds)["a_deck_max"]
    assert got == pytest.approx(ref, rel=2e-3)  # the spline through 101 points


def test_a_twist_between_the_bands_caps_the_permissible_speed(tmp_path):
    """Table A2.7's limit falls with the line speed: a twist of 2 mm over 3 m (above t3 =
    1.5, within t2 = 3.0) allows at most 200 km/h, one of 4 mm (within t1 = 4.5) 120 km/h,
    one of 5 mm none, whatever the dynamic criteria allow."""
    import trainbridge.eurocode as checks
    from trainbridge.eurocode.verdicts import TWIST_CLAUSE, permissible_line_speed

    check, envelopes, rows = _two_track_check(tmp_path, line_speed_kmh=230)
    speeds = checks.permissible_speeds(check, envelopes)
    free = permissible_line_speed(check, rows, speeds)
    for twist, cap in ((2.0e-3, 200.0), (4.0e-3, 120.0), (5.0e-3, math.nan)):
        edited = [{**r, "value": twist} if r["clause"] == TWIST_CLAUSE else r for r in rows]
        got = permissible_line_speed(check, edited, speeds)
        if math.isnan(cap):
            assert math.isnan(got["v_kmh"]) and got["text"] == "none (deck twist)"
        else:
            assert got["v_kmh"] == min(cap, free["v_kmh"]) and "deck twist" in got["by"] + (
                "" if cap < free["v_kmh"] else "deck twist")  # fmt: skip


def test_the_reports_assumptions_follow_the_deck():
    """A deck with torsion's report does not call it a 2-D beam under one track."""
    from trainbridge.bridges.analytic import Bridge as Plain
    from trainbridge.eurocode.htmlreport import assumptions

    torsion = " ".join(assumptions(_span()))
    assert "St Venant torsion" in torsion and "each track loaded in turn" in torsion
    assert "2-D" not in torsion and "one track loaded" not in torsion
    plain = assumptions(Plain(length=L, mass_per_length=M, bending_stiffness=EI,
                              damping_ratio=0.01))  # fmt: skip
    assert "2-D Euler-Bernoulli beam" in plain[0] and "one track loaded" in plain[-1]


def test_the_modes_table_lists_the_torsional_modes():
    """`trainbridge modes` / `info` on a deck with torsion lists every mode a track drives,
    bending and torsion, with the closed-form first torsional frequency."""
    from trainbridge.cli import modes_table

    text = modes_table(_span())
    first = math.sqrt(GJ / IM) / (2 * L)
    assert "kind" in text and f"{first:>10.4f} " in text
    rows = [r.split() for r in text.splitlines() if r.endswith(("bending", "torsion"))]
    assert [r[-1] for r in rows].count("torsion") >= 2 and rows[0][-1] == "bending"
