"""Section forces: bending moments and shear forces at chosen sections of the deck.

Sign conventions (displacements downward positive, x along the track):

- bending moment M, sagging positive (tension at the bottom): M = -EI w'';
- shear force V = dM/dx: at x = 0+ it is the left support's upward reaction; a downward
  load at s on the left of a section lowers V there by the load.

A *section* is a position x and a side: +1 just right of x, -1 just left (they differ
where a support or a load sits on x). By default (`default_sections`): the first support
(side +1), every mid-span, both sides of every internal support (the hogging moment and
the shear next to the support on each loaded side), the last support (side -1); plus the
bridge file's `section_points` and the CLI's `--section`.

**Static correction** (the mode-acceleration method). With modal coordinates q_n, modal
loads F_n(t) = sum_w F_w(t) phi_n(x_w(t)) and the contact forces F_w (the axle loads for
moving loads, the wheel-rail forces for vehicle models),

    M(x, t) = M_static(x; F_w(t) at x_w(t)) + sum_n M_n(x) (q_n(t) - F_n(t) / omega_n^2),

M_static from the bridge's own static solution (its support reactions and equilibrium,
exact for point loads), M_n = -EI phi_n'' the modal moment; the same for V with
V_n = -EI phi_n'''. The remainder q_n - F_n / omega_n^2 is the modes' dynamic part, which
converges with the modes the acceleration uses; without the correction (the modal sum
sum_n M_n q_n alone) a shear next to a support converges slowly or not at all.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from trainbridge.errors import InputError

if TYPE_CHECKING:
    from trainbridge.bridges import BridgeBase
    from trainbridge.modal import ModalBasis

EFFECTS = ("bending_moment", "shear_force")
#: Standard gravity (m s-2): the deck's self-weight m g of the support reactions
GRAVITY = 9.81
#: Step (m) of the tables of the trains' static section forces: every HSLM-A axle lies on
#: it (their positions are multiples of 2.5 mm), so a shear's jump there is exact.
STATIC_STEP = 0.0025


@dataclass(frozen=True)
class Sections:
    """Where section forces are computed: x (m), side (+1 right of x, -1 left), a label."""

    x: np.ndarray
    side: np.ndarray
    labels: tuple[str, ...]

    @property
    def size(self) -> int:
        return int(self.x.size)


def default_sections(bridge: BridgeBase, extra: tuple[float, ...] | list[float] = ()) -> Sections:
    """Supports, mid-spans and both sides of every internal support, then `extra` (m, the
    bridge file's section_points and the CLI's --section): see the module docstring."""
    sup = bridge.supports_x
    x, side, labels = [0.0], [1], ["support 1"]
    for i in range(len(sup) - 1):
        x.append(0.5 * (sup[i] + sup[i + 1]))
        side.append(1)
        labels.append(f"mid-span {i + 1}")
        if i + 1 < len(sup) - 1:
            x += [float(sup[i + 1])] * 2
            side += [-1, 1]
            labels += [f"support {i + 2}, left", f"support {i + 2}, right"]
    x.append(float(sup[-1]))
    side.append(-1)
    labels.append(f"support {len(sup)}")
    points = [*(float(p) for p in getattr(bridge, "section_points", ())), *extra]
    for p in points:
        if not (math.isfinite(p) and 0.0 <= p <= bridge.length):
            raise InputError(f"section x = {p!r} m is off the deck [0, {bridge.length:g}] m")
        at_support = bool(np.any(np.isclose(sup, p, rtol=0, atol=1e-9)))
        if at_support and 0 < p < bridge.length:
            sides = [-1, 1]
        else:
            sides = [-1 if p >= bridge.length else 1]
        for s in sides:
            if any(abs(xx - p) < 1e-9 and ss == s for xx, ss in zip(x, side, strict=True)):
                continue
            x.append(p)
            side.append(s)
            suffix = "" if len(sides) == 1 else (", left" if s < 0 else ", right")
            labels.append(f"x = {p:g} m{suffix}")
    return Sections(np.array(x), np.array(side, dtype=np.int64), tuple(labels))


#: static_extremes found in this process, by (bridge, sections, axles, dx)
_STATIC_EXTREMES: dict = {}


@dataclass(frozen=True)
class SectionModel:
    """What section forces need of a bridge: its sections, the static influence (from the
    support reactions) and the modal moments and shears of a basis."""

    bridge: BridgeBase
    sections: Sections
    modal_moment: np.ndarray  # (n_sec, n) N m per unit q
    modal_shear: np.ndarray  # (n_sec, n) N per unit q
    inv_omega2: np.ndarray  # (n,) 1 / omega_n^2
    #: (n_sec,) True where no load on the deck makes a moment (a free-to-rotate end)
    moment_free: np.ndarray | None = None

    @classmethod
    def of(cls, bridge: BridgeBase, basis: ModalBasis, extra=()) -> SectionModel:
        sections = default_sections(bridge, extra)
        ei = bridge.bending_stiffness_at(sections.x, sections.side)[:, None]
        second, third = basis.bending(sections.x, sections.side)
        moment = -ei * second
        model = cls(bridge, sections, moment, -ei * third, 1.0 / basis.omega**2)
        # a moment that no load can make (at a free-to-rotate end support) is 0: the modes
        # satisfy the same condition, up to their discretisation, which is dropped
        static, _ = model.influence(np.linspace(0.0, bridge.length, 201))
        zero = np.abs(static).max(axis=0) <= 1e-12 * bridge.length
        moment[zero] = 0.0
        return cls(bridge, sections, moment, model.modal_shear, model.inv_omega2, zero)

    @classmethod
    def static(cls, bridge: BridgeBase, sections: Sections) -> SectionModel:
        """A model without modes: the static influence lines, the own weight's and a
        uniform load's effects only (LM71's placing, the permanent loads)."""
        n_sec = sections.size
        return cls(bridge, sections, np.zeros((n_sec, 0)), np.zeros((n_sec, 0)), np.zeros(0))

    @property
    def reaction_weights(self) -> np.ndarray:
        """W (n_supports, n_sec) with the support reactions R = W V from the shear forces V
        at the sections (upward positive): R_1 = V(0+), R_n = -V(L-) and, at an internal
        support, the jump V(x+) - V(x-), exact for the static part and each mode alike. The
        default sections hold every side needed."""
        sup, xs, side = self.bridge.supports_x, self.sections.x, self.sections.side
        w = np.zeros((sup.size, self.sections.size))
        for j, x in enumerate(sup):
            for s, sign in ((1, 1.0), (-1, -1.0)):
                if (s > 0 and j == sup.size - 1) or (s < 0 and j == 0):
                    continue  # no deck beyond an end support
                at = np.flatnonzero(np.isclose(xs, x, rtol=0, atol=1e-9) & (side == s))
                if at.size == 0:
                    raise InputError(f"support {j + 1} at x = {x:g} m has no section on its "
                                     f"{'right' if s > 0 else 'left'}: its reaction needs "
                                     "the default sections")  # fmt: skip
                w[j, at[0]] = sign
        return w

    def self_weight_reactions(self, gravity: float = GRAVITY, points: int = 4000) -> np.ndarray:
        """The support reactions (N, upward) of the deck's own weight m(x) g, every support;
        m from the bridge's mass per length (trainbridge.bridges, `mass_per_length_at`),
        integrated over the reaction influence lines by the midpoint rule on `points`
        intervals (the influence lines are smooth between the supports)."""
        s, weight = self._self_weight(gravity, points)
        reactions, _ = self.bridge.support_reactions(s)
        return weight @ reactions

    def self_weight_forces(self, gravity: float = GRAVITY,
                           points: int = 4000) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
        """Bending moments (N m) and shear forces (N) at every section under the deck's own
        weight m(x) g (as `self_weight_reactions`, the midpoint rule on `points` intervals)."""
        s, weight = self._self_weight(gravity, points)
        moment, shear = self.influence(s)
        return weight @ moment, weight @ shear

    def uniform_load_effects(self, load: float, points: int = 4000
                             ) -> dict[str, np.ndarray]:  # fmt: skip
        """A permanent load per length `load` (N/m, downward, uniform over the deck): the
        bending moments (N m) and shear forces (N) at every section and the support
        reactions (N, upward), as `self_weight_forces` integrates them."""
        s, ds = self._midpoints(points)
        weight = np.full(points, load * ds)
        moment, shear = self.influence(s)
        reactions, _ = self.bridge.support_reactions(s)
        return {"bending_moment": weight @ moment, "shear_force": weight @ shear,
                "support_reaction": weight @ reactions}  # fmt: skip

    def _self_weight(self, gravity: float, points: int) -> tuple[np.ndarray, np.ndarray]:
        """The midpoints s (m) of `points` equal intervals of the deck and the weight m(s)
        g ds (N) of each."""
        s, ds = self._midpoints(points)
        return s, self.bridge.mass_per_length_at(s) * gravity * ds

    def _midpoints(self, points: int) -> tuple[np.ndarray, float]:
        """The midpoints s (m) of `points` equal intervals of the deck, and their length."""
        ds = self.bridge.length / points
        return (np.arange(points) + 0.5) * ds, ds

    def influence(self, s: np.ndarray, limit: str | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Static M (N m) and V (N) at every section for a unit downward load at each s
        (m), each (s.size, n_sec); 0 for a load off the deck. limit: None, the value with
        the load exactly at s (on the deck for 0 <= s <= L; at a section, on its left for
        side +1); 'right' or 'left', the limit as the load comes from the right or the left
        of s (where a shear jumps: a load crossing its section, entering or leaving)."""
        s = np.asarray(s, dtype=float).reshape(-1)
        reactions, couples = self.bridge.support_reactions(s)
        sup = self.bridge.supports_x
        xs, side = self.sections.x, self.sections.side
        # a support or load at the section is on its left for side +1, not for side -1
        left_sup = np.where(side[None, :] > 0, sup[:, None] <= xs[None, :] + 1e-9,
                            sup[:, None] < xs[None, :] - 1e-9)  # fmt: skip
        length = self.bridge.length
        if limit is None:
            on = (s >= 0.0) & (s <= length)
            left = np.where(side[None, :] > 0, s[:, None] <= xs[None, :] + 1e-12,
                            s[:, None] < xs[None, :] - 1e-12)  # fmt: skip
        elif limit == "right":  # the load just right of s
            on = (s >= -1e-12) & (s < length - 1e-12)
            left = s[:, None] < xs[None, :] - 1e-12
        else:  # just left of s
            on = (s > 1e-12) & (s <= length + 1e-12)
            left = s[:, None] <= xs[None, :] + 1e-12
        reactions = np.where(on[:, None], reactions, 0.0)
        couples = np.where(on[:, None], couples, 0.0)
        moment = reactions @ (left_sup * (xs[None, :] - sup[:, None])) + couples @ left_sup
        shear = reactions @ left_sup.astype(float)
        load_left = on[:, None] & left
        moment -= load_left * (xs[None, :] - s[:, None])
        shear -= load_left
        return moment, shear

    def histories(
        self,
        basis: ModalBasis,
        q: np.ndarray,
        positions: np.ndarray,
        forces: np.ndarray,
    ) -> tuple[np.ndarray, np.ndarray]:
        """M (N m) and V (N), each (n_t, n_sec), from modal displacements q (n_t, n), the
        wheel positions (n_t, n_w, m) and contact forces (n_t, n_w, N, downward), with the
        static correction (module docstring)."""
        n_t = q.shape[0]
        on = (positions >= 0.0) & (positions <= self.bridge.length)
        step, wheel = np.nonzero(on)  # every (time, wheel on the deck), by time
        moment = np.zeros((n_t, self.sections.size))
        shear = np.zeros_like(moment)
        modal_load = np.zeros_like(q)
        if step.size:
            # a load exactly at a section (to 1e-9 m) counts as just right of it, as on
            # the fast path's grid
            s, f = np.round(positions[step, wheel], 9), forces[step, wheel][:, None]
            m_w, v_w = self.influence(s, "right")
            starts = np.flatnonzero(np.diff(step, prepend=-1))  # first pair of each step
            rows = step[starts]
            moment[rows] = np.add.reduceat(f * m_w, starts, axis=0)
            shear[rows] = np.add.reduceat(f * v_w, starts, axis=0)
            modal_load[rows] = np.add.reduceat(f * basis.phi(s), starts, axis=0)
        remainder = q - modal_load * self.inv_omega2[None, :]
        return moment + remainder @ self.modal_moment.T, shear + remainder @ self.modal_shear.T

    def sides(self, dx: float = STATIC_STEP) -> tuple[np.ndarray, list[np.ndarray]]:
        """The deck grid s_i = i dx and the static M, V of a unit load there, as two
        tables (n_grid, 2 n_sec), moments first: just right of s_i, and just left of
        s_i+1 (so that a shear's jump on the grid is kept, not spread over dx)."""
        grid = np.arange(math.floor(self.bridge.length / dx + 1e-9) + 1) * dx
        return grid, [np.concatenate(self.influence(at, limit), axis=1)
                      for limit, at in (("right", grid), ("left", grid + dx))]  # fmt: skip

    def static_extremes(self, axle_offset: np.ndarray, axle_load: np.ndarray,
                        dx: float = STATIC_STEP) -> dict[str, np.ndarray]:  # fmt: skip
        """The train's static extremes at every section as it crosses (front axle every dx
        m, each position from both sides, so that a shear's jump counts with its larger
        side): bending_moment_max/min, shear_force_max/min and the support reactions'; the
        same grid and tables as the fast path's. Found once per process for a bridge,
        sections and axles (the load models of one point job share them)."""
        offsets = np.asarray(axle_offset, float)
        loads = np.asarray(axle_load, float)
        try:
            key = (self.bridge, self.sections.x.tobytes(), self.sections.side.tobytes(),
                   offsets.tobytes(), loads.tobytes(), dx)  # fmt: skip
            hash(key)
        except TypeError:  # a bridge that cannot be a key (imported modes): no cache
            return self._static_extremes(offsets, loads, dx)
        if key not in _STATIC_EXTREMES:
            if len(_STATIC_EXTREMES) >= 16:
                _STATIC_EXTREMES.pop(next(iter(_STATIC_EXTREMES)))
            _STATIC_EXTREMES[key] = self._static_extremes(offsets, loads, dx)
        return {k: v.copy() for k, v in _STATIC_EXTREMES[key].items()}

    def _static_extremes(self, axle_offset: np.ndarray, axle_load: np.ndarray,
                         dx: float) -> dict[str, np.ndarray]:  # fmt: skip
        """The compiled table builder of the fast path (integrator._static_table_c, or its
        numba twin) over the unit tables of both sides, with the reactions' columns: each
        row gathered in shift_add's order, so moments and shears are bitwise shift_add's,
        the reactions within rounding (their columns are summed per unit, not per row)."""
        from trainbridge.integrator import static_table

        n = self.sections.size
        weights = self.reaction_weights
        _, units = self.sides(dx)
        raw = np.ascontiguousarray(np.concatenate(
            [np.concatenate([u, u[:, n:] @ weights.T], axis=1) for u in units],
            axis=1))  # fmt: skip
        n_rows = table_length(axle_offset, self.bridge.length, dx)
        _, hi, lo = static_table(raw, raw, axle_offset, axle_load, dx, n_rows)
        m = raw.shape[1] // 2
        hi, lo = np.maximum(hi[:m], hi[m:]), np.minimum(lo[:m], lo[m:])
        both = np.stack([hi, lo])  # the extremes of a two-row "history"
        return extremes(both[:, :n], both[:, n : 2 * n], both[:, 2 * n :])

    def table_extremes(self, table: np.ndarray) -> dict[str, np.ndarray]:
        """Extremes over the rows of a table of static section forces (moments, then
        shears)."""
        n = self.sections.size
        shear = table[:, n:]
        return extremes(table[:, :n], shear, shear @ self.reaction_weights.T)


#: Step (m) of the points where the deck twist is sought (EN 1990 A2.4.4.2.2), besides the
#: supports and 3 m before each (where a simple span's and a continuous deck's twist peak)
TWIST_STEP = 1.0


@dataclass(frozen=True)
class TwistModel:
    """The deck twist of a deck with torsion, for loads on one track (EN 1990 A2.4.4.2.2):
    at points x_k every TWIST_STEP m, at every support and 3 m before it, while x_k + 3 m
    stays on the deck, the
    twist t_k = s (theta(x_k) - theta(x_k + 3 m)) (m over 3 m) at the track gauge s. Its
    static part comes from the bridge's static torsion (a load P on the track at e is a
    torque P e), its modal part from the modes' rotations, r_kn = s (r_n(x_k) - r_n(x_k +
    3 m)): the static correction of the section forces, for the twist."""

    bridge: BridgeBase
    x: np.ndarray  # (n_k,) m, the first point of each 3 m
    gauge: float  # m
    track: float  # m, the loaded track's eccentricity
    modal: np.ndarray  # (n_k, n) m per unit modal coordinate

    @property
    def size(self) -> int:
        return int(self.x.size)

    @classmethod
    def of(cls, bridge: BridgeBase, basis) -> TwistModel:
        """The twist points of `bridge` for the LineBasis `basis` (its track: basis.y)."""
        from trainbridge.bridges.torsion import GAUGE, TWIST_LENGTH

        top = bridge.length - TWIST_LENGTH
        sup = bridge.supports_x
        x = np.concatenate([np.arange(0.0, top + 1e-9, TWIST_STEP), [top], sup,
                            sup - TWIST_LENGTH])  # fmt: skip
        x = np.unique(np.round(x[(x >= -1e-9) & (x <= top + 1e-9)], 9))
        gauge = bridge.cross_section.gauge if bridge.cross_section is not None else GAUGE
        rotation = basis.rotation.phi(x) - basis.rotation.phi(x + TWIST_LENGTH)
        return cls(bridge, x, gauge, float(basis.y), gauge * rotation)

    def influence(self, s: np.ndarray) -> np.ndarray:
        """t_k (m) for a unit downward load at each s (m) on the track, (s.size, n_k)."""
        from trainbridge.bridges.torsion import TWIST_LENGTH

        theta = self.bridge.torsion_influence(np.concatenate([self.x, self.x + TWIST_LENGTH]),
                                              np.asarray(s, float))  # fmt: skip
        return self.gauge * self.track * (theta[:, : self.size] - theta[:, self.size :])

    def static_extremes(self, axle_offset: np.ndarray, axle_load: np.ndarray,
                        dx: float = STATIC_STEP) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
        """The train's largest and smallest static twist at every point as it crosses
        (front axle every dx m), each (n_k,)."""
        n_span = math.floor(self.bridge.length / dx + 1e-9)
        unit = self.influence(np.arange(n_span + 1) * dx)
        table = shift_add(unit, np.asarray(axle_offset, float), np.asarray(axle_load, float),
                          dx, table_length(np.asarray(axle_offset, float), self.bridge.length,
                                           dx))  # fmt: skip
        return np.maximum(table.max(axis=0), 0.0), np.minimum(table.min(axis=0), 0.0)


#: name -> (units, long_name) of the twist variables of envelope files (on `twist_point`)
TWIST_VARIABLES = {
    "twist_max": ("m", "largest deck twist over 3 m at the track gauge, s (theta(x) - "
                  "theta(x + 3 m)) (EN 1990 A2.4.4.2.2)"),
    "twist_min": ("m", "smallest (most negative) deck twist over 3 m at the track gauge"),
}  # fmt: skip


def table_length(axle_offset: np.ndarray, length: float, dx: float) -> int:
    """Rows of a table on the front axle's grid x_j = j dx: until the last axle has left
    the deck (length m)."""
    return math.ceil((axle_offset[-1] + length) / dx) + 3


def shift_add(unit: np.ndarray, axle_offset: np.ndarray, axle_load: np.ndarray, dx: float,
              n_x: int) -> np.ndarray:  # fmt: skip
    """T(x_j) = sum_w P_w u(x_j - o_w) from u tabulated at s_i = i dx (i = 0 .. n_span, the
    deck), for x_j = j dx, j < n_x; shape (n_x,) + unit.shape[1:]. An axle between grid
    points is shared between its two neighbours (linear interpolation, error O(dx^2))."""
    n_span = unit.shape[0] - 1
    table = np.zeros((n_x, *unit.shape[1:]))
    for offset, load in zip(axle_offset, axle_load, strict=True):
        pos = offset / dx
        j = math.floor(pos + 1e-9)
        frac = max(0.0, pos - j)
        table[j : j + n_span + 1] += (load * (1.0 - frac)) * unit
        if frac > 1e-9:
            table[j + 1 : j + n_span + 2] += (load * frac) * unit
    return table


def extremes(moment: np.ndarray, shear: np.ndarray,
             reaction: np.ndarray | None = None) -> dict[str, np.ndarray]:  # fmt: skip
    """Over time (axis 0): the largest sagging and hogging moment and the largest positive
    and negative shear, each (n_sec,), and (given the support reactions, (n_t, n_sup)) the
    largest and smallest reaction of each support; each 0 where the effect never takes
    that sign (a reaction's extremes as they are: the deck is empty at some moment)."""
    out = {
        "bending_moment_max": np.maximum(moment.max(axis=0), 0.0),
        "bending_moment_min": np.minimum(moment.min(axis=0), 0.0),
        "shear_force_max": np.maximum(shear.max(axis=0), 0.0),
        "shear_force_min": np.minimum(shear.min(axis=0), 0.0),
    }
    if reaction is not None:
        out["support_reaction_max"] = np.maximum(reaction.max(axis=0), 0.0)
        out["support_reaction_min"] = np.minimum(reaction.min(axis=0), 0.0)
    return out


#: name -> (units, long_name) of the section-force variables of point and envelope files
VARIABLES = {
    "bending_moment_max": ("N m", "largest sagging bending moment (positive)"),
    "bending_moment_min": ("N m", "largest hogging bending moment (negative)"),
    "shear_force_max": ("N", "largest positive shear force"),
    "shear_force_min": ("N", "largest negative shear force (negative)"),
}
#: name -> (units, long_name) of the support reactions of envelope files (on `support`)
REACTION_VARIABLES = {
    "support_reaction_max": ("N", "largest upward support reaction of the train"),
    "support_reaction_min": (
        "N",
        "smallest support reaction of the train (negative: the "
        "train lifts the deck off that support)",
    ),
}


def support_coords(bridge: BridgeBase) -> dict[str, tuple]:
    """The `support` dimension's coordinates of a Record: support (number), support_x (m)."""
    sup = bridge.supports_x
    return {
        "support": (("support",), np.arange(1, sup.size + 1), {"long_name": "support number"}),
        "support_x": (("support",), np.asarray(sup, float), {
            "units": "m", "long_name": "position of the support along the deck"}),
    }  # fmt: skip


def section_coords(sections: Sections) -> dict[str, tuple]:
    """The `section` dimension's coordinates of a Record: section_x (m), section_side,
    section_label."""
    return {
        "section": (("section",), np.arange(sections.size), {"long_name": "section number"}),
        "section_x": (("section",), sections.x, {
            "units": "m", "long_name": "position of the section along the deck"}),
        "section_side": (("section",), sections.side, {
            "units": "1", "long_name": "side of the section: +1 just right of section_x, "
            "-1 just left"}),
        "section_label": (("section",), np.array(sections.labels), {
            "long_name": "section"}),
    }  # fmt: skip
