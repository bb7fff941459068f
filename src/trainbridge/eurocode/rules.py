"""EN 1991-2 and EN 1990 rules of the dynamic check of a railway bridge (SI units).

- EN 1991-2 6.4.4 and Table 6.2: the determinant length L_Phi; 6.4.5.2: the dynamic factors
  Phi2 (carefully maintained track) and Phi3 (standard maintenance);
- EN 1991-2 6.3.2: Load Model 71, four 250 kN axles 1.6 m apart and 80 kN/m beyond 0.8 m on
  both sides, where it acts unfavourably, times the classification factor alpha;
- EN 1991-2 Annex C: phi'', the dynamic increment of track irregularities;
- EN 1991-2 6.4.6.5(3), eqs. (6.15)/(6.16): the dynamic enhancement
  (1 + phi'_dyn + phi''/2) (HSLM or real train) [careful maintenance; + phi'' standard],
  against Phi x alpha x LM71;
- EN 1990 A2.4.4.2.1(4)P: peak deck acceleration <= 3.5 m/s2 (ballasted track) or 5 m/s2
  (direct fastening); EN 1990 A2.4.4.3, Table A2.9: car-body vertical acceleration for
  passenger comfort, 1.0 / 1.3 / 2.0 m/s2 (very good / good / acceptable);
- EN 1991-2 6.4.6.2: speeds from 40 m/s up to the maximum design speed, 1.2 x the maximum
  line speed; resonance speeds v = f_n D / i (D the coach length of the HSLM train,
  Table 6.3);
- EN 1991-2 6.4.4, Figure 6.9 (is a dynamic analysis required?) and Figure 6.10 (the limits
  of the first natural frequency n0 against L); `dynamic_analysis_decision`;
- EN 1990 A2.4.4.2.3(1): the total vertical deflection along a track under LM71 x alpha x
  Phi at most L / 600 (`DEFLECTION_RATIO`);
- the maximum permissible line speed of a criterion (`permissible_line_speed`): the tool's
  reading of 6.4.6.2 backwards, the highest V whose design speeds 40 m/s .. 1.2 V all pass.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from trainbridge.errors import InputError
from trainbridge.modal import ModalBasis
from trainbridge.postprocess import static_influence

#: EN 1990 A2.4.4.2.1(4)P: peak deck acceleration limits (m s-2)
DECK_ACCELERATION_LIMIT = {"ballasted": 3.5, "direct_fastening": 5.0}
#: EN 1990 A2.4.4.3.1, Table A2.9: car-body vertical acceleration b_v (m s-2)
COMFORT_LEVELS = {"very_good": 1.0, "good": 1.3, "acceptable": 2.0}
#: EN 1991-2 Table 6.2, case 5.2 (main girders continuous over n spans; 5.1 is the
#: simply supported girder): L_Phi = k x mean span, at least the largest span
CONTINUOUS_K = {2: 1.2, 3: 1.3, 4: 1.4}
CONTINUOUS_K_MANY = 1.5
#: EN 1991-2 6.3.2(3): the values the classification factor alpha of LM71 may take
CLASSIFICATION_FACTORS = (0.75, 0.83, 0.91, 1.00, 1.10, 1.21, 1.33, 1.46)
#: EN 1991-2 6.3.2(3): LM71
LM71_AXLE_LOAD = 250e3  # N
LM71_AXLE_SPACING = 1.6  # m
LM71_UDL = 80e3  # N/m
LM71_UDL_GAP = 0.8  # m between the outer axles and the distributed load
#: EN 1991-2 6.3.3, Table 6.1: Load Model SW/0 (continuous decks), q_vk on two lengths a
#: with a gap c (values confirmed in two independent public sources, docs/checks.md 7)
SW0_UDL = 133e3  # N/m, q_vk
SW0_LENGTH = 15.0  # m, a
SW0_GAP = 5.3  # m, c
#: EN 1991-2 6.4.6.2(2): the maximum design speed is 1.2 x the maximum line speed
SPEED_FACTOR = 1.2
#: EN 1991-2 6.4.6.2 (speeds to be considered): from 40 m/s up to the maximum design speed
LOWEST_SPEED = 40.0  # m/s
MAINTENANCE = ("careful", "standard")
#: EN 1991-2 6.4.6.1.1 and Table 6.4: HSLM-A for simply supported spans from 7 m; HSLM-B
#: below (as read in two public implementations and the issue; the standard's text was not
#: found)
HSLM_A_MIN_SPAN = 7.0  # m
#: EN 1991-2 Figure 6.9, note (6): at most this line speed (km/h), with n0 inside Figure
#: 6.10's limits, no dynamic analysis is required
STATIC_SPEED_LIMIT = 200.0  # km/h
#: EN 1991-2 Figure 6.10: where its limits are drawn (m)
FREQUENCY_LIMITS_SPAN = (4.0, 100.0)
#: EN 1990 A2.4.4.2.3(1): the deflection limit is the span over this
DEFLECTION_RATIO = 600.0
#: EN 1990 A2.4.4.2.2, Table A2.7: the largest deck twist t over 3 m (mm, at the track
#: gauge) by the line speed V: t1 for V <= 120 km/h, t2 for 120 < V <= 200 km/h, t3 above;
#: the total twist t_T with the track's own (e.g. in a transition curve). Recommended values
#: (nationally determined), as read in secondary sources only (a Danish project page citing
#: DS/EN 1990/A1, a summary of the Belgian annex, a French rail-bridge code; the total twist
#: in the ENV text): docs/checks.md 7
TWIST_LIMITS = {"t1": 4.5, "t2": 3.0, "t3": 1.5}  # mm / 3 m
TOTAL_TWIST_LIMIT = 7.5  # mm / 3 m
TWIST_SPEEDS = (120.0, 200.0)  # km/h, the bands of Table A2.7


def twist_limit(line_speed_kmh: float, limits: dict[str, float] | None = None
                ) -> tuple[float, str]:  # fmt: skip
    """EN 1990 Table A2.7's twist limit (m over 3 m) for a line speed (km/h), and its name
    ('t1', 't2' or 't3'); `limits` in mm (a National Annex's, default the EN's)."""
    limits = limits or TWIST_LIMITS
    name = ("t1" if line_speed_kmh <= TWIST_SPEEDS[0] else
            "t2" if line_speed_kmh <= TWIST_SPEEDS[1] else "t3")  # fmt: skip
    return limits[name] / 1e3, name


def tracks_loaded(n_tracks: int) -> float:
    """How many tracks' LM71 (SW/0) the design values of a deck carrying n tracks hold, EN
    1991-2 6.8.1 and Table 6.11 (groups of loads) as read in a secondary source (a Bane NOR
    reproduction of the table; the EN text was not found): one track; two tracks loaded at
    1.0 (gr21-gr24); three or more, the larger of two at 1.0 and 0.75 on every track
    (gr31)."""
    if n_tracks <= 1:
        return 1.0
    return 2.0 if n_tracks == 2 else max(2.0, 0.75 * n_tracks)


#: EN 1990 6.4.1(1)a, A2.3.1 and Table A2.4(A), set A (EQU): the recommended partial factors
#: of a favourable permanent action and of rail traffic (unfavourable), for the static
#: equilibrium of a bearing (uplift). Read in secondary public sources only: 0.95 in a
#: summary of NBN EN 1990/A1 and in a UK tool citing NA to BS EN 1990 Table NA.A2.4(A)
#: (the Spanish National Annex takes 0.9); 1.45 for rail traffic in that summary and in
#: the Spanish Annex's Table AN.8 [A2.4(A)]. Nationally determined: `national_annex:`
EQU_GAMMA_G_INF = 0.95
EQU_GAMMA_Q = 1.45


def determinant_length(spans: tuple[float, ...] | list[float]) -> float:
    """L_Phi (m), EN 1991-2 Table 6.2: the span of a simply supported deck; for n continuous
    spans k x the mean span (k = 1.2, 1.3, 1.4, 1.5 for n = 2, 3, 4, >= 5), at least the
    largest span."""
    spans = [float(s) for s in spans]
    if not spans or min(spans) <= 0:
        raise InputError("determinant length: spans must be lengths > 0 (m)")
    if len(spans) == 1:
        return spans[0]
    k = CONTINUOUS_K.get(len(spans), CONTINUOUS_K_MANY)
    return max(k * sum(spans) / len(spans), max(spans))


def phi2(l_phi: float) -> float:
    """EN 1991-2 6.4.5.2(2), eq. (6.4), carefully maintained track: 1.44 / (sqrt(L_Phi) - 0.2)
    + 0.82, within [1.00, 1.67]."""
    return min(1.67, max(1.0, 1.44 / (math.sqrt(l_phi) - 0.2) + 0.82))


def phi3(l_phi: float) -> float:
    """EN 1991-2 6.4.5.2(2), eq. (6.5), standard maintenance: 2.16 / (sqrt(L_Phi) - 0.2)
    + 0.73, within [1.00, 2.00]."""
    return min(2.0, max(1.0, 2.16 / (math.sqrt(l_phi) - 0.2) + 0.73))


def dynamic_factor(l_phi: float, maintenance: str = "careful") -> float:
    """Phi2 (careful) or Phi3 (standard)."""
    _maintenance(maintenance)
    return phi2(l_phi) if maintenance == "careful" else phi3(l_phi)


def phi_irregularity(l_phi: float, n0: float, speed: float) -> float:
    """phi'' of EN 1991-2 Annex C, eq. (C.4): (a / 100) [56 exp(-(L_Phi/10)^2)
    + 50 (n0 L_Phi / 80 - 1) exp(-(L_Phi/20)^2)], >= 0, a = v / 22 for v <= 22 m/s else 1;
    n0 the first natural frequency (Hz), speed v in m/s."""
    a = min(1.0, speed / 22.0)
    first = 56.0 * math.exp(-((l_phi / 10.0) ** 2))
    second = 50.0 * (n0 * l_phi / 80.0 - 1.0) * math.exp(-((l_phi / 20.0) ** 2))
    value = (a / 100.0) * (first + second)
    return max(0.0, value)


def irregularity_share(maintenance: str = "careful") -> float:
    """The share of phi'' in EN 1991-2 6.4.6.5(3): 1/2 in eq. (6.15) (careful
    maintenance), 1 in eq. (6.16) (standard)."""
    _maintenance(maintenance)
    return 0.5 if maintenance == "careful" else 1.0


def enhancement_factor(phi_dyn: float, phi_pp: float, maintenance: str = "careful") -> float:
    """EN 1991-2 6.4.6.5(3): 1 + phi'_dyn + phi''/2 (eq. 6.15, careful maintenance) or
    1 + phi'_dyn + phi'' (eq. 6.16, standard)."""
    return 1.0 + phi_dyn + irregularity_share(maintenance) * phi_pp


def lm71_static_deflection(
    basis: ModalBasis, x: float, alpha: float = 1.0, step: float = 0.01
) -> float:
    """Largest static deflection at x (m, downward) under LM71 x alpha (EN 1991-2 6.3.2):
    `lm71_extreme` of the deflection's influence line from the modes."""
    return reference_static_deflection(basis, x, alpha, False, step)[0]


def reference_static_deflection(basis: ModalBasis, x: float, alpha: float, continuous: bool,
                                step: float = 0.01) -> tuple[float, str]:  # fmt: skip
    """Largest static deflection at x (m, downward) under LM71 x alpha, or SW/0 x alpha on
    a continuous deck where larger (`reference_extremes`): (value, 'LM71' or 'SW/0')."""
    grid = np.arange(0.0, basis.length + 0.5 * step, step)
    eta = static_influence(basis, x, grid)[:, None]
    values, which = reference_extremes(eta, step, alpha, continuous)
    return float(values[0]), str(which[0])


def column_interpolator(step: float, values: np.ndarray):
    """np.interp on every column of `values` (n_grid, n_cols) at once, on the grid s_i =
    i step: returns at(x, left, right) -> (x.size, n_cols), column e being np.interp(x, s,
    values[:, e], left[e], right[e]). numpy's formula in its order (slope (y_j+1 - y_j) /
    (s_j+1 - s_j) times (x - s_j), plus y_j; y_j where x is s_j), so bitwise the same
    values (tests/test_eurocode.py compares them); the slopes are found once for every x."""
    grid = np.arange(values.shape[0]) * step
    slope = (values[1:] - values[:-1]) / (grid[1:] - grid[:-1])[:, None]

    def at(x: np.ndarray, left: float | np.ndarray, right: float | np.ndarray) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        j = np.clip(np.searchsorted(grid, x, side="right") - 1, 0, grid.size - 2)
        out = slope[j] * (x - grid[j])[:, None] + values[j]
        on = grid[j] == x  # on a grid point: its value (numpy: no interpolation there)
        out[on] = values[j[on]]
        out[x == grid[-1]] = values[-1]
        out[x < grid[0]] = left
        out[x > grid[-1]] = right
        return out

    return at


#: Effects taken at once by lm71_extreme (bounds its work arrays: on a 100 m deck's 1 cm
#: grid, 64 effects, ~5 MB each).
EXTREME_BLOCK = 64


def lm71_extreme(eta: np.ndarray, step: float, alpha: float = 1.0) -> np.ndarray:
    """Largest value of effects under LM71 x alpha (EN 1991-2 6.3.2(3)) from their
    influence lines eta (n_grid, n_effects) on the deck grid s_i = i step: the four 250 kN
    axles 1.6 m apart placed where they give the most (every grid position of the first
    axle, off the deck included), the 80 kN/m wherever the influence line is positive
    outside [first axle - 0.8 m, last axle + 0.8 m] (where it acts unfavourably). For the
    most negative value, pass -eta."""
    eta = np.asarray(eta, dtype=float)
    grid = np.arange(eta.shape[0]) * step
    positive = np.where(eta > 0, eta, 0.0)
    # cumulative trapezoid of the positive influence: the distributed load's share
    cum = np.concatenate(
        [
            np.zeros((1, eta.shape[1])),
            np.cumsum(0.5 * (positive[1:] + positive[:-1]) * step, axis=0),
        ]
    )
    span = 3 * LM71_AXLE_SPACING
    # the first axle wherever one of the four axles sits on a grid point (the sum of the
    # axles' ordinates is largest with an axle on a kink of the piecewise-linear line);
    # as i step - k 1.6 m, so that an axle at a deck end is at 0 exactly (an arange from
    # -4.8 m drifted to -1e-13 m, off the deck: the support's axle was lost, up to 0.3 %)
    firsts = np.unique(np.concatenate([grid - k * LM71_AXLE_SPACING for k in range(4)]))
    out = np.empty(eta.shape[1])
    for e0 in range(0, eta.shape[1], EXTREME_BLOCK):
        block = slice(e0, e0 + EXTREME_BLOCK)
        ordinate, area = column_interpolator(step, eta[:, block]), cum[:, block]
        under = column_interpolator(step, area)
        axle_eta = -0.0  # the four axles' ordinates summed in order, as ndarray.sum does
        for k in range(4):
            axle_eta = axle_eta + ordinate(firsts + LM71_AXLE_SPACING * k, 0.0, 0.0)
        lo = under(firsts - LM71_UDL_GAP, 0.0, area[-1])
        hi = under(firsts + span + LM71_UDL_GAP, 0.0, area[-1])
        total = LM71_AXLE_LOAD * axle_eta + LM71_UDL * (area[-1] - (hi - lo))
        out[block] = alpha * np.maximum(0.0, total.max(axis=0))
    return out


def sw0_extreme(eta: np.ndarray, step: float, alpha: float = 1.0) -> np.ndarray:
    """Largest value of effects under SW/0 x alpha (EN 1991-2 6.3.3, Table 6.1: q_vk =
    133 kN/m on two lengths a = 15 m, c = 5.3 m apart; alpha as on LM71, 6.3.2(3)) from
    their influence lines eta (n_grid, n_effects) on the deck grid s_i = i step: the whole
    pattern at every grid position of its start, off the deck included (a length beyond a
    deck end loads nothing there, so one length alone is among the positions), neither
    length left off where it relieves (no clause allowing that could be found). For the
    most negative value, pass -eta."""
    eta = np.asarray(eta, dtype=float)
    length = (eta.shape[0] - 1) * step
    grid = np.arange(eta.shape[0]) * step
    cum = np.concatenate([np.zeros((1, eta.shape[1])),
                          np.cumsum(0.5 * (eta[1:] + eta[:-1]) * step, axis=0)])  # fmt: skip
    a, c = SW0_LENGTH, SW0_GAP
    starts = np.arange(-(2 * a + c), length + 0.5 * step, step)
    out = np.empty(eta.shape[1])
    for e in range(eta.shape[1]):

        def at(x, e=e):
            return np.interp(x, grid, cum[:, e], left=0.0, right=cum[-1, e])

        total = at(starts + a) - at(starts) + at(starts + 2 * a + c) - at(starts + a + c)
        out[e] = alpha * SW0_UDL * max(0.0, float(total.max()))
    return out


def reference_extremes(eta: np.ndarray, step: float, alpha: float,
                       continuous: bool) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """The static reference of EN 1991-2 6.4.6.5(3) for effects with influence lines eta
    (n_grid, n_effects): per effect the larger of LM71 x alpha and, on a continuous deck,
    SW/0 x alpha ("LM71 '+' SW/0", 6.3.3); returns (values, 'LM71' or 'SW/0' per
    effect)."""
    lm71 = lm71_extreme(eta, step, alpha)
    if not continuous:
        return lm71, np.full(lm71.shape, "LM71")
    sw0 = sw0_extreme(eta, step, alpha)
    return np.maximum(lm71, sw0), np.where(sw0 > lm71, "SW/0", "LM71")


def frequency_limits(length: float) -> tuple[float, float]:
    """EN 1991-2 Figure 6.10: the (lower, upper) limits of the first natural frequency n0
    (Hz) for L (m), 4 <= L <= 100: upper 94.76 L^-0.748; lower 80 / L for L <= 20 m and
    23.58 L^-0.592 above (the two meet at 20 m: 4.000 and 4.002 Hz)."""
    low, high = FREQUENCY_LIMITS_SPAN
    if not (low <= length <= high):
        raise InputError(f"EN 1991-2 Figure 6.10 gives n0 limits for 4 m <= L <= 100 m, got "
                         f"L = {length:g} m")  # fmt: skip
    upper = 94.76 * length**-0.748
    lower = 80.0 / length if length <= 20.0 else 23.58 * length**-0.592
    return lower, upper


def dynamic_analysis_decision(line_speed_kmh: float, n0: float | list[float], length: float,
                              simply_supported: bool, exemption: bool = True,
                              n_torsion: list[float] | None = None
                              ) -> tuple[bool | None, str]:  # fmt: skip
    """Is a dynamic analysis required (EN 1991-2 6.4.4, Figure 6.9)? -> (required, reason);
    required None where the tool cannot decide (then a dynamic analysis is the safe answer).
    n0: the first bending frequency (Hz) of every mass variant; length L (m) of Figure 6.10;
    n_torsion: a deck with torsion's first torsional frequency (Hz) of every mass variant,
    in the order of n0.
    exemption False (a National Annex's `figure_6_9_exemption: false`): note (6) is not
    applied, a dynamic analysis is required at every speed.

    Only the boxes whose reading was confirmed are followed: note (6) (n0 within Figure
    6.10's limits and a line speed of at most 200 km/h: not required; simply supported
    decks only, as the continuous-bridge branch could not be confirmed: a continuous deck
    is 'required', the safe side), note (7) (n0 above the upper limit: required) and n0
    below the lower limit (outside the limits of Figure 6.10: required, 6.4.4). Above
    200 km/h the flowchart goes on through a simple structure's route (note (1)), the first
    torsional frequency and Annex F's tables of (v / n0)_lim, which this tool neither
    models nor could confirm: 'required'."""
    freqs = [float(f) for f in np.atleast_1d(n0)]
    try:
        lower, upper = frequency_limits(length)
    except InputError:
        return None, (f"L = {length:g} m is outside Figure 6.10 (4 m to 100 m): the flowchart "
                      "cannot be followed; a dynamic analysis is the safe answer")  # fmt: skip
    shown = _frequencies(freqs)
    limits = f"Figure 6.10 at L = {length:g} m: {lower:.3g} to {upper:.3g} Hz"

    def outside(side: list[float]) -> str:  # which n0 (of the mass variants) lie outside
        if " to " not in shown:
            return f"n0 = {shown} Hz is"
        return f"n0 = {shown} Hz over the mass variants, {_frequencies(side)} Hz"

    if max(freqs) > upper:
        return True, (f"{outside([f for f in freqs if f > upper])} above the upper limit "
                      f"({limits}): required, Figure 6.9 note (7)")  # fmt: skip
    if min(freqs) < lower:
        return True, (f"{outside([f for f in freqs if f < lower])} below the lower limit "
                      f"({limits}): outside the limits, required (6.4.4, Figure "
                      "6.9)")  # fmt: skip
    if line_speed_kmh <= STATIC_SPEED_LIMIT and not simply_supported:
        return True, (f"line speed {line_speed_kmh:g} km/h <= {STATIC_SPEED_LIMIT:g} km/h and "
                      f"n0 = {shown} Hz within the limits ({limits}, L read as L_Phi), but a "
                      "continuous deck: Figure 6.9's branch for continuous bridges could "
                      "not be confirmed from a public source, so taken as required (the "
                      "safe side)")  # fmt: skip
    if line_speed_kmh <= STATIC_SPEED_LIMIT and not exemption:
        return True, (f"line speed {line_speed_kmh:g} km/h <= {STATIC_SPEED_LIMIT:g} km/h and "
                      f"n0 = {shown} Hz within the limits ({limits}), but the National Annex "
                      "withdraws Figure 6.9 note (6) (figure_6_9_exemption: false): required "
                      "at every speed")  # fmt: skip
    if line_speed_kmh <= STATIC_SPEED_LIMIT:
        return False, (f"line speed {line_speed_kmh:g} km/h <= {STATIC_SPEED_LIMIT:g} km/h "
                       f"and n0 = {shown} Hz within the limits ({limits}): not required, "
                       "Figure 6.9 note (6); the dynamic analysis below is for "
                       "information")  # fmt: skip
    if n_torsion:
        torsion = _frequencies(n_torsion)
        ratios = sorted({round(t / f, 2) for t, f in zip(n_torsion, freqs, strict=True)})
        return True, (
            f"line speed {line_speed_kmh:g} km/h > {STATIC_SPEED_LIMIT:g} km/h, n0 = "
            f"{shown} Hz within the limits ({limits}): Figure 6.9 then asks for the "
            f"first torsional frequency, here modelled, n_T = {torsion} Hz "
            f"({' to '.join(f'{r:.2f}' for r in ratios)} n0 in each mass variant), and "
            "Annex F's (v / n0)_lim, whose boxes could not be confirmed: taken as required "
            "(the safe side)"
        )
    return True, (f"line speed {line_speed_kmh:g} km/h > {STATIC_SPEED_LIMIT:g} km/h, n0 = "
                  f"{shown} Hz within the limits ({limits}): Figure 6.9 then asks for the "
                  "first torsional frequency and Annex F's (v / n0)_lim, which this tool does "
                  "not evaluate: taken as required (the safe side)")  # fmt: skip


def _frequencies(freqs: list[float]) -> str:
    """Frequencies (Hz) of the mass variants in words: 'a' or 'a to b' (3 digits)."""
    return " to ".join(f"{f:.3g}" for f in sorted({round(f, 6) for f in freqs}))


def exempt_up_to(n0: float | list[float], length: float, simply_supported: bool,
                 exemption: bool = True) -> float:  # fmt: skip
    """The line speed (km/h) up to which EN 1991-2 Figure 6.9 note (6) exempts the deck
    from a dynamic analysis whatever the line speed asked about: STATIC_SPEED_LIMIT where
    n0 (every mass variant) lies within Figure 6.10's limits and the deck is simply
    supported (`dynamic_analysis_decision`'s reading), else NaN (no exemption; NaN too
    where a National Annex withdraws the note, `exemption` False)."""
    required, _ = dynamic_analysis_decision(STATIC_SPEED_LIMIT, n0, length, simply_supported,
                                            exemption)  # fmt: skip
    return STATIC_SPEED_LIMIT if required is False else math.nan


@dataclass(frozen=True)
class NationalAnnex:
    """The nationally determined values a check uses: EN 1990 A2.4.4.2.1(4)P's deck
    acceleration limits (m s-2, by track), EN 1990 Table A2.9's comfort levels b_v
    (m s-2), EN 1991-2 6.4.6.2's factor on the line speed and lowest speed (km/h). The
    defaults are the EN recommended values; a National Annex may set others
    (`national_annex:` of a check or line file)."""

    deck_acceleration_limit: dict[str, float] = field(
        default_factory=lambda: dict(DECK_ACCELERATION_LIMIT)
    )
    comfort_levels: dict[str, float] = field(default_factory=lambda: dict(COMFORT_LEVELS))
    speed_factor: float = SPEED_FACTOR
    lowest_speed_kmh: float = 3.6 * LOWEST_SPEED
    #: EN 1991-2 Figure 6.9 note (6) applied (no dynamic analysis up to 200 km/h for a
    #: simple span with n0 within Figure 6.10's limits); False: a dynamic analysis at every
    #: speed, as an annex that replaces Figure 6.9 may ask (docs/checks.md 8)
    figure_6_9_exemption: bool = True
    #: EN 1990 A2.3.1, Table A2.4(A) (set A, EQU) for the uplift of a bearing: the
    #: favourable permanent action and the rail traffic's factor (EQU_GAMMA_G_INF, EQU_GAMMA_Q)
    equ_gamma_g_inf: float = EQU_GAMMA_G_INF
    equ_gamma_q: float = EQU_GAMMA_Q
    #: EN 1990 Table A2.7's twist limits t1, t2, t3 and the total twist t_T (mm / 3 m)
    twist_limits: dict[str, float] = field(default_factory=lambda: dict(TWIST_LIMITS))
    total_twist_limit: float = TOTAL_TWIST_LIMIT
    name: str = ""  # e.g. which National Annex; '' for the EN recommended values

    def values(self) -> dict[str, float]:
        """Every value by its key in a file (deck_acceleration_limit.ballasted, ...); the
        exemption as 1 (applied) or 0."""
        out = {f"deck_acceleration_limit.{k}": v for k, v in self.deck_acceleration_limit.items()}
        out.update({f"comfort_levels.{k}": v for k, v in self.comfort_levels.items()})
        out.update(speed_factor=self.speed_factor, lowest_speed_kmh=self.lowest_speed_kmh,
                   figure_6_9_exemption=float(self.figure_6_9_exemption),
                   equ_gamma_g_inf=self.equ_gamma_g_inf, equ_gamma_q=self.equ_gamma_q)  # fmt: skip
        out.update({f"twist_limits.{k}": v for k, v in self.twist_limits.items()})
        out["total_twist_limit"] = self.total_twist_limit
        return out

    def differences(self) -> list[tuple[str, float, float]]:
        """(key, value, EN recommended value) of every value that differs from the EN's."""
        en = NationalAnnex().values()
        return [(k, v, en[k]) for k, v in self.values().items() if abs(v - en[k]) > 1e-12]

    def describe(self) -> str:
        """One line for a summary: which values, and each one that is not the EN's."""
        diff = self.differences()
        if not diff:
            return "EN recommended values" + (f" ({self.name})" if self.name else "")
        return (f"{self.name or 'national_annex'}: " + "; ".join(
            f"{k} = {shown(k, v)} (EN recommended {shown(k, e)})" for k, v, e in diff))  # fmt: skip

    def attrs(self) -> dict[str, float | str]:
        """NetCDF attributes: every value (na_<key>) and the annex's name."""
        out: dict[str, float | str] = {f"na_{k.replace('.', '_')}": v
                                       for k, v in self.values().items()}  # fmt: skip
        out["national_annex"] = self.describe()
        return out


def shown(key: str, value: float) -> str:
    """A National Annex value as a file writes it (the exemption as true / false)."""
    if key == "figure_6_9_exemption":
        return "true" if value else "false"
    return f"{value:g}"


#: The fields of `national_annex:` and their units (the check and line files' block)
NATIONAL_ANNEX_FIELDS = {"name": "", "deck_acceleration_limit": "m s-2",
                         "comfort_levels": "m s-2", "speed_factor": "-",
                         "lowest_speed_kmh": "km/h", "figure_6_9_exemption": "true/false",
                         "equ_gamma_g_inf": "-", "equ_gamma_q": "-", "twist_limits": "mm/3m",
                         "total_twist_limit": "mm/3m"}  # fmt: skip


def national_annex_of(data, where: str) -> NationalAnnex:
    """The `national_annex:` block of a check or line file (None: the EN recommended
    values); any value left out keeps the EN's. InputError names the field."""
    from trainbridge._fields import as_number

    if data is None:
        return NationalAnnex()
    field_ = f"{where}: field 'national_annex"
    if not isinstance(data, dict):
        raise InputError(f"{field_}' must be a mapping of {', '.join(NATIONAL_ANNEX_FIELDS)}")
    unknown = sorted(set(data) - set(NATIONAL_ANNEX_FIELDS))
    if unknown:
        raise InputError(f"{field_}.{unknown[0]}' is not known (accepted: "
                         f"{', '.join(NATIONAL_ANNEX_FIELDS)})")  # fmt: skip

    def number(value, key: str, low: float, high: float, unit: str) -> float:
        v = as_number(value)
        if v is None or not (math.isfinite(v) and low < v <= high):
            raise InputError(f"{field_}.{key}' must be a number in ({low:g}, {high:g}] {unit}, "
                             f"got {value!r}")  # fmt: skip
        return float(v)

    def table(key: str, en: dict[str, float], unit: str = "m/s2") -> dict[str, float]:
        given = data.get(key, {})
        if not isinstance(given, dict) or set(given) - set(en):
            raise InputError(f"{field_}.{key}' must map {', '.join(en)} to values in {unit}, got "
                             f"{given!r}")  # fmt: skip
        return {k: number(given.get(k, v), f"{key}.{k}", 0.0, 50.0, unit) for k, v in en.items()}

    comfort = table("comfort_levels", COMFORT_LEVELS)
    if not comfort["very_good"] <= comfort["good"] <= comfort["acceptable"]:
        raise InputError(f"{field_}.comfort_levels' must not decrease from very_good to good "
                         f"to acceptable, got {comfort}")  # fmt: skip
    exemption = data.get("figure_6_9_exemption", True)
    if not isinstance(exemption, bool):
        raise InputError(f"{field_}.figure_6_9_exemption' must be true (EN 1991-2 Figure 6.9 "
                         "note (6) applies) or false (a dynamic analysis at every speed), got "
                         f"{exemption!r}")  # fmt: skip
    return NationalAnnex(
        figure_6_9_exemption=exemption,
        twist_limits=table("twist_limits", TWIST_LIMITS, "mm/3m"),
        total_twist_limit=number(data.get("total_twist_limit", TOTAL_TWIST_LIMIT),
                                 "total_twist_limit", 0.0, 50.0, "mm/3m"),
        equ_gamma_g_inf=number(data.get("equ_gamma_g_inf", EQU_GAMMA_G_INF), "equ_gamma_g_inf",
                               0.0, 1.0, "(a factor on the favourable permanent load)"),
        equ_gamma_q=number(data.get("equ_gamma_q", EQU_GAMMA_Q), "equ_gamma_q", 0.999, 3.0,
                           "(a factor on the rail traffic, >= 1)"),
        deck_acceleration_limit=table("deck_acceleration_limit", DECK_ACCELERATION_LIMIT),
        comfort_levels=comfort,
        speed_factor=number(data.get("speed_factor", SPEED_FACTOR), "speed_factor", 0.999,
                            2.0, "(a factor on the line speed, >= 1)"),
        lowest_speed_kmh=number(data.get("lowest_speed_kmh", 3.6 * LOWEST_SPEED),
                                "lowest_speed_kmh", 0.0, 400.0, "km/h"),
        name=str(data.get("name", "")),
    )  # fmt: skip


#: Time steps per period of the highest frequency a check considers (f_max): the tool's
#: choice (the moving loads' exact recursion has no period error; the vehicle models'
#: Newmark has (w dt)^2 / 12, 3 % at f_max, far less for f1)
STEPS_PER_PERIOD = 10
#: The moving loads' step of each mode in a check (integrator.modal_recursion): exact for
#: the load linear between steps (Newmark's average acceleration left the largest HSLM-A
#: deck acceleration of a 15 m span 0.6 % low at the check's step: docs/performance.md)
CHECK_RECURSION = "exact"
#: A check's moving-load section forces are read also where an axle crosses a section's
#: jump (a shear's), not only at the steps (which left support shears up to 1.4 % low on a
#: 15 m span at the check's step: docs/performance.md)
CHECK_CROSSINGS = True


#: How far the moving loads' envelope peaks, read at the steps (and the section forces also
#: at the crossings), lie below the same passages at a quarter of the step, by the step's
#: samples per period of f_max: (at least this many samples, the deck acceleration's and the
#: section forces' and reactions' largest shortfall in %) over every deck of the example
#: line with at least that many (benchmarks/bench_line_accuracy.py, 2026-12-25: 200 decks,
#: 143 simple spans of 7.5-35 m and 57 continuous decks of 2-3 spans, f1 3.6-20 Hz,
#: 6.6-20 t/m, HSLM-A1-A10 and the ETR500Y, 10.1-33.3 samples a period). Not a bound
#: proven: the largest seen. Measured to 33 samples; more are read as 30.
SAMPLING_SHORTFALL = ((10, 1.96, 2.28), (12, 1.42, 1.29), (15, 0.81, 1.09), (20, 0.53, 0.71),
                      (25, 0.45, 0.57), (30, 0.37, 0.56))  # fmt: skip


#: The refinement window's factor on 1 - cos(pi f_max dt) (refinement_window)
REFINE_WINDOW_FACTOR = 2.0


def refinement_window(f_max: float, dt: float) -> float:
    """The share within which a check's moving-load passage is run again at a quarter of
    the step (decisive_passages: below the deck acceleration's or the twist's limit, of a
    design value; envelope.moving_sweep's refine):
    REFINE_WINDOW_FACTOR x (1 - cos(pi f_max dt)), twice what a sine at f_max (Hz) loses at
    most between two samples dt (s) apart. That loss is not a bound where several modes add
    up at the peak: on the example line's 200 decks the deck acceleration's shortfall
    against a quarter of the step reached 0.83 of it (0.37 % at 33 steps a period, where it
    is 0.44 %; 1.96 % at 10, where it is 4.9 %), hence the factor 2."""
    return REFINE_WINDOW_FACTOR * (1.0 - math.cos(math.pi * min(f_max * dt, 0.5)))


#: The design values a moving-load passage can decide (decisive_passages): the section
#: forces' and the support reactions' extremes of EN 1991-2 6.4.6.5(3)
DESIGN_EFFECTS = ("bending_moment_max", "bending_moment_min", "shear_force_max",
                  "shear_force_min", "support_reaction_max", "support_reaction_min")  # fmt: skip


def decisive_passages(
    out: dict[str, np.ndarray],
    window: float,
    deck_limit: float | None = None,
    references: dict[str, np.ndarray] | None = None,
    share_pp: float = 0.0,
    twist_limit: float | None = None,
    uplift_limit: np.ndarray | None = None,
) -> np.ndarray:
    """The speeds (bool, (speeds,)) of one train's moving-load sweep (envelope.moving_sweep's
    output at the check's step) whose values, were they read up to `window` (a share) low,
    could decide a verdict or a design value; a check runs them again at a finer step:

    - the deck acceleration (EN 1991-2 6.4.6.2) within the window below `deck_limit`
      (m s-2): [(1 - window) limit, limit);
    - a design value of EN 1991-2 6.4.6.5(3) (DESIGN_EFFECTS, per section or support and
      sign): the train's design effect, the dynamic extreme + share_pp x its static one
      (share_pp = phi'' x 1/2 careful, x 1 standard maintenance; on the smallest reaction,
      the uplift's, (1 + share_pp) x the dynamic one), at or above (1 - window) x the larger
      of the train's largest over the speeds and `references[var]` (Phi x alpha x LM71, or
      SW/0 where larger, the same sign as a magnitude; 0 where none): a passage that could
      be its train's largest and beat the static reference. Where Phi x alpha x LM71
      governs by more than the window, no passage is run again (it is the design value);
    - the deck twist (EN 1990 A2.4.4.2.2) x (1 + share_pp) within the window below
      `twist_limit` (m; the smaller of Table A2.7's limit and the total twist's less the
      track's own);
    - the uplift's verdict at a speed (EN 1990 Table A2.4(A), EQU; the permissible speed by
      it): (1 + share_pp) x the smallest dynamic reaction's magnitude within the window
      below `uplift_limit` (N per support, where it lifts off: gamma_G,inf G / gamma_Q less
      the other tracks' lift; inf at an anchored support).

    Errs on the side of running more: the window is a share of the larger value, each
    train against its own largest (not the check's over every train)."""
    low = 1.0 - window
    mask = np.zeros(np.asarray(out["a_deck_max"]).shape[0], dtype=bool)
    for value, limit, reference in _criteria(out, deck_limit, references, share_pp,
                                             twist_limit, uplift_limit):  # fmt: skip
        if limit is not None:  # a verdict at each speed: read low, it could pass wrongly
            mask |= ((value >= low * limit) & (value < limit)).any(axis=1)
        else:  # a design value: the train's largest, where it could beat the reference
            top = _largest(value)
            floor = low * np.maximum(top, reference)
            mask |= ((value >= floor[None, :]) & (value > 0.0)).any(axis=1)
    return mask


def _largest(value: np.ndarray) -> np.ndarray:
    """Per column, the largest finite value over the speeds (-inf where none is)."""
    return np.nanmax(np.where(np.isfinite(value), value, -np.inf), axis=0)


def _criteria(out: dict[str, np.ndarray], deck_limit: float | None,
              references: dict[str, np.ndarray] | None, share_pp: float,
              twist_limit: float | None, uplift_limit: np.ndarray | None):  # fmt: skip
    """What a moving-load sweep's values decide (decisive_passages, peak_targets): per
    criterion (value (speeds, columns), limit (columns) of a verdict at each speed or None,
    reference (columns) of a design value or None), as decisive_passages describes them."""
    a = np.asarray(out["a_deck_max"], float)
    n = a.shape[0]
    if deck_limit is not None:
        yield a.reshape(n, 1), np.array([deck_limit], float), None
    for var, reference in (references or {}).items():
        if var not in out:
            continue
        sign = -1.0 if var.endswith("_min") else 1.0
        dyn = sign * np.asarray(out[var], float).reshape(n, -1)
        if var == "support_reaction_min":
            value = (1.0 + share_pp) * dyn
        else:
            static = np.maximum(0.0, sign * np.asarray(out[f"{var}_static"], float).ravel())
            value = dyn + share_pp * static[None, :]
        yield value, None, np.asarray(reference, float).ravel()
    if twist_limit is not None and "twist_max" in out:
        twist = (1.0 + share_pp) * np.fmax(np.asarray(out["twist_max"], float),
                                           -np.asarray(out["twist_min"], float))  # fmt: skip
        twist = twist.reshape(n, -1)
        yield twist, np.full(twist.shape[1], twist_limit, float), None
    if uplift_limit is not None and "support_reaction_min" in out:
        lift = (1.0 + share_pp) * np.maximum(0.0, -np.asarray(out["support_reaction_min"], float))
        lift = lift.reshape(n, -1)
        yield lift, np.asarray(uplift_limit, float).ravel(), None


#: A check's moving loads run every 1 km/h (checkfile.MOVING_STEP); around each peak of
#: that grid which could decide something, read up to this share low, the speed is searched
#: further (peak_targets, envelope.moving_sweep's peaks): at least this share, more than
#: twice the largest shortfall of the 1 km/h grid against 0.1 km/h measured on the example
#: line's deck acceleration (3.8 % low on a 35 m span of zeta 0.5 %, B0002 with HSLM-A1 near
#: 189.5 km/h; benchmarks/bench_speed_grid.py); more where a lobe can be sharper
#: (speed_window)
SPEED_REFINE_WINDOW = 0.1
#: ... by halving: the peak's neighbours at +-1/2, then +-1/4, +-1/8 of the grid's step, at
#: least; more where a lobe is sharp (speed_levels), up to SPEED_REFINE_MAX_LEVELS (1/128)
SPEED_REFINE_LEVELS = 3
SPEED_REFINE_MAX_LEVELS = 6
#: the window and the halvings take LOBE_MARGIN x lobe_shortfall: the bound measured up to
#: 1.023 x on 23,285 grid peaks of decks built to break it (6 to 40 m, zeta 0.5 to 1 %)
LOBE_MARGIN = 2.0
#: the halvings go on until LOBE_MARGIN x lobe_shortfall at the last half step is at most
#: this share (half the 0.5 % accuracy bar of the deck acceleration and the section forces)
SPEED_RESIDUAL = 0.0025


def lobe_shortfall(offset: np.ndarray | float, speed: np.ndarray | float,
                   zeta: float) -> np.ndarray:  # fmt: skip
    """How far below its top (a share) a resonance lobe is read at `offset` from it in speed
    (the same units as `speed`, the lobe's): 1 - 1 / sqrt(1 + (offset / (zeta speed))^2).
    A mode of damping ratio zeta excited in resonance by a train at speed v (a harmonic of
    v / D at f_n) is detuned by delta = offset / v, and near resonance its steady-state
    amplitude goes as 1 / sqrt(delta^2 + zeta^2): this is the sharpest lobe a mode of that
    damping gives (a finite train's is wider, having had no time to build up). A grid's
    local maximum lies within half its step of the lobe's top. Measured against every
    0.05 km/h on decks built to break it (benchmarks/bench_speed_grid.py --step 0.05): the
    grid's shortfall up to 1.023 x this at its half step."""
    ratio = np.asarray(offset, float) / (zeta * np.asarray(speed, float))
    return 1.0 - 1.0 / np.sqrt(1.0 + ratio**2)


def grid_steps(speeds: np.ndarray) -> np.ndarray:
    """Per speed of a grid (sorted), its step: the larger gap to a neighbour (the top of a
    lobe whose grid maximum is that speed lies within half of it)."""
    speeds = np.asarray(speeds, float)
    if speeds.size < 2:
        return np.zeros(speeds.shape)
    gaps = np.diff(speeds)
    return np.maximum(np.r_[gaps[:1], gaps], np.r_[gaps, gaps[-1:]])


def speed_window(speeds: np.ndarray, zeta: float) -> np.ndarray:
    """Per speed of a check's grid (sorted, any units), how far low (a share) its peaks
    could be read (peak_targets' window): the larger of SPEED_REFINE_WINDOW and LOBE_MARGIN
    x lobe_shortfall at half the grid's step, for the deck's smallest modal damping ratio
    zeta. Errs on the side of searching more (the sharpest lobe the damping allows)."""
    speeds = np.asarray(speeds, float)
    bound = LOBE_MARGIN * lobe_shortfall(0.5 * grid_steps(speeds), speeds, zeta)
    return np.minimum(1.0, np.maximum(SPEED_REFINE_WINDOW, bound))


def speed_levels(speeds: np.ndarray, half_steps: np.ndarray, zeta: float) -> np.ndarray:
    """How many halvings a climb from `speeds` with first half steps `half_steps` (the same
    units) takes: the fewest, from SPEED_REFINE_LEVELS to SPEED_REFINE_MAX_LEVELS, after
    which LOBE_MARGIN x lobe_shortfall at the last half step (the climb ends within it of a
    lobe's top) is at most SPEED_RESIDUAL."""
    speeds, half = np.asarray(speeds, float), np.asarray(half_steps, float)
    levels = np.full(speeds.shape, SPEED_REFINE_MAX_LEVELS, dtype=int)
    for k in range(SPEED_REFINE_MAX_LEVELS, SPEED_REFINE_LEVELS - 1, -1):
        short = LOBE_MARGIN * lobe_shortfall(half / 2.0**k, speeds, zeta)  # within half / 2^k
        levels = np.where(short <= SPEED_RESIDUAL, k, levels)
    return levels


def speed_search(
    zeta: float,
    deck_limit: float | None = None,
    references: dict[str, np.ndarray] | None = None,
    share_pp: float = 0.0,
    twist_limit: float | None = None,
    uplift_limit: np.ndarray | None = None,
) -> tuple:
    """envelope.moving_sweep's peaks for a deck whose smallest modal damping ratio is zeta:
    (targets, levels), peak_targets with the criteria given (decisive_passages' arguments)
    within speed_window of each speed, each climb speed_levels halvings."""

    def targets(out: dict[str, np.ndarray], speeds: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return peak_targets(out, speed_window(speeds, zeta), deck_limit, references, share_pp,
                            twist_limit, uplift_limit)  # fmt: skip

    def levels(speeds: np.ndarray, half_steps: np.ndarray) -> np.ndarray:
        return speed_levels(speeds, half_steps, zeta)

    return targets, levels


def peak_targets(
    out: dict[str, np.ndarray],
    window: float | np.ndarray = SPEED_REFINE_WINDOW,
    deck_limit: float | None = None,
    references: dict[str, np.ndarray] | None = None,
    share_pp: float = 0.0,
    twist_limit: float | None = None,
    uplift_limit: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """What a check searches between the speeds of its grid (EN 1991-2 6.4.6.2: smaller
    steps near resonance; envelope.moving_sweep's peaks): the values (speeds, targets) of
    every quantity decisive_passages judges (the deck acceleration, each design effect of
    EN 1991-2 6.4.6.5(3), the twist, the uplift) and the displacement u_max, with a floor
    per target: a local maximum over the speeds at or above its floor is a peak searched.
    The floor is (1 - window) x the smaller of the limit and the largest value for a
    verdict at each speed (a peak that could reach the limit, or is the criterion's value);
    (1 - window) x the larger of the train's largest and the reference for a design value
    (decisive_passages); (1 - window) x the largest for u_max (the displacement's design
    value and phi'_dyn), and for the deck acceleration where no limit is given. A window
    per speed (speeds,), speed_window's, gives floors per speed (speeds, targets)."""
    low = 1.0 - np.asarray(window, float)
    if low.ndim:  # per speed
        low = low[:, None]
    columns, floors = [], []
    if deck_limit is None:  # no limit given: the deck acceleration's largest
        deck_limit = math.inf
    for value, limit, reference in _criteria(out, deck_limit, references, share_pp,
                                             twist_limit, uplift_limit):  # fmt: skip
        top = _largest(value)
        floors.append(low * (np.minimum(limit, top) if limit is not None
                             else np.maximum(top, reference)))  # fmt: skip
        columns.append(value)
    u = np.asarray(out["u_max"], float).reshape(-1, 1)
    columns.append(u)
    floors.append(low * _largest(u))
    return np.concatenate(columns, axis=1), np.concatenate(floors, axis=-1)


def sampling_shortfall(samples: float) -> tuple[float, float, float]:
    """(the SAMPLING_SHORTFALL row's samples, deck acceleration %, section forces %) for a
    step with `samples` steps a period of f_max: the row of the most samples not above it
    (its decks include every deck with more); below the first row, the first row."""
    found = SAMPLING_SHORTFALL[0]
    for row in SAMPLING_SHORTFALL:
        if samples >= row[0] - 1e-9:
            found = row
    return found


def integration_note(vehicle_model: str | None, dt: float, f_max: float | None = None) -> str:
    """How a check's passages are integrated, in words (its summary and report); with f_max
    (Hz), how often the step samples it and how far the moving loads' peaks read at the
    steps were seen below a four times finer step at that sampling (SAMPLING_SHORTFALL)."""
    note = f"time step {1e3 * dt:.4g} ms"
    if f_max is not None:
        note += f" ({1.0 / (f_max * dt):.3g} steps a period of f_max = {f_max:.4g} Hz)"
    note += ("; moving loads: each mode's exact response to the load taken linear between "
             "steps, the section forces read at every step and where an axle crosses a "
             "section (or a twist point)")  # fmt: skip
    if f_max is not None:
        n, acc, forces = sampling_shortfall(1.0 / (f_max * dt))
        window = 100 * refinement_window(f_max, dt)
        note += (f"; the peaks are read at those instants, not between them: at {n} or more "
                 f"steps a period the example line's 200 decks read the deck acceleration up "
                 f"to {acc:.2f} % and the section forces and reactions up to {forces:.2f} % "
                 "below a step four times finer (the unsafe side; docs/performance.md); a "
                 f"passage is run again at a quarter of the step where, read that much low, "
                 f"it could decide something (within {window:.2g} % = 2 (1 - cos(pi f_max "
                 "dt))): its deck acceleration, deck twist or uplift below the limit, or a "
                 "section force or support reaction within it of its train's largest and of "
                 "Phi x alpha x LM71 (SW/0), i.e. a design value of EN 1991-2 6.4.6.5(3) the "
                 "dynamic effect could govern; a passage whose verdict is still that close "
                 "at the quarter step (the same rule at that step) again at a sixteenth, and "
                 "at a 64th; so "
                 "the verdicts, the permissible speeds and those design values are decided "
                 "there, and a dynamic value read at the step is one that Phi x alpha x LM71 "
                 "governs by more than that"
                 )  # fmt: skip
    if vehicle_model:
        note += f"; vehicle model {vehicle_model}: Newmark's average acceleration"
    return note


def check_time_step(f_max: float, default: float = 1e-3) -> float:
    """The time step (s) of a check: `default` (1 ms), or default / k with the smallest
    whole k that gives at least STEPS_PER_PERIOD steps per period of f_max (Hz), so that
    a short, stiff span (f_max = f3 of a few hundred Hz) is integrated as finely as its
    frequency range asks."""
    k = max(1, math.ceil(default * STEPS_PER_PERIOD * f_max - 1e-9))
    return default / k


def permissible_line_speed(speeds_kmh: np.ndarray, passes: np.ndarray,
                           factor: float = SPEED_FACTOR) -> float:  # fmt: skip
    """The highest line speed V (km/h, on the 1 km/h grid) such that the criterion holds at
    every scanned design speed from 40 m/s up to factor x V (1.2 for the deck, 1 for
    comfort, EN 1991-2 6.4.6.2): up to the last speed before the first failure, so a speed
    between two scanned ones is never assumed to pass. inf where every scanned speed passes
    (the scan's top / factor is then a lower bound: `scan_top`); NaN where even the lowest
    design speed fails."""
    speeds_kmh = np.asarray(speeds_kmh, float)
    passes = np.asarray(passes, bool)
    order = np.argsort(speeds_kmh)
    speeds_kmh, passes = speeds_kmh[order], passes[order]
    if passes.all():
        return math.inf
    first = int(np.argmin(passes))  # the first failing speed
    if first == 0:
        return math.nan
    return math.floor(speeds_kmh[first - 1] / factor + 1e-9)


def resonance_speeds(frequencies: np.ndarray, length: float, orders: int = 4) -> np.ndarray:
    """Predicted resonance speeds v = f_n D / i (m/s) of a regular axle pattern, for every
    frequency f_n (Hz) and i = 1 .. orders; D the regular spacing of the axle groups (m)."""
    f = np.asarray(frequencies, dtype=float)[:, None]
    return np.unique((f * length / np.arange(1, orders + 1)[None, :]).reshape(-1))


def bridge_resonance_speeds(bridge, length: float, orders: int = 4) -> np.ndarray:
    """resonance_speeds (m/s) of every mode of `bridge` up to its cut-off frequency
    (EN 1990 A2.4.4.2.1(4)P), for axle groups `length` m apart."""
    freqs = bridge.frequencies(bridge.default_n_modes())
    return resonance_speeds(freqs[freqs <= bridge.cutoff_frequency * (1 + 1e-12)], length,
                            orders)  # fmt: skip


def speed_grid(
    low: float,
    high: float,
    resonances: np.ndarray | None = None,
    step: float = 5.0,
    fine_step: float = 1.0,
    band: float = 0.05,
) -> np.ndarray:
    """Speeds (km/h) from `low` to `high` every `step` km/h (`high` included), and every
    `fine_step` within +-band of each resonance speed (m/s) in that range."""
    speeds = [np.arange(low, high + 1e-9, step), [high]]
    for v in 3.6 * np.asarray(resonances if resonances is not None else [], dtype=float):
        a, b = max(low, v * (1 - band)), min(high, v * (1 + band))
        if a < b:
            speeds.append(np.arange(math.floor(a), math.ceil(b) + 1e-9, fine_step))
    out = np.unique(np.round(np.concatenate(speeds), 6))
    return out[(out >= low - 1e-9) & (out <= high + 1e-9)]


def design_speeds(
    line_speed_kmh: float,
    resonances: np.ndarray | None = None,
    step: float = 5.0,
    fine_step: float = 1.0,
    band: float = 0.05,
    annex: NationalAnnex | None = None,
) -> np.ndarray:
    """Speeds (km/h) of a check: `speed_grid` from 40 m/s to 1.2 x the maximum line speed
    (EN 1991-2 6.4.6.2; the factor and the lowest speed of `annex`, default the EN's)."""
    annex = annex or NationalAnnex()
    low, high = annex.lowest_speed_kmh, annex.speed_factor * line_speed_kmh
    if not (math.isfinite(line_speed_kmh) and high > low):
        raise InputError(f"'line_speed_kmh' must be above {low / annex.speed_factor:g} km/h "
                         f"(the check runs from {low:g} km/h to {annex.speed_factor:g} x the "
                         f"line speed), got {line_speed_kmh!r}")  # fmt: skip
    return speed_grid(low, high, resonances, step, fine_step, band)


def comfort_level(acceleration: float, levels: dict[str, float] | None = None) -> str:
    """The EN 1990 Table A2.9 level a car-body acceleration (m s-2) reaches (`levels`:
    a National Annex's, default the EN's)."""
    for name, limit in (levels or COMFORT_LEVELS).items():
        if acceleration <= limit:
            return name.replace("_", " ")
    return "below acceptable"


def _maintenance(value: str) -> None:
    if value not in MAINTENANCE:
        raise InputError(f"'track_maintenance' must be one of {', '.join(MAINTENANCE)}, "
                         f"got {value!r}")  # fmt: skip
