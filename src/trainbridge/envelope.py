"""Speed envelopes: the maxima of many passages (trains x speeds x load models) in one call.

For every (model, train, speed) the envelope holds the maxima an engineer checks: u_max
(downward displacement at the first output point, the mid-span of span 1 by default),
a_max (filtered acceleration there), a_deck_max (filtered acceleration anywhere on the deck,
EN 1990 A2.4.4.2.1), daf_u = u_max / u_static and phi_dyn = daf_u - 1 (the phi'_dyn of
EN 1991-2 6.4.6.5(3)), and for the vehicle models car_body_acc_max (vertical, any car).

Two paths give the same numbers (tested to 0.1 %; in practice ~1e-6):

- `newmark`: one full `simulate` passage per speed, through the coupled Newmark kernel:
  every load model; the post-processing of `trainbridge.simulation.passage_record`.
- `fast` (moving loads): a train of constant loads on a linear modal bridge makes every mode
  an independent oscillator driven by G_n(x) = sum_w P_w phi_n(x - o_w), the modal load as a
  function of the front axle's position x. G does not depend on the speed: it is tabulated
  once per train (`modal_load_table`), and each speed only samples it at x = v k dt. The
  sweep runs in one compiled loop (`moving_sweep` of `_ckernel.c`, four speeds at a time in
  the lanes of a vector, or its numba twin speed by speed: the same numbers), each
  mode advanced by two recursions (q and q''): by default Newmark's update as the
  equivalent bilinear map (the coupled kernel's sequence, with its period error), or
  `recursion='exact'`, exact for the load linear between steps (integrator.modal_recursion;
  a check's choice). With `crossings=True` (a check's) the section forces are read also
  where an axle crosses a break of their influence lines (a shear's jump, a moment's or a
  twist's kink), between steps (SweepUnits.crossings). The
  low-pass is the same Butterworth magnitude, applied as second-order sections forward and
  backward instead of in the frequency domain. Trains run on parallel threads (the
  compiled loop releases the GIL).

Vehicle-model sweeps run one speed per thread as well. Timings: benchmarks/bench_envelope.py.
"""

from __future__ import annotations

import math
import os
import sys
import time
import warnings
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from trainbridge import postprocess
from trainbridge.bridges import BridgeBase, as_bridge
from trainbridge.bridges.damping import Damping
from trainbridge.errors import InputError
from trainbridge.integrator import check_recursion
from trainbridge.io import Record
from trainbridge.irregularity import Irregularity, run_in_for
from trainbridge.irregularity import parse as parse_irregularity
from trainbridge.loadmodels import MODELS, assemble
from trainbridge.parameters import DEFAULT_DT, DEFAULT_FREE_TIME, Integration, kmh_to_ms
from trainbridge.sections import (
    GRAVITY,
    REACTION_VARIABLES,
    STATIC_STEP,
    TWIST_VARIABLES,
    SectionModel,
    extremes,
    section_coords,
    shift_add,
    support_coords,
    table_length,
)
from trainbridge.sections import VARIABLES as SECTION_VARIABLES
from trainbridge.signatures import METHODS as ESTIMATES  # DER, LIR: a simple span's first mode
from trainbridge.simulation import check_dt, passage_steps
from trainbridge.track import LoadDistribution, distributed
from trainbridge.trains import AxleTrain, Train, load_train, names, train_label

if TYPE_CHECKING:
    import xarray as xr

    from trainbridge.modal import ModalBasis
    from trainbridge.sections import TwistModel

#: Grid step of the tabulated modal load G(x) (m); the ETR500Y's axle positions are
#: multiples of it, HSLM-A's of its half, the step of the static section-force table.
LOAD_TABLE_STEP = 2 * STATIC_STEP  # 5 mm; the kernel reads the static table at twice x
#: Free vibration appended before the fast path's backward filter pass (s): the filter's
#: memory is a few periods of its cut-off, so the record's end has no edge.
FILTER_TAIL = 0.25
METHODS = ("auto", "fast", "newmark", *ESTIMATES)
VARIABLES = {
    "u_max": ("m", "maximum vertical displacement at the first output point", True),
    "a_max": ("m s-2", "maximum absolute filtered acceleration at the first output point", False),
    "a_deck_max": ("m s-2", "maximum absolute filtered acceleration anywhere on the deck",
                   False),
    "daf_u": ("1", "dynamic amplification factor of the displacement, u_max / u_static", False),
    "phi_dyn": ("1", "dynamic increment phi'_dyn = u_max / u_static - 1, EN 1991-2 6.4.6.5(3)",
                False),
    "car_body_acc_max": ("m s-2", f"maximum absolute car-body vertical acceleration, any car, "
                         f"low-pass {postprocess.CAR_BODY_CUTOFF_HZ:g} Hz", False),
}  # fmt: skip


def parse_speeds(text: str) -> np.ndarray:
    """'START:STOP:STEP' (km/h, stop included) or a comma list of speeds -> speeds (km/h)."""
    where = f"speed range '{text}'"
    try:
        parts = [float(p) for p in text.split(":" if ":" in text else ",")]
    except ValueError:
        raise InputError(f"{where}: expected START:STOP:STEP or a comma list, in km/h") from None
    if ":" not in text:
        return check_speeds(parts, where)
    if len(parts) != 3:
        raise InputError(f"{where}: expected START:STOP:STEP (three numbers, km/h)")
    start, stop, step = parts
    if not all(math.isfinite(p) for p in parts) or step <= 0 or start <= 0:
        raise InputError(f"{where}: START and STEP must be > 0 km/h (START:STOP:STEP)")
    if stop < start:
        raise InputError(f"{where} is empty: STOP is below START (START:STOP:STEP)")
    n = math.floor((stop - start) / step + 1e-9)
    return np.round(start + step * np.arange(n + 1), 9)


def check_speeds(speeds: Sequence[float] | np.ndarray, where: str = "speeds") -> np.ndarray:
    """Speeds (km/h) as a sorted array of unique finite numbers > 0; InputError otherwise."""
    speeds = np.asarray(speeds, dtype=float).reshape(-1)
    if speeds.size == 0:
        raise InputError(f"{where}: no speed given")
    if not np.all(np.isfinite(speeds)) or np.any(speeds <= 0):
        raise InputError(f"{where}: every speed must be a number > 0 (km/h)")
    return np.unique(speeds)


#: A unit load's effect that changes by more than this across a grid point jumps there
#: (N per N: a shear at its section jumps by 1)
JUMP = 0.5
#: ... and its slope changes by more than this share of its largest slope: a kink (a
#: moment at its section, a twist at its two points; a smooth line's slope changes by
#: about STATIC_STEP / span, 1e-4, from point to point)
KINK = 0.01


def breaks(right: np.ndarray, left: np.ndarray, group: np.ndarray) -> np.ndarray:
    """Where a unit load's effects break, (n_grid + 1, n_e) bool, from their values just
    right of each grid point s_i (`right`, A_i) and just left of s_i+1 (`left`, B_i), 0 off
    the deck: a jump, |A_i - B_i-1| > JUMP, or a kink, a change of the slope B_i - A_i
    from one interval to the next above KINK x its largest. An effect whose largest value
    is rounding beside its group's (`group`: one label per effect; a moment at an end
    support, 1e-12 m beside metres) has neither."""
    n_e = right.shape[1]
    pad = np.zeros((1, n_e))
    jump = np.abs(np.vstack([right, pad]) - np.vstack([pad, left])) > JUMP
    slope = np.vstack([pad, left - right, pad])  # intervals -1 .. n_grid
    scale = np.abs(slope).max(axis=0)
    size = np.maximum(np.abs(right).max(axis=0), np.abs(left).max(axis=0))
    largest = np.array([size[group == g].max() for g in group])
    real = (scale > 0) & (size > 1e-6 * largest)
    kink = np.abs(np.diff(slope, axis=0)) > KINK * np.where(real, scale, np.inf)
    return (jump | kink) & real


@dataclass(frozen=True)
class SweepUnits:
    """A unit load's static section forces on the deck grid s_i = i STATIC_STEP, for the
    fast path's per-train tables: the effects the kernel integrates (`keep`: every shear,
    the moments a load can make), padded with zeros to a multiple of four (n_e); per grid
    point, just right of s_i (A) and just left of s_i+1 (B), so that a shear's jump on the
    grid (an axle crossing a section, entering or leaving) is not spread over the interval:
    `raw` (n_grid, 2 n_e), and `corr`, the same less the modes' quasi-static share
    sum_i r_ei phi_i(s) / w_i^2 (the kernel adds sum_i r_ei q_i: the static correction,
    regrouped); `e_modal` (n_e, n) the r_ei."""

    keep: np.ndarray  # (2 n_sec + n_internal,) bool, moments, shears, internal reactions
    n_kept: int
    e_modal: np.ndarray
    raw: np.ndarray
    corr: np.ndarray
    #: per support: (section, sign) where its reaction is a shear (an end support: R_1 =
    #: V(0+), R_n = -V(L-)), or (-1, k) for the k-th internal reaction effect
    reactions: tuple[tuple[int, int], ...] = ()
    #: the twist points (TwistModel), last among the effects (0: none)
    n_twist: int = 0
    #: where a unit load's effect breaks, jumps (a shear at its section) or kinks (a
    #: moment at its section, a twist at its points): grid indices i (0 .. n_grid) and
    #: effects (`crossings`)
    break_index: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    break_effect: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))

    @classmethod
    def of(cls, sec: SectionModel, basis: ModalBasis, twist: TwistModel | None = None
           ) -> SweepUnits:  # fmt: skip
        """Effects: the sections' moments and shears, then the internal supports'
        reactions (the jump of the shear, SectionModel.reaction_weights), then the deck
        twist at its points (a deck with torsion); an end support's reaction is its shear,
        read from that effect with its sign."""
        all_weights = sec.reaction_weights
        n_sec = sec.sections.size
        reactions, internal = [], []
        for j, row in enumerate(all_weights):
            at = np.flatnonzero(row)
            if at.size == 1:  # an end support: the shear there, signed
                reactions.append((int(at[0]), int(row[at[0]])))
            else:
                reactions.append((-1, len(internal)))
                internal.append(j)
        weights = all_weights[internal]
        n_twist = 0 if twist is None else twist.size
        keep = np.concatenate([~sec.moment_free, np.ones(n_sec + weights.shape[0] + n_twist,
                                                         dtype=bool)])  # fmt: skip
        parts = [sec.modal_moment, sec.modal_shear, weights @ sec.modal_shear]
        if twist is not None:
            parts.append(twist.modal)
        r = np.concatenate(parts)[keep]  # (n_kept, n)
        n_kept = r.shape[0]
        e_modal = np.pad(r, ((0, -n_kept % 4), (0, 0)))  # four at a time
        n_e = e_modal.shape[0]
        fold = e_modal * sec.inv_omega2[None, :]
        half = STATIC_STEP
        grid, sides = sec.sides(half)
        raw, corr = np.zeros((grid.size, 2 * n_e)), np.zeros((grid.size, 2 * n_e))
        twists = None if twist is None else twist.influence(grid)  # continuous: one side
        for c, at in enumerate((grid, grid + half)):
            effects = [sides[c], sides[c][:, n_sec:] @ weights.T]
            if twists is not None:
                effects.append(twists if c == 0 else np.vstack([twists[1:], twists[-1:]]))
            raw[:, c * n_e : c * n_e + n_kept] = np.concatenate(effects, axis=1)[:, keep]
            corr[:, c * n_e : (c + 1) * n_e] = raw[:, c * n_e : (c + 1) * n_e] - (
                basis.phi(at) @ fold.T)  # fmt: skip
        kinds = np.repeat(np.arange(4), [n_sec, n_sec, weights.shape[0], n_twist])
        group = np.concatenate([kinds[keep], np.full(n_e - n_kept, 4)])  # padding: 4
        index, effect = np.nonzero(breaks(raw[:, :n_e], raw[:, n_e:], group))
        return cls(keep, n_kept, e_modal, raw, corr, tuple(reactions), n_twist,
                   index.astype(np.int64), effect.astype(np.int64))  # fmt: skip

    def crossings(self, axle_offset: np.ndarray, n_rows: int) -> tuple[np.ndarray, np.ndarray]:
        """The rows of a train's table (front axle at row j STATIC_STEP) where an axle
        crosses a break of an effect (`break_index`; an axle between two grid points at
        both), sorted, and the effects: what the kernel reads at the crossing itself."""
        pos = np.asarray(axle_offset, float) / STATIC_STEP
        jw = np.floor(pos + 1e-9).astype(np.int64)
        jw = np.unique(np.concatenate([jw, jw[pos - jw > 1e-9] + 1]))
        rows = (jw[:, None] + self.break_index[None, :]).reshape(-1)
        effects = np.broadcast_to(self.break_effect,
                                  (jw.size, self.break_effect.size)).reshape(-1)  # fmt: skip
        inside = (rows >= 0) & (rows + 1 < n_rows)
        n_e = self.e_modal.shape[0]
        key = np.unique(rows[inside] * n_e + effects[inside])  # sorted by row, no repeats
        return key // n_e, key % n_e

    def reaction_extremes(self, hi: np.ndarray, lo: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Every support's largest and smallest reaction (..., n_sup) from the placed
        effects' largest (hi) and smallest (lo) values (..., 2 n_sec + n_internal)."""
        n_sec = (self.keep.size - self.n_twist - sum(1 for s, _ in self.reactions if s < 0)) // 2
        r_hi, r_lo = [], []
        for s, k in self.reactions:
            if s >= 0:  # the shear at section s times k = +-1
                v_hi, v_lo = hi[..., n_sec + s], lo[..., n_sec + s]
                r_hi.append(v_hi if k > 0 else -v_lo)
                r_lo.append(v_lo if k > 0 else -v_hi)
            else:
                r_hi.append(hi[..., 2 * n_sec + k])
                r_lo.append(lo[..., 2 * n_sec + k])
        return np.stack(r_hi, axis=-1), np.stack(r_lo, axis=-1)

    def train_table(self, axle_offset: np.ndarray, axle_load: np.ndarray,
                    n_rows: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:  # fmt: skip
        """The train's table for the kernel (n_rows, 2 n_e, float32: corr shifted to every
        axle, as sections.shift_add) and the largest and smallest raw static value of each
        effect (n_e) over both sides of every grid point."""
        from trainbridge.integrator import static_table

        table, hi, lo = static_table(self.raw, self.corr, axle_offset, axle_load, STATIC_STEP,
                                     n_rows)  # fmt: skip
        n_e = self.e_modal.shape[0]
        return table, np.maximum(hi[:n_e], hi[n_e:]), np.minimum(lo[:n_e], lo[n_e:])


@dataclass(frozen=True)
class Deck:
    """What an envelope needs of a bridge: its modal basis, where the maxima are sought and
    (where the bridge has a bending stiffness) the sections of its section forces."""

    bridge: BridgeBase
    basis: ModalBasis
    phi_out: np.ndarray  # (n,) at the first output point
    phi_grid: np.ndarray  # (n_grid, n) on the deck grid
    cutoff: float  # Hz, the top of the frequency range f_max
    corner: float  # Hz, the low-pass corner (bridge.filter_corner)
    sections: SectionModel | None = None
    #: a deck with torsion, loaded on one track: the track's eccentricity (m), and the
    #: outermost lines across the deck (name, y) with their shapes on the deck grid. The
    #: acceleration on a line at y is a_w(x) + y a_theta(x), whose modulus is convex in y:
    #: the maximum over the deck is on one of the two outermost lines (the edges), so
    #: phi_grid stacks those two
    track: float = 0.0
    lines: tuple[tuple[str, float], ...] = ()
    line_grids: tuple[np.ndarray, ...] = ()
    #: the twist effects (trainbridge.sections.TwistModel) of a deck with torsion
    twist: TwistModel | None = None

    @cached_property
    def sweep_units(self) -> SweepUnits | None:
        """The fast path's unit tables of the section forces (built on first use: a deck
        for vehicle models never needs them)."""
        if self.sections is None:
            return None
        return SweepUnits.of(self.sections, self.basis, self.twist)

    @classmethod
    def of(cls, bridge: BridgeBase, zeta: float | None = None, n_modes: int | None = None,
           sections: bool | Sequence[float] = True, track: float | None = None):  # fmt: skip
        """The deck of `bridge` (damping ratio zeta, n_modes modes; None: the bridge's);
        sections: True (the default sections), extra positions (m) or False (none);
        track: on a deck with torsion, the eccentricity (m) of the loaded track (its
        bending and torsion modes, every output line; None: the axis, bending only)."""
        if zeta is not None:
            bridge = bridge.with_damping_ratio(zeta)
        if track is not None and bridge.is_3d:
            load, lines = bridge.line_bases(track, n_modes)
            return cls.on(bridge, load, sections, lines, track)
        return cls.on(bridge, bridge.basis(n_modes or bridge.default_n_modes()), sections)

    @classmethod
    def on(cls, bridge: BridgeBase, basis: ModalBasis, sections: bool | Sequence[float] = True,
           lines: tuple | None = None, track=0.0):  # fmt: skip
        """The deck of `bridge` with a basis already made (e.g. a resolved Case's); for a
        loaded track of a 3-D deck, `lines`: ((name, y, basis) of every line the response is
        read on, bridge.line_bases) and the track's key."""
        from trainbridge.modal import LineBasis
        from trainbridge.sections import TwistModel

        model = twist = None
        if sections is not False and bridge.has_statics:
            extra = () if sections is True else tuple(float(x) for x in sections)
            model = SectionModel.of(bridge, basis, extra)
        grid = bridge.deck_grid()
        if not lines:
            return cls(bridge, basis, basis.phi(bridge.outputs[:1])[0],
                       np.ascontiguousarray(basis.phi(grid)),
                       bridge.cutoff_frequency, bridge.filter_corner, model)  # fmt: skip
        grids = tuple(np.ascontiguousarray(b.phi(grid)) for _, _, b in lines)
        if model is not None and isinstance(basis, LineBasis):
            twist = TwistModel.of(bridge, basis)
        return cls(bridge, basis, basis.phi(bridge.outputs[:1])[0],
                   np.ascontiguousarray(np.concatenate(grids)), bridge.cutoff_frequency,
                   bridge.filter_corner, model, track, tuple((n, y) for n, y, _ in lines),
                   grids, twist)  # fmt: skip


def modal_load_table(
    basis: ModalBasis, axle_offset: np.ndarray, axle_load: np.ndarray, dx: float
) -> np.ndarray:
    """G_n(x_j) = sum_w P_w phi_n(x_j - o_w) (N kg^-1/2) at x_j = j dx, j = 0 .. until the
    last axle has left the deck; shape (n_x, n). An axle between grid points is shared
    between its two neighbours (linear interpolation of phi, error O(dx^2))."""
    n_span = math.floor(basis.length / dx + 1e-9)
    phi = basis.phi(np.arange(n_span + 1) * dx)  # (n_span + 1, n)
    return shift_add(phi, axle_offset, axle_load, dx,
                     table_length(axle_offset, basis.length, dx))  # fmt: skip


def line_bounds(grids: Sequence[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """The bounds of the kernel's best-first search of the deck maximum, per line (each
    grid (n_points, n) the modes on its points): max_p |phi_p| (n_lines) and max_p |phi_pi|
    (n_lines, n), raised by 1e-12 to cover rounding, so that min(bound |a|, peak . |a|) is
    never below |phi_p . a| at any point of the line."""
    bound = np.array([np.sqrt((g**2).sum(axis=1)).max() for g in grids]) * (1 + 1e-12)
    peak = np.stack([np.abs(g).max(axis=0) for g in grids]) * (1 + 1e-12)
    return bound, np.ascontiguousarray(peak)


def block_modes(e_modal: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per block of four effects (the kernel's section sums), the modes with a coefficient
    other than an exact zero in the block, ascending: (block_ptr (n_e / 4 + 1,),
    block_mode), CSR-style. Skipping an exact zero leaves every sum bitwise the same."""
    used = (e_modal.reshape(-1, 4, e_modal.shape[1]) != 0).any(axis=1)  # (blocks, n)
    ptr = np.concatenate([[0], np.cumsum(used.sum(axis=1))]).astype(np.int64)
    return ptr, np.nonzero(used)[1].astype(np.int64)


#: A passage that could decide something runs again at a step REFINE_STEPS times finer
#: (moving_sweep's refine), and again while it still could at that step, down to
#: dt / REFINE_STEPS ** REFINE_LEVELS (a function's refine; a (limit, window) one level)
REFINE_STEPS = 4
REFINE_LEVELS = 3
#: moving_sweep's refine: (limit in m s-2, window share), or refine(out, step) -> speeds
Refine = tuple[float, float] | Callable[[dict[str, np.ndarray], float], np.ndarray]
#: moving_sweep's peaks: (targets, levels), targets(out, speeds) -> (values (speeds,
#: targets), floors (targets,) or per speed (speeds, targets)); each peak searched by
#: halving `levels` times, or levels(speeds, half steps) -> per climb from those speeds
Peaks = tuple[Callable[[dict[str, np.ndarray], np.ndarray], tuple[np.ndarray, np.ndarray]],
              int | Callable[[np.ndarray, np.ndarray], np.ndarray]]  # fmt: skip


def moving_sweep(
    deck: Deck,
    train: Train | AxleTrain,
    speeds: np.ndarray,
    dt: float = DEFAULT_DT,
    free_time: float = DEFAULT_FREE_TIME,
    recursion: str = "newmark",
    crossings: bool = False,
    refine: Refine | None = None,
    peaks: Peaks | None = None,
) -> dict[str, np.ndarray]:
    """The fast path: u_max, a_max, a_deck_max (arrays over `speeds`, m/s) of `train` as
    moving loads, every speed in one compiled loop (module docstring); with the deck's
    sections also the section-force extremes (speeds x sections, sections.VARIABLES).
    recursion: each mode's step (integrator.modal_recursion): 'newmark' (the coupled
    kernel's sequence) or 'exact' (exact for the load linear between steps); crossings:
    the section forces also read where an axle crosses a break of their influence lines
    (SweepUnits.crossings; else at the steps only, as the coupled kernel).

    refine: the passages run again at dt / REFINE_STEPS on the same tables, all of that
    speed's values the finer passage's (the train's static extremes are the same at any
    step), with `passage_dt` (s) giving each speed's step: (limit in m s-2, window share),
    every passage whose deck acceleration lies in [(1 - window) limit, limit); or a
    function of this function's output and a step, refine(out, step), giving the speeds
    (bool, (speeds,)) that, read at that step, could decide something (a check's:
    jobs.decisive, rules.decisive_passages): those at dt run again at dt / REFINE_STEPS,
    those of them it still picks at that step again, down to REFINE_LEVELS times. The
    peaks read at the steps lie below the passage's (a sampled peak): what they decide,
    they decide at the finer step.

    peaks: the speeds searched between those given (a check's: jobs.peak_search,
    rules.peak_targets), (targets, levels): targets(out, speeds) gives values (speeds,
    targets) and a floor per target (or per speed and target); every local maximum of a
    target over the speeds at or above its floor is climbed by halving (its better
    neighbour at +-1/2 of the speeds' step, then +-1/4, `levels` times, or levels(speeds,
    half steps) times for the climbs from those speeds, within the speeds' range), and the
    best speed each climb ends on is added (the
    probes on the way are not kept): `speed` (m/s) gives the speeds of the output, sorted,
    `peak_speed` (bool) the ones added, `peak_probes` the passages the search ran. Then
    the refine."""
    from trainbridge.integrator import kernel_name, modal_recursion

    basis = deck.basis
    check_dt(dt, deck.bridge)
    offsets, loads = np.asarray(train.axle_offsets, float), np.asarray(train.axle_loads, float)
    speeds = np.asarray(speeds, dtype=float)
    # the lines the deck maximum is sought on, in one pass: a deck with torsion's two
    # outermost lines (Deck.lines; phi_grid stacks them), or the deck grid
    grids = deck.line_grids or (deck.phi_grid,)
    bound, peak = line_bounds(grids)
    phi_out = np.ascontiguousarray(deck.phi_out, dtype=float)
    sec, units = deck.sections, deck.sweep_units
    # tables with one row per front-axle position: G (the modal loads) every dx; and, every
    # dx / 2 (a grid that holds every HSLM-A axle), the section forces' static part less
    # the modes' quasi-static share (SweepUnits), each built from a unit load's (they are
    # linear)
    dx = LOAD_TABLE_STEP
    n_x = table_length(offsets, basis.length, dx)
    table = modal_load_table(basis, offsets, loads, dx)
    ev_row = ev_eff = np.zeros(0, np.int64)
    if units is None:
        e_modal, e_table = np.zeros((0, basis.n_modes)), np.zeros((2 * n_x, 0), np.float32)
    else:
        e_modal = units.e_modal
        e_table, hi, lo = units.train_table(offsets, loads, 2 * n_x)
        if crossings:
            ev_row, ev_eff = units.crossings(offsets, 2 * n_x)
    if kernel_name() == "c":
        from trainbridge.integrator import _moving_sweep_c as sweep
    else:
        from trainbridge._numba_kernel import _moving_sweep as sweep
    table, e_modal_t = np.ascontiguousarray(table), np.ascontiguousarray(e_modal.T)
    blocks = block_modes(e_modal)

    def run(v: np.ndarray, step: float) -> list[np.ndarray]:
        """The kernel over speeds v (m/s) at the step: u_max, a_max, a_deck (speed, line),
        the kept effects' largest and smallest values (speed, effect)."""
        steps = np.array([passage_steps(offsets, basis.length, s, step, free_time) for s in v],
                         dtype=np.int64)  # fmt: skip
        n_tail = round(max(FILTER_TAIL, 8.0 / deck.cutoff) / step)
        sos = postprocess.butterworth_sos(deck.corner, 1.0 / step)
        scratch = np.zeros((int(steps.max()) + n_tail + 1, basis.n_modes))
        coef = modal_recursion(basis.omega, basis.zeta, float(step), recursion)
        return list(sweep(float(step), coef, dx, table, v, steps, int(n_tail), phi_out,
                          deck.phi_grid, bound, peak, sos, scratch, e_table, e_modal_t,
                          *blocks, ev_row, ev_eff))  # fmt: skip

    def collect(raw: list[np.ndarray]) -> dict[str, np.ndarray]:
        """The kernel's arrays as this function's output."""
        u_max, a_max, a_deck, kept_max, kept_min = raw
        out = {"u_max": u_max, "a_max": a_max, "a_deck_max": a_deck.max(axis=1)}
        if len(grids) > 1:  # a deck with torsion: each outermost line's
            out["a_deck_max_line"] = a_deck
        if sec is None:
            return out
        n_sec, keep, n_kept = sec.sections.size, units.keep, units.n_kept

        def placed(values: np.ndarray) -> np.ndarray:  # 0 where no effect is integrated
            full = np.zeros((*values.shape[:-1], keep.size))
            full[..., keep] = values[..., :n_kept]
            return full

        # extremes over the kernel's largest and smallest values, and the static ones
        n2, n_t = 2 * n_sec, units.n_twist
        for suffix, top, bottom in (("", kept_max, kept_min), ("_static", hi, lo)):
            top, bottom = placed(top), placed(bottom)
            both = np.stack([top, bottom])
            reaction = np.stack(units.reaction_extremes(top, bottom))
            peaks = extremes(both[..., :n_sec], both[..., n_sec:n2], reaction)
            out.update({f"{k}{suffix}": v for k, v in peaks.items()})
            if n_t:
                out[f"twist_max{suffix}"] = np.maximum(top[..., keep.size - n_t :], 0.0)
                out[f"twist_min{suffix}"] = np.minimum(bottom[..., keep.size - n_t :], 0.0)
        return out

    raw = run(speeds, dt)
    added, probes = np.zeros(speeds.shape, dtype=bool), 0
    if peaks is not None:
        speeds, raw, added, probes = _climb_peaks(speeds, raw, lambda v: run(v, dt), collect,
                                                  peaks)  # fmt: skip
    out = collect(raw)
    if refine is not None:
        out = _refine_steps(out, raw, speeds, dt, refine, run, collect)
    if peaks is not None:
        out.update(speed=speeds, peak_speed=added, peak_probes=probes)
    return out


def _refine_steps(out: dict[str, np.ndarray], raw: list[np.ndarray], speeds: np.ndarray,
                  dt: float, refine: Refine, run: Callable,
                  collect: Callable) -> dict[str, np.ndarray]:  # fmt: skip
    """moving_sweep's refine: the passages it picks run again at finer steps, their rows of
    the kernel's arrays `raw` replaced; the output of the whole, with `passage_dt`.
    run(speeds, step) -> the kernel's arrays, collect(arrays) -> the sweep's output."""
    if callable(refine):
        pick, levels = refine, REFINE_LEVELS
    else:  # the deck acceleration near its limit, one level
        limit, window = refine
        levels = 1

        def pick(out: dict[str, np.ndarray], _step: float) -> np.ndarray:
            a = out["a_deck_max"]
            return (a >= (1.0 - window) * limit) & (a < limit)

    passage_dt = np.full(speeds.shape, dt)
    step = dt
    for _ in range(levels):
        near = np.asarray(pick(out, step), dtype=bool)
        near = np.flatnonzero(near & (passage_dt == step))  # those at this level
        if not near.size:
            break
        step = step / REFINE_STEPS
        for whole, fine in zip(raw, run(speeds[near], step), strict=True):
            whole[near] = fine
        passage_dt[near] = step
        out = collect(raw)
    out["passage_dt"] = passage_dt
    return out


def _climb_peaks(speeds: np.ndarray, raw: list[np.ndarray], run: Callable, collect: Callable,
                 peaks: Peaks) -> tuple[np.ndarray, list[np.ndarray], np.ndarray, int]:  # fmt: skip
    """moving_sweep's peak search: (the speeds with the peaks found added, sorted; the
    kernel's arrays for them; which were added; how many passages the search ran).
    run(speeds) -> the kernel's arrays, collect(arrays) -> the sweep's output."""
    order = np.argsort(speeds)
    speeds, raw = speeds[order], [r[order] for r in raw]
    targets, levels = peaks
    values, floors = targets(collect(raw), speeds)
    values = np.asarray(values, float)
    lo, hi = speeds[0], speeds[-1]
    climbs = []  # [target, speed, value, half step, halvings left]
    finite = np.where(np.isfinite(values), values, -np.inf)
    left = np.vstack([np.full((1, values.shape[1]), -np.inf), finite[:-1]])
    right = np.vstack([finite[1:], np.full((1, values.shape[1]), -np.inf)])
    gaps = np.diff(speeds)
    tops = (finite >= left) & (finite >= right) & (finite > 0.0)
    floors = np.asarray(floors, float)
    tops &= finite >= (floors if floors.ndim == 2 else floors[None, :])
    for i, t in zip(*np.nonzero(tops), strict=True):
        gap = min(gaps[i - 1] if i > 0 else np.inf, gaps[i] if i < gaps.size else np.inf)
        if np.isfinite(gap):
            climbs.append([int(t), float(speeds[i]), float(finite[i, t]), 0.5 * gap, 0])
    if not climbs:
        return speeds, raw, np.zeros(speeds.shape, dtype=bool), 0
    starts = np.array([[c[1], c[3]] for c in climbs])
    counts = levels(starts[:, 0], starts[:, 1]) if callable(levels) else np.full(
        len(climbs), levels)  # fmt: skip
    for c, n in zip(climbs, np.asarray(counts, int), strict=True):
        c[4] = int(n)
    key = {round(float(v), 9): None for v in speeds}  # speed -> (level, row) of a probe
    probes: list[tuple[list[np.ndarray], np.ndarray]] = []
    for _ in range(max(c[4] for c in climbs)):
        climbs_on = [c for c in climbs if c[4] > 0]
        new = sorted({round(c[1] + d * c[3], 9) for c in climbs_on for d in (-1.0, 1.0)
                      if lo <= c[1] + d * c[3] <= hi} - key.keys())  # fmt: skip
        if new:
            part = run(np.array(new))
            part_values = np.asarray(targets(collect(part), np.array(new))[0], float)
            for j, v in enumerate(new):
                key[v] = (len(probes), j)
            probes.append((part, part_values))
        for c in climbs_on:
            t, best, _, half, _ = c
            for d in (-1.0, 1.0):
                at = key.get(round(best + d * half, 9))
                if at is not None:  # a probe (a speed given is where the climb started)
                    got = probes[at[0]][1][at[1], t]
                    if np.isfinite(got) and got > c[2]:
                        c[1], c[2] = round(best + d * half, 9), float(got)
            c[3], c[4] = 0.5 * half, c[4] - 1
    ends = sorted({c[1] for c in climbs if key.get(round(c[1], 9)) is not None})
    n_probes = sum(part[1].shape[0] for part in probes)
    if not ends:
        return speeds, raw, np.zeros(speeds.shape, dtype=bool), n_probes
    rows = [key[v] for v in ends]
    extra = [np.stack([probes[lv][0][k][j] for lv, j in rows]) for k in range(len(raw))]
    speeds = np.concatenate([speeds, np.array(ends)])
    added = np.concatenate([np.zeros(speeds.size - len(ends), bool), np.ones(len(ends), bool)])
    raw = [np.concatenate([r, x]) for r, x in zip(raw, extra, strict=True)]
    order = np.argsort(speeds, kind="stable")
    return speeds[order], [r[order] for r in raw], added[order], n_probes


def newmark_sweep(
    deck: Deck,
    train: Train | AxleTrain,
    speeds: np.ndarray,
    model: str,
    dt: float = DEFAULT_DT,
    free_time: float = DEFAULT_FREE_TIME,
    progress: Callable[[int], None] | None = None,
    threads: int | None = None,
    distribution: LoadDistribution | None = None,
    irregularity: Irregularity | None = None,
    run_in: float = 0.0,
) -> dict[str, np.ndarray]:
    """One coupled Newmark passage per speed (m/s; any load model): the maxima of each, with
    the post-processing of `simulation.passage_record` (the same numbers as `simulate`);
    `distribution`: the wheels reach the deck through its kernel (trainbridge.track);
    `irregularity`, `run_in`: the rail profile and the start before the deck.
    Speeds run `threads` at a time (default: every core; the compiled kernel and the FFTs
    release the GIL)."""
    from trainbridge.simulation import (
        Case,
        car_body_peak,
        integrate,
        passage_maxima,
        section_histories,  # fmt: skip
    )

    system = assemble(model, train)
    phi_out = deck.phi_out[None, :]
    sec = deck.sections
    settings = Integration(dt=dt, free_time=free_time,
                           vehicle_dofs=system.body_readout is not None,
                           contact_forces=sec is not None)  # fmt: skip

    def one(speed: float) -> dict[str, float | np.ndarray]:
        case = Case(deck.bridge, train, float(speed), deck.basis.n_modes, {}, deck.basis)
        result = integrate(settings, case, system, phi_out, label=f"model {model}",
                           distribution=distribution, irregularity=irregularity,
                           run_in=run_in)  # fmt: skip
        a_max, a_deck = passage_maxima(dt, case, result, phi_out, deck.phi_grid)
        car_body = car_body_peak(system, result, dt, run_in, float(speed))
        values = {"u_max": float(np.max(result.displacement[:, 0])), "a_max": a_max,
                  "a_deck_max": a_deck, "car_body_acc_max": car_body}  # fmt: skip
        if sec is not None:
            moment, shear = section_histories(sec, case, system, result, distribution, run_in)
            values.update(extremes(moment, shear, shear @ sec.reaction_weights.T))
        return values

    out: dict[str, np.ndarray] = {}
    with ThreadPoolExecutor(_workers(threads, len(speeds))) as pool:
        for s, values in enumerate(pool.map(one, speeds)):
            for key, value in values.items():
                if key not in out:
                    out[key] = np.full((len(speeds), *np.shape(value)), np.nan)
                out[key][s] = value
            if progress is not None:
                progress(s + 1)
    return out


def _workers(threads: int | None, jobs: int) -> int:
    return max(1, min(threads or os.cpu_count() or 1, jobs))


def speed_envelope(
    bridge: BridgeBase | str | Path | None = None,
    trains: str | Sequence[str | Path | Train | AxleTrain] = "hslm",
    speeds_kmh: Sequence[float] | np.ndarray | str | dict[str, Sequence[float]] = "140:420:1",
    models: str | Sequence[str] = ("moving",),
    **options,
) -> xr.Dataset:
    """The speed envelope of `trains` (catalogue names, sets such as 'hslm', files or train
    objects) over `bridge` at `speeds_kmh` (km/h; 'START:STOP:STEP', values, or a dict
    model -> values) for `models`, as an xarray Dataset (`envelope_record` for the options).
    """
    from trainbridge.io import to_dataset

    return to_dataset(envelope_record(bridge, trains, speeds_kmh, models, **options))


def envelope_record(
    bridge: BridgeBase | str | Path | None = None,
    trains: str | Sequence[str | Path | Train | AxleTrain] = "hslm",
    speeds_kmh: Sequence[float] | np.ndarray | str | dict[str, Sequence[float]] = "140:420:1",
    models: str | Sequence[str] = ("moving",),
    *,
    zeta: float | None = None,
    n_modes: int | None = None,
    dt: float = DEFAULT_DT,
    free_time: float = DEFAULT_FREE_TIME,
    method: str = "auto",
    threads: int | None = None,
    progress: Callable[[str], None] | None = None,
    vehicle_damping: Damping | None = None,
    sections: bool | Sequence[float] = True,
    load_distribution: LoadDistribution | None = None,
    irregularity: Irregularity | str | None = None,
    run_in: float | None = None,
    deck: Deck | tuple[Deck, ...] | None = None,
    recursion: str = "newmark",
    crossings: bool = False,
    refine: Refine | None = None,
    peaks: Peaks | None = None,
) -> Record:
    """speed_envelope() as a plain Record (no xarray: what a workflow job writes).

    method: 'fast' (moving loads only), 'newmark' (one simulate per speed), or 'auto' (fast
    for the moving load, Newmark for the vehicle models). With a dict of speeds, each model
    runs at its own speeds, on the union of them (NaN elsewhere). A vehicle model of a train
    without vehicle data (an axle-load train) is NaN. Variables on (model, train, speed_kmh):
    those of VARIABLES; u_static (train); the governing speeds of a_deck_max and u_max per
    (model, train). threads: trains (fast path) or speeds (Newmark) run at once (default:
    every core); progress: called with one line per finished sweep; vehicle_damping: the
    bridge damping of the vehicle-model runs where it differs from the moving load's
    (default: the bridge's without EN 1991-2 eq. (6.13)'s additional damping, an
    allowance for moving loads only, BridgeBase.for_load_model);
    load_distribution: the axle loads spread by rails, sleepers and ballast
    (trainbridge.track; None: point loads), for moving loads and vehicle models alike;
    irregularity, run_in: the rail profile under the vehicle models' wheels and the start
    before the deck (trainbridge.irregularity; a moving load does not feel a profile);
    deck: the moving loads' Deck of `bridge`, already made (a check's, shared by its trains);
    a tuple of them, one per track of a deck with torsion: each loaded in turn, the
    envelopes merged (`merge_tracks`); recursion: the fast path's step of each mode,
    'newmark' (the coupled kernel's sequence: what the paper's studies use) or 'exact'
    (exact for the load linear between steps: what a check uses; moving_sweep);
    crossings: the fast path's section forces also read where an axle crosses a break of
    their influence lines (a check's; moving_sweep); refine: the fast path's passages run
    again at finer steps, (limit in m s-2, window share) or a function of a sweep's output
    and its step giving the speeds (moving_sweep; a check's), `passage_dt` says which;
    peaks: the fast path's speeds searched between those given near their peaks
    (moving_sweep; a check's): the speed coordinate holds every speed a train ran (NaN for
    a train or model at a speed it did not), `peak_speed` (1 where the search added it); on
    a deck with torsion every track runs every speed any track's search added.
    """
    models = _models(models)
    if isinstance(irregularity, str):
        irregularity = parse_irregularity(irregularity)
    run_in = run_in_for(irregularity, run_in)
    if method not in METHODS:
        raise InputError(f"'method' must be one of {', '.join(METHODS)}, got {method!r}")
    check_recursion(recursion)
    if method in ("fast", *ESTIMATES) and models != ["moving"]:
        raise InputError(f"method '{method}' is for the moving load only (use 'auto' or "
                         "'newmark')")  # fmt: skip
    per_model = _speeds_per_model(speeds_kmh, models)
    if method in ESTIMATES:
        return estimate_record(as_bridge(bridge), _trains(trains), per_model["moving"], method,
                               zeta)  # fmt: skip
    speeds = np.unique(np.concatenate(list(per_model.values())))
    base = as_bridge(bridge)
    train_list = _trains(trains)
    Integration(dt=dt, free_time=free_time, n_modes=n_modes)  # checked before any work
    if isinstance(deck, tuple):  # a deck with torsion loaded on each track in turn
        options = dict(dt=dt, free_time=free_time, method=method, threads=threads,
                       progress=progress, vehicle_damping=vehicle_damping, sections=sections,
                       load_distribution=load_distribution, irregularity=irregularity,
                       run_in=run_in, recursion=recursion, crossings=crossings,
                       refine=refine)  # fmt: skip
        tracks = [envelope_record(base, trains, speeds_kmh, models, deck=d, peaks=peaks,
                                  **options) for d in deck]  # fmt: skip
        if peaks is not None:  # every track at every speed a search added on one of them
            every = np.unique(np.concatenate([r.coords["speed_kmh"][1] for r in tracks]))
            for k, d in enumerate(deck):
                lacking = np.setdiff1d(every, tracks[k].coords["speed_kmh"][1])
                if lacking.size:
                    more = envelope_record(base, trains, {"moving": lacking}, ["moving"],
                                           deck=d, **{**options, "method": "fast"})  # fmt: skip
                    tracks[k] = concat_speeds(tracks[k], more)
        return merge_tracks(tracks)
    if deck is None:
        deck = Deck.of(base, zeta, n_modes, sections)
    elif deck.bridge is not base or zeta is not None or n_modes is not None:
        raise InputError("envelope_record: a deck given goes with its own bridge, without "
                         "'zeta' or 'n_modes'")  # fmt: skip
    if vehicle_damping is not None and zeta is not None:
        raise InputError("give 'zeta' or 'vehicle_damping', not both")
    if vehicle_damping is None and zeta is None:  # eq. (6.13) for moving loads only
        vehicle_damping = base.for_load_model("c").damping
    vehicle_deck = deck
    if vehicle_damping is not None and vehicle_damping != base.damping:
        if len(deck.line_grids):  # a loaded track of a deck with torsion: its default modes
            vehicle_deck = Deck.of(base.with_damping(vehicle_damping), None, None, sections,
                                   track=deck.track)  # fmt: skip
        else:
            vehicle_deck = Deck.of(base.with_damping(vehicle_damping), None, deck.basis.n_modes,
                                   sections)  # fmt: skip
    fast = "moving" in models and method != "newmark"
    say = progress or (lambda _msg: None)
    loaded = [(label, distributed(tr, load_distribution)) for label, tr in train_list]
    if fast:  # every train at once: the compiled loop releases the GIL
        start = time.perf_counter()
        _ = deck.sweep_units  # built once, before the threads share the deck
        own = per_model["moving"]
        with ThreadPoolExecutor(_workers(threads, len(train_list))) as pool:
            results = list(pool.map(lambda tr: moving_sweep(deck, tr[1], kmh_to_ms(own), dt,
                                                            free_time, recursion, crossings,
                                                            refine, peaks), loaded))  # fmt: skip
        elapsed = time.perf_counter() - start
        if peaks is not None:  # the speeds each train ran, km/h: those given, and those added
            for result in results:
                kmh = np.empty(result["speed"].shape)
                kmh[~result["peak_speed"]] = np.sort(own)
                # to 1e-6 km/h: the search's halvings of the grid's step, less m/s roundings
                kmh[result["peak_speed"]] = np.round(result["speed"][result["peak_speed"]] * 3.6,
                                                     6)  # fmt: skip
                result["speed_kmh"] = kmh
            speeds = np.unique(np.concatenate([speeds, *[r["speed_kmh"] for r in results]]))
    shape = (len(models), len(train_list), speeds.size)
    data = {k: np.full(shape, np.nan) for k in ("u_max", "a_max", "a_deck_max",
                                                 "car_body_acc_max")}  # fmt: skip
    sec = deck.sections
    statics = {}
    if sec is not None:
        n_sup = base.supports_x.size
        for key in SECTION_VARIABLES:
            data[key] = np.full((*shape, sec.sections.size), np.nan)
            statics[key] = np.full((len(train_list), sec.sections.size), np.nan)
        for key in REACTION_VARIABLES:
            data[key] = np.full((*shape, n_sup), np.nan)
            statics[key] = np.full((len(train_list), n_sup), np.nan)
        if deck.twist is not None:
            for key in TWIST_VARIABLES:
                data[key] = np.full((*shape, deck.twist.size), np.nan)
                statics[key] = np.full((len(train_list), deck.twist.size), np.nan)
    if len(deck.line_grids) > 1:
        data["a_deck_max_line"] = np.full((*shape, len(deck.line_grids)), np.nan)
    if refine is not None and fast:
        data["passage_dt"] = np.full(shape, np.nan)
    if peaks is not None and fast:
        data["peak_speed"] = np.full(shape, np.nan)
    if sections is not False and sec is None:
        say(f"WARN: {base.name}: no bending moments or shear forces (the bridge gives no "
            "bending stiffness; they need model analytic or fe)")  # fmt: skip
    u_static = np.array([postprocess.static_deflection(deck.basis, np.asarray(tr.axle_offsets),
                                                       np.asarray(tr.axle_loads),
                                                       float(base.outputs[0]))
                         for _, tr in loaded])  # fmt: skip

    def store(m: int, t: int, model: str, result: dict[str, np.ndarray]) -> None:
        where = np.searchsorted(speeds, result.get("speed_kmh", per_model[model]))
        for key, values in result.items():
            if key in data:  # peak_speed's bools as 1.0 / 0.0
                data[key][m, t, where] = values
            elif key.endswith("_static"):  # the fast path's, from its table
                statics[key[: -len("_static")]][t] = values

    if fast:
        for t, result in enumerate(results):
            store(models.index("moving"), t, "moving", result)
        again = ""
        if refine is not None:
            steps = np.concatenate([r["passage_dt"] for r in results])
            again = ", ".join(f"{int(np.sum(steps == s))} at {1e3 * s:.4g} ms"
                              for s in np.unique(steps[steps < dt])[::-1])  # fmt: skip
            if again:
                again = f"; run again where they could decide a verdict or a design value: {again}"
        if peaks is not None:
            found = sum(int(np.sum(r["peak_speed"])) for r in results)
            probes = sum(int(r["peak_probes"]) for r in results)
            again = (f"; {found} peak(s) found between the speeds by a search of {probes} "
                     f"passages{again}")  # fmt: skip
        say(f"moving load (fast path): {len(train_list)} train(s) x {own.size} speeds in "
            f"{elapsed:.2f} s{again}")  # fmt: skip
    vehicles = [m for m in models if m != "moving"]
    axle_only = [label for label, train in train_list if not isinstance(train, Train)]
    if vehicles and axle_only:  # one line for all of them
        say(f"WARN: model(s) {', '.join(vehicles)} need vehicle data; {', '.join(axle_only)} "
            f"{'is' if len(axle_only) == 1 else 'are'} axle loads only: NaN there "
            "(add a train with vehicle data, e.g. etr500y)")  # fmt: skip
    for t, (label, train) in enumerate(train_list):
        for m, model in enumerate(models):
            if model == "moving" and fast:
                continue
            if model != "moving" and not isinstance(train, Train):
                continue
            start = time.perf_counter()
            own = per_model[model]
            tick = _ticker(say, f"{label} model {model}", own.size)
            if model == "moving":  # the sub-axles; a vehicle's wheels use the kernel
                store(m, t, model, newmark_sweep(vehicle_deck, loaded[t][1], kmh_to_ms(own),
                                                 model, dt, free_time, tick, threads))  # fmt: skip
            else:
                store(m, t, model, newmark_sweep(vehicle_deck, train, kmh_to_ms(own), model,
                                                 dt, free_time, tick, threads,
                                                 load_distribution, irregularity,
                                                 run_in))  # fmt: skip
            say(f"{label} {model}: {own.size} speeds in {time.perf_counter() - start:.2f} s")
    for t, (_, tr) in enumerate(loaded):  # trains the fast path did not run
        if sec is not None and np.isnan(statics["shear_force_max"][t]).any():
            one = sec.static_extremes(np.asarray(tr.axle_offsets, float),
                                      np.asarray(tr.axle_loads, float))  # fmt: skip
            for key in (*SECTION_VARIABLES, *REACTION_VARIABLES):
                statics[key][t] = one[key]
            if deck.twist is not None:
                statics["twist_max"][t], statics["twist_min"][t] = deck.twist.static_extremes(
                    tr.axle_offsets, tr.axle_loads)  # fmt: skip
    settings = dict(dt=dt, free_time=free_time, method=method,
                    fast_path_recursion=recursion if fast else "none",
                    fast_path_crossings=int(bool(crossings and fast)),
                    damping_moving_load=deck.bridge.damping.description,
                    damping_vehicle_models=vehicle_deck.bridge.damping.description)  # fmt: skip
    if load_distribution is not None:
        settings.update(load_distribution.attrs())
    if irregularity is not None:
        settings.update({"irregularity": irregularity.spec, "run_in_m": run_in})
    return _record(deck, models, [label for label, _ in train_list], speeds, data, u_static,
                   settings, statics)  # fmt: skip


#: The governing speeds an envelope holds per (model, train): (its variable, the maximum's)
GOVERNING = (("governing_speed_kmh", "a_deck_max"), ("governing_speed_u_kmh", "u_max"))


def _governing_speed(values: np.ndarray, speeds: np.ndarray) -> np.ndarray:
    """The speed (km/h) of the largest of `values` (model, train, speed), NaN left out (NaN
    where there is none)."""
    idx, has = _nan_argmax(values, axis=2)
    return np.where(has, speeds[idx], np.nan)


def _nan_argmax(values: np.ndarray, axis: int) -> tuple[np.ndarray, np.ndarray]:
    """The index of the largest value along `axis`, NaN left out, and whether there is
    one (not all NaN)."""
    finite = np.isfinite(values)
    return np.argmax(np.where(finite, values, -np.inf), axis=axis), finite.any(axis=axis)


def concat_speeds(record: Record, more: Record) -> Record:
    """`record` with the speeds of `more` (the same bridge and trains, moving loads at
    other speeds: envelope_record's) added, sorted: every variable on speed_kmh joined
    along it (NaN for a model `more` has not), the rest `record`'s; the governing speeds
    found again."""
    speeds = np.concatenate([record.coords["speed_kmh"][1], more.coords["speed_kmh"][1]])
    order = np.argsort(speeds, kind="stable")
    models = list(record.coords["model"][1])
    at = [models.index(m) for m in more.coords["model"][1]]
    data = {}
    for name, (dims, values, attrs) in record.data.items():
        if "speed_kmh" not in dims:
            data[name] = (dims, values, attrs)
            continue
        axis = dims.index("speed_kmh")
        values = np.asarray(values, float)
        extra = np.full((*values.shape[:axis], more.coords["speed_kmh"][1].size,
                         *values.shape[axis + 1 :]), np.nan)  # fmt: skip
        if name in more.data:
            extra[at] = np.asarray(more.data[name][1], float)
        data[name] = (dims, np.take(np.concatenate([values, extra], axis=axis), order,
                                    axis=axis), attrs)  # fmt: skip
    speeds = speeds[order]
    for name, key in GOVERNING:
        if name in data:
            data[name] = (data[name][0], _governing_speed(data[key][1], speeds), data[name][2])
    coords = {**record.coords, "speed_kmh": (("speed_kmh",), speeds,
                                             record.coords["speed_kmh"][2])}  # fmt: skip
    return Record(data, coords, dict(record.attrs))


def merge_tracks(records: list[Record]) -> Record:
    """The envelope of a deck with torsion whose tracks are loaded one at a time (one
    Record per track, from envelope_record): every maximum the largest over the tracks,
    every minimum the smallest (the more adverse), the static values likewise; u_static
    the largest, daf_u and phi_dyn from the merged u_max; the deck maximum along each
    line per track (`a_deck_max_line` on (..., track, line)); `governing_track`, the track
    whose loading gives a_deck_max; the tracks' eccentricities as the `track` coordinate."""
    first = records[0]
    data = {}
    same = ("mode_frequency", "mode_damping_ratio", "support_reaction_self_weight",
            "bending_moment_self_weight", "shear_force_self_weight")  # fmt: skip
    for name, (dims, values, attrs) in first.data.items():
        stack = np.stack([np.asarray(r.data[name][1], float) for r in records])
        if name == "a_deck_max_line":
            data[name] = ((*dims[:-1], "track", dims[-1]), np.moveaxis(stack, 0, -2), attrs)
        elif name in same:
            data[name] = (dims, values, attrs)
        else:
            with np.errstate(invalid="ignore"), warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN slices stay NaN
                pick = (np.nanmin if name.endswith(("_min", "_min_static"))
                        or name == "passage_dt" else np.nanmax)  # fmt: skip
                data[name] = (dims, pick(stack, axis=0), attrs)
    # the ratios and the governing speeds of the merged maxima
    u_max, u_static = data["u_max"][1], data["u_static"][1]
    with np.errstate(invalid="ignore", divide="ignore"):
        daf = u_max / u_static[None, :, None]
    data["daf_u"] = (data["daf_u"][0], daf, data["daf_u"][2])
    data["phi_dyn"] = (data["phi_dyn"][0], daf - 1.0, data["phi_dyn"][2])
    speeds = first.coords["speed_kmh"][1]
    for name, key in GOVERNING:
        data[name] = (data[name][0], _governing_speed(data[key][1], speeds), data[name][2])
    decks = np.stack([np.asarray(r.data["a_deck_max"][1], float) for r in records])
    governing, has = _nan_argmax(decks, axis=0)
    data["governing_track"] = (("model", "train", "speed_kmh"),
                               np.where(has, governing + 1.0, np.nan),
                               {"units": "1", "long_name": "the loaded track (number) that "
                                "gives a_deck_max"})  # fmt: skip
    tracks = [float(r.attrs.get("loaded_track_m", 0.0)) for r in records]
    coords = {**first.coords,
              "track": (("track",), np.arange(1, len(records) + 1), {"long_name": "loaded track"}),
              "track_e": (("track",), np.array(tracks), {
                  "units": "m", "long_name": "eccentricity of the loaded track from the deck "
                  "axis"})}  # fmt: skip
    attrs = {k: v for k, v in first.attrs.items() if k != "loaded_track_m"}
    attrs["loaded_tracks_m"] = ", ".join(f"{e:g}" for e in tracks)
    return Record(data, coords, attrs)


def estimates_apply(bridge: BridgeBase) -> bool:
    """Whether DER and LIR can estimate the bridge: a simply supported uniform span (a 2-D
    beam: their signatures know no torsion)."""
    return (len(bridge.spans) == 1 and bridge.has_statics and not bridge.has_torsion
            and getattr(bridge, "mass_per_length", None) is not None)  # fmt: skip


def span_properties(bridge: BridgeBase) -> tuple[float, float]:
    """(length m, mass per length kg/m) of a simply supported uniform span, what DER and
    LIR need; InputError for any other bridge (`estimates_apply`)."""
    if not estimates_apply(bridge):
        raise InputError(f"bridge '{bridge.name}': DER and LIR estimate a simply supported "
                         "uniform span (model analytic); use the time integration (method "
                         "auto) for this bridge")  # fmt: skip
    return float(bridge.spans[0]), float(bridge.mass_per_length)


def estimate_record(bridge: BridgeBase, train_list, speeds: np.ndarray, method: str,
                    zeta: float | None = None) -> Record:  # fmt: skip
    """An envelope Record of the DER or LIR estimate (trainbridge.signatures) of the peak
    acceleration of a simply supported span, for each train and speed (km/h): a_max and
    a_deck_max (the first mode at mid-span, where it is largest), u_max and the ratios NaN
    (the estimates give no static part)."""
    from trainbridge.signatures import acceleration_estimate

    length, mass = span_properties(bridge)
    if zeta is not None:
        bridge = bridge.with_damping_ratio(zeta)
    deck = Deck.of(bridge, None, 1, sections=False)
    damping = float(deck.basis.zeta[0])
    shape = (1, len(train_list), speeds.size)
    data = {k: np.full(shape, np.nan) for k in ("u_max", "a_max", "a_deck_max",
                                                 "car_body_acc_max")}  # fmt: skip
    for t, (_, train) in enumerate(train_list):
        a = acceleration_estimate(method, length, mass, bridge.f1, damping, train.axle_offsets,
                                  train.axle_loads, kmh_to_ms(speeds))  # fmt: skip
        data["a_max"][0, t] = a
        data["a_deck_max"][0, t] = a
    u_static = np.full(len(train_list), np.nan)
    settings = {
        "method": method,
        "estimate": f"{method.upper()} (trainbridge.signatures): "
        "the first mode's free vibration after the train, no time integration",
        "damping_moving_load": bridge.damping.description,
        "zeta_first_mode": damping,
    }
    return _record(deck, ["moving"], [label for label, _ in train_list], speeds, data, u_static,
                   settings, {})  # fmt: skip


def _speeds_per_model(speeds, models: list[str]) -> dict[str, np.ndarray]:
    if isinstance(speeds, dict):
        missing = [m for m in models if m not in speeds]
        if missing:
            raise InputError(f"speeds: none given for model(s) {', '.join(missing)}")
        return {m: check_speeds(speeds[m], f"speeds of model {m}") for m in models}
    one = parse_speeds(speeds) if isinstance(speeds, str) else check_speeds(speeds)
    return dict.fromkeys(models, one)


def _models(models: str | Sequence[str]) -> list[str]:
    out = [m.strip() for m in models.split(",")] if isinstance(models, str) else list(models)
    bad = [m for m in out if m not in MODELS]
    if not out or bad:
        raise InputError(f"unknown load model '{(bad or [''])[0]}' (accepted: {', '.join(MODELS)})")
    return list(dict.fromkeys(out))


def _trains(trains) -> list[tuple[str, Train | AxleTrain]]:
    items = names(trains) if isinstance(trains, str) else list(trains)
    out = []
    for item in items:
        if isinstance(item, Train | AxleTrain):
            out.append((item.name, item))
        else:
            label = str(item)
            out.append((train_label(label), load_train(label)))
    labels = [label for label, _ in out]
    if not out or len(set(labels)) != len(labels):
        raise InputError(f"trains: give each train once (got {', '.join(labels) or 'none'})")
    return out


def _ticker(say: Callable[[str], None], label: str, total: int) -> Callable[[int], None]:
    """Progress every tenth of a long Newmark sweep."""
    every = max(1, total // 10)

    def tick(done: int) -> None:
        if total >= 20 and (done % every == 0 or done == total):
            say(f"{label}: {done}/{total} speeds")

    return tick


def _record(deck, models, train_names, speeds, data, u_static, settings, statics) -> Record:
    from trainbridge.version import __version__

    dims = ("model", "train", "speed_kmh")
    with np.errstate(invalid="ignore", divide="ignore"):
        data["daf_u"] = data["u_max"] / u_static[None, :, None]
        data["phi_dyn"] = data["daf_u"] - 1.0
    variables = {}
    for name, (units, long_name, down) in VARIABLES.items():
        attrs = {"units": units, "long_name": long_name}
        if down:
            attrs["positive"] = "down"
        variables[name] = (dims, data[name], attrs)
    variables["u_static"] = ("train",), u_static, {
        "units": "m", "positive": "down",
        "long_name": "maximum static displacement at the first output point"}  # fmt: skip
    if "peak_speed" in data:
        variables["peak_speed"] = dims, data["peak_speed"], {
            "units": "1", "long_name": "1 where the speed was found by the search between the "
            "grid's speeds near a peak that could decide a verdict or a design value "
            "(EN 1991-2 6.4.6.2: smaller steps near resonance), 0 on the grid"
        }  # fmt: skip
    if "passage_dt" in data:
        variables["passage_dt"] = dims, data["passage_dt"], {
            "units": "s", "long_name": "time step of the moving-load passage (a quarter of "
            "the check's where its values could decide a verdict or a design value)"
        }  # fmt: skip
    for name, key in GOVERNING:
        attrs = {"units": "km h-1", "long_name": f"speed of the largest {key}"}
        variables[name] = (("model", "train"), _governing_speed(data[key], speeds), attrs)
    for dim, kinds in (("section", SECTION_VARIABLES), ("support", REACTION_VARIABLES),
                       ("twist_point", TWIST_VARIABLES)):  # fmt: skip
        for name, (units, long_name) in kinds.items():
            if name in statics:
                attrs = {"units": units, "long_name": long_name}
                variables[name] = (*dims, dim), data[name], attrs
                variables[f"{name}_static"] = ("train", dim), statics[name], {
                    **attrs, "long_name": f"{long_name}, static, the train crossing"}  # fmt: skip
    if statics:
        variables["support_reaction_self_weight"] = ("support",), (
            deck.sections.self_weight_reactions()), {
            "units": "N", "long_name": f"support reaction of the deck's own weight (m g, g = "
            f"{GRAVITY} m s-2)"}  # fmt: skip
        moment, shear = deck.sections.self_weight_forces()
        for name, values, units in (("bending_moment", moment, "N m"),
                                    ("shear_force", shear, "N")):  # fmt: skip
            variables[f"{name}_self_weight"] = ("section",), values, {
                "units": units, "long_name": f"{name.replace('_', ' ')} of the deck's own "
                f"weight (m g, g = {GRAVITY} m s-2)"}  # fmt: skip
    basis, bridge = deck.basis, deck.bridge
    variables["mode_frequency"] = ("mode",), basis.frequencies, {
        "units": "Hz", "long_name": "natural frequency"}  # fmt: skip
    variables["mode_damping_ratio"] = ("mode",), basis.zeta, {
        "units": "1", "long_name": "modal damping ratio"}  # fmt: skip
    coords = {
        "model": (("model",), np.array(models), {"long_name": "load model"}),
        "train": (("train",), np.array(train_names), {"long_name": "train"}),
        "speed_kmh": (("speed_kmh",), speeds, {"units": "km h-1", "long_name": "train speed"}),
        "mode": (("mode",), np.arange(1, basis.n_modes + 1), {"long_name": "mode number"}),
    }
    if statics:
        coords.update(section_coords(deck.sections.sections))
        coords.update(support_coords(bridge))
    if deck.twist is not None and statics:
        coords["twist_point"] = (
            ("twist_point",),
            deck.twist.x,
            {"units": "m", "long_name": "start of the 3 m over which the twist is measured"},
        )
    if "a_deck_max_line" in data:
        variables["a_deck_max_line"] = ((*dims, "line"), data["a_deck_max_line"], {
            "units": "m s-2", "long_name": "maximum absolute filtered acceleration along each "
            "outermost line across the deck (w + y theta; the deck's maximum is on one of "
            "them)"})  # fmt: skip
        coords["line"] = (("line",), np.array([n for n, _ in deck.lines]), {
            "long_name": "line across the deck"})  # fmt: skip
        coords["line_y"] = (
            ("line",),
            np.array([y for _, y in deck.lines]),
            {"units": "m", "long_name": "position of the line across the deck from its axis"},
        )
    if bridge.has_torsion:
        settings = {**settings, "loaded_track_m": deck.track, "torsion": bridge.torsion.describe(),
                    "cross_section": bridge.cross_section.describe()
                    if bridge.cross_section is not None else "one centred track"}  # fmt: skip
    elif bridge.is_3d:  # imported 3-D modes: the track is a named line
        settings = {**settings, "loaded_track": str(deck.track),
                    "loaded_track_m": float(dict(bridge.output_lines)[deck.track])}  # fmt: skip
    attrs = {
        "Conventions": "CF-1.10",
        "title": f"Speed envelope: {', '.join(train_names)} over {bridge.name}",
        "source": f"trainbridge {__version__}",
        "bridge": bridge.describe(),
        "cutoff_frequency_hz": deck.cutoff,
        "filter_corner_hz": deck.corner,
        "output_point_m": float(bridge.outputs[0]),
        "n_modes": basis.n_modes,
        **settings,
    }
    return Record({k: (dims, np.asarray(values), a) for k, (dims, values, a) in variables.items()},
                  coords, attrs)  # fmt: skip


def summary_table(record: Record) -> str:
    """The envelope's maxima per (model, train), as a plain-text table."""
    d, c = record.data, record.coords
    rows = [f"{'model':7} {'train':14} {'a_deck_max':>11} {'at km/h':>8} {'a_max':>8} "
            f"{'u_max mm':>9} {'daf_u':>7} {'at km/h':>8} {'car body':>9}"]  # fmt: skip

    def peak(name: str, m: int, t: int) -> float:
        values = d[name][1][m, t]
        return float(np.nanmax(values)) if np.isfinite(values).any() else math.nan

    for m, model in enumerate(c["model"][1]):
        for t, train in enumerate(c["train"][1]):
            if math.isnan(peak("a_deck_max", m, t)):
                continue
            rows.append(
                f"{model!s:7} {train!s:14} {peak('a_deck_max', m, t):11.3f} "
                f"{d['governing_speed_kmh'][1][m, t]:8.0f} {peak('a_max', m, t):8.3f} "
                f"{1e3 * peak('u_max', m, t):9.3f} {peak('daf_u', m, t):7.3f} "
                f"{d['governing_speed_u_kmh'][1][m, t]:8.0f} "
                f"{peak('car_body_acc_max', m, t):9.3f}"
            )
    return "\n".join(rows)


def _stderr(message: str) -> None:
    print(message, file=sys.stderr, flush=True)
