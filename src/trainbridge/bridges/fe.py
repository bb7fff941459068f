"""Finite-element bridge: an Euler-Bernoulli beam over one or more spans.

Cubic Hermite elements (two DOFs per node: deflection v, downward, and slope theta = dv/dx)
with the consistent mass matrix; element length at most `element_length` (default 0.5 m,
and at least 20 elements per span). Supports sit at the span ends, left to right:

    pinned                v = 0
    clamped               v = 0, theta = 0
    free                  nothing
    {spring: k}           vertical spring k (N/m)
    {rotational_spring: k}  v = 0 and a rotational spring k (N m/rad)
    {spring: k, rotational_spring: kr}  both springs

Modes from scipy.linalg.eigh on (K, M), only the subset needed, mass-normalised
(phi^T M phi = 1). Inside an element the shapes are the Hermite interpolants of the nodal
values (trainbridge.modal.HermiteBasis).
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from trainbridge._fields import as_number, within_physical
from trainbridge.bridges import damping as damping_rules
from trainbridge.bridges.base import (
    BridgeBase,
    _check_factor,
    _check_range,
    damping_of,
    frequency_range_of,
    output_points_of,
    section_points_of,
)
from trainbridge.bridges.torsion import (
    CrossSection,
    Torsion,
    cross_section_of,
    deck_mode_pick,
    torsion_of,
)
from trainbridge.errors import InputError
from trainbridge.modal import HermiteBasis, ModalBasis

SUPPORT_TYPES = ("pinned", "clamped", "free", "{spring: k}", "{rotational_spring: k}")
FIXED = math.inf


@dataclass(frozen=True)
class Section:
    """Mass per length m (kg/m) and bending stiffness EI (N m2) from x0 to x1 (m)."""

    x0: float
    x1: float
    mass_per_length: float
    bending_stiffness: float


@dataclass(frozen=True)
class Support:
    """Vertical and rotational stiffness of a support (N/m, N m/rad); inf = fixed."""

    vertical: float
    rotational: float = 0.0

    @property
    def label(self) -> str:
        def one(k: float, unit: str) -> str:
            return "fixed" if k == FIXED else f"{k:g} {unit}"

        if self.vertical == FIXED and self.rotational == 0:
            return "pinned"
        if self.vertical == FIXED and self.rotational == FIXED:
            return "clamped"
        if self.vertical == 0 and self.rotational == 0:
            return "free"
        return f"vertical {one(self.vertical, 'N/m')}, rotational {one(self.rotational, 'N m/rad')}"


@dataclass(frozen=True)
class FEBridge(BridgeBase, model="fe"):
    """Euler-Bernoulli beam over `spans` (m) with `sections` and `supports` (one per span end)."""

    span_lengths: tuple[float, ...]
    sections: tuple[Section, ...]
    supports: tuple[Support, ...]
    damping: damping_rules.Damping
    name: str = "fe-bridge"
    frequency_range: str = "en1991-2"
    output_points: tuple[float, ...] = ()
    section_points: tuple[float, ...] = ()  # m, sections besides the default ones
    element_length: float = 0.5
    #: what the file left to a default that an engineer should know (printed by the CLI)
    notes: tuple[str, ...] = ()
    #: St Venant torsion and the cross-section (trainbridge.bridges.torsion); None: a 2-D
    #: beam under one centred track
    torsion: Torsion | None = None
    cross_section: CrossSection | None = None

    def __post_init__(self) -> None:
        where = f"bridge '{self.name}'"
        if not self.span_lengths:
            raise InputError(f"{where}: field 'spans' must list at least one span length (m)")
        for i, s in enumerate(self.span_lengths):
            if not (math.isfinite(s) and s > 0):
                raise InputError(f"{where}: field 'spans' must hold lengths > 0 (m), "
                                 f"got spans[{i}] = {s!r}")  # fmt: skip
        if len(self.supports) != len(self.span_lengths) + 1:
            raise InputError(f"{where}: field 'supports' must list {len(self.span_lengths) + 1} "
                             f"supports (one per span end), got {len(self.supports)}")  # fmt: skip
        n_vertical = sum(s.vertical > 0 for s in self.supports)
        n_rotational = sum(s.rotational > 0 for s in self.supports)
        if n_vertical == 0 or (n_vertical == 1 and n_rotational == 0):
            raise InputError(f"{where}: the supports {[s.label for s in self.supports]} make a "
                             "mechanism: give at least two vertical supports, or one that is "
                             "also clamped")  # fmt: skip
        if not (math.isfinite(self.element_length) and self.element_length > 0):
            raise InputError(f"{where}: field 'element_length' must be > 0 (m)")
        _check_range(self.frequency_range, where)

    # --- geometry and mass
    @property
    def length(self) -> float:
        """Deck length over all spans (m)."""
        return float(sum(self.spans))

    @property
    def spans(self) -> tuple[float, ...]:
        return self.span_lengths

    @property
    def mass(self) -> float:
        """Total mass of the deck (kg)."""
        return float(sum((s.x1 - s.x0) * s.mass_per_length for s in self.sections))

    @property
    def nodes(self) -> np.ndarray:
        """Node positions (m): supports and section ends, every element <= element_length."""
        return _mesh(self.span_lengths, self.sections, self.element_length)[0]

    def _eigen(self, n_modes: int) -> tuple[np.ndarray, np.ndarray]:
        """omega (rad/s) and full mass-normalised DOF vectors (2 n_nodes, n) of n modes."""
        # a dozen modes at a time (cached), never more than the fewest free DOFs can give
        fewest_free = 2 * self.nodes.size - 2 * len(self.supports)
        n = max(n_modes, min(12 * math.ceil(n_modes / 12), fewest_free))
        omega, full = _eigen(self.span_lengths, self.sections, self.supports, self.element_length,
                             n, self.name)  # fmt: skip
        return omega[:n_modes], full[:, :n_modes]

    def frequencies(self, n_modes: int) -> np.ndarray:
        """f_n (Hz) of modes 1..n_modes (the bending modes; with coupled torsion, the
        bending-dominated ones)."""
        if self.torsion is not None and self.torsion.coupled:
            omega, _, bending = self._deck_eigen(n_modes, 0.0)
            return omega[bending][:n_modes] / (2 * np.pi)
        return self._eigen(n_modes)[0] / (2 * np.pi)

    def _deck_eigen(self, n_bending: int, f_cut: float):
        """The coupled bending-torsion modes (trainbridge.bridges.torsion): omega, the DOF
        vectors (3 n_nodes: v, slope per node, then theta per node) and whether each is
        bending-dominated, enough of them for n_bending bending ones and every torsion one up
        to f_cut (Hz)."""
        n_nodes = self.nodes.size
        n = min(3 * n_nodes - 3 * len(self.supports), max(12, 2 * n_bending + 6))
        while True:
            omega, full, bending = _deck_eigen(
                self.span_lengths,
                self.sections,
                self.supports,
                self.element_length,
                self.torsion,
                n,
                self.name,
            )
            enough = bending.sum() >= n_bending and (
                omega[~bending].size == 0 or omega[-1] > 2 * np.pi * f_cut)  # fmt: skip
            if enough or n >= 3 * n_nodes - 3 * len(self.supports):
                return omega, full, bending
            n = min(2 * n, 3 * n_nodes - 3 * len(self.supports))

    def _deck_modes_basis(self, n_bending: int, f_cut: float) -> ModalBasis:
        """The bending modes 1..n_bending and every torsion(-dominated) mode up to f_cut
        (Hz), on the axis: a LineBasis of Hermite (w) and linear (theta) shapes."""
        from trainbridge.modal import LinearBasis, LineBasis

        omega, full, bending = self._deck_eigen(n_bending, f_cut)
        pick = deck_mode_pick(omega, bending, n_bending, f_cut)
        n_nodes = self.nodes.size
        vec = full[:, pick]
        w, zeros = omega[pick], np.zeros(pick.size)
        vertical = HermiteBasis(w, zeros, self.length, self.nodes,
                                np.ascontiguousarray(vec[0 : 2 * n_nodes : 2]),
                                np.ascontiguousarray(vec[1 : 2 * n_nodes : 2]))  # fmt: skip
        rotation = LinearBasis(w, zeros, self.length, self.nodes,
                               np.ascontiguousarray(vec[2 * n_nodes :]))  # fmt: skip
        return LineBasis(w, zeros, self.length, vertical, rotation, 0.0, ~bending[pick])

    def torsion_influence(self, x: np.ndarray, s: np.ndarray) -> np.ndarray:
        """theta (rad) at x (m) for a unit torque (N m) at each s (m): the torsion
        elements' statics K_t theta = T (linear shape functions, exact at the nodes for a
        point torque), read linearly between the nodes; (s.size, x.size)."""
        flex = _torsion_flexibility(self.span_lengths, self.sections, self.supports,
                                    self.element_length, self.torsion)  # fmt: skip
        nodes = self.nodes

        def weights(points: np.ndarray) -> np.ndarray:
            points = np.asarray(points, float).reshape(-1)
            out = np.zeros((points.size, nodes.size))
            on = (points >= 0) & (points <= self.length)
            e = np.clip(np.searchsorted(nodes, points, side="right") - 1, 0, nodes.size - 2)
            u = (points - nodes[e]) / (nodes[e + 1] - nodes[e])
            rows = np.arange(points.size)
            out[rows, e] = np.where(on, 1 - u, 0.0)
            out[rows, e + 1] += np.where(on, u, 0.0)
            return out

        return weights(s) @ flex @ weights(x).T

    def _shapes_basis(self, n_modes: int) -> ModalBasis:
        omega, full = self._eigen(n_modes)
        return HermiteBasis(omega, np.zeros(n_modes), self.length, self.nodes,
                            np.ascontiguousarray(full[0::2]),
                            np.ascontiguousarray(full[1::2]))  # fmt: skip

    def support_reactions(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """From the FE statics (exact at the nodes for point loads), tabulated every
        REACTION_STEP m along the deck and interpolated linearly (the reactions are smooth
        functions of the load's position); 0 for a load off the deck."""
        s = np.asarray(s, dtype=float).reshape(-1)
        grid_r, grid_c = _reactions(self.span_lengths, self.sections, self.supports,
                                    self.element_length)  # fmt: skip
        n = grid_r.shape[0] - 1
        pos = np.clip(s, 0.0, self.length) / self.length * n
        j = np.minimum(np.floor(pos).astype(np.int64), n - 1)
        frac = (pos - j)[:, None]
        on = ((s >= 0.0) & (s <= self.length))[:, None]
        return tuple(np.where(on, (1 - frac) * g[j] + frac * g[j + 1], 0.0)
                     for g in (grid_r, grid_c))  # fmt: skip

    def bending_stiffness_at(self, x: np.ndarray, side: np.ndarray) -> np.ndarray:
        x = np.asarray(x, dtype=float).reshape(-1)
        side = np.broadcast_to(np.asarray(side), x.shape)
        out = np.empty(x.shape)
        for i, (xi, si) in enumerate(zip(x, side, strict=True)):
            inside = [sec for sec in self.sections if
                      (sec.x0 <= xi < sec.x1 if si > 0 else sec.x0 < xi <= sec.x1)]  # fmt: skip
            out[i] = (inside or [self.sections[-1 if si > 0 else 0]])[0].bending_stiffness
        return out

    def mass_per_length_at(self, x: np.ndarray) -> np.ndarray:
        """m (kg/m) at each x (m): the section's that holds x (the first, at a boundary)."""
        x = np.asarray(x, dtype=float)
        out = np.full(x.shape, self.sections[-1].mass_per_length)
        for sec in reversed(self.sections):
            out = np.where((x >= sec.x0) & (x <= sec.x1), sec.mass_per_length, out)
        return out

    def with_ei_factor(self, factor: float) -> FEBridge:
        """The same bridge with EI multiplied by `factor` everywhere (section 3.4)."""
        _check_factor(factor)
        sections = tuple(dataclasses.replace(s, bending_stiffness=s.bending_stiffness * factor)
                         for s in self.sections)  # fmt: skip
        return dataclasses.replace(self, sections=sections)

    def with_mass_factor(self, factor: float) -> FEBridge:
        """The same bridge with the mass per length (and I_m) multiplied by `factor`."""
        _check_factor(factor, "mass_factor")
        sections = tuple(dataclasses.replace(s, mass_per_length=s.mass_per_length * factor)
                         for s in self.sections)  # fmt: skip
        torsion = None if self.torsion is None else self.torsion.scaled_mass(factor)
        return dataclasses.replace(
            self, sections=sections, damping=self.damping.at_mass_factor(factor),
            torsion=torsion,
        )  # fmt: skip

    @classmethod
    def from_data(
        cls, data: dict[str, Any], where: str, name: str, folder: Path | None = None
    ) -> FEBridge:
        """An FE bridge from a parsed bridge file (`model: fe`; `folder` unused)."""
        spans = data.get("spans")
        if not isinstance(spans, list) or not spans:
            raise InputError(f"{where}: field 'spans' must list the span lengths (m), "
                             "e.g. [20, 20]")  # fmt: skip
        spans = [_number(s, f"{where}: field 'spans[{i}]'", "m") for i, s in enumerate(spans)]
        length = sum(spans)
        sections = _sections(data, where, spans)
        supports = _supports(data.get("supports"), where, len(spans))
        element_length = _number(data.get("element_length", 0.5),
                                 f"{where}: field 'element_length'", "m")  # fmt: skip
        fields = dict(
            damping=damping_of(data, where, max(spans)),  # Table 6.6 at the largest span
            frequency_range=frequency_range_of(data, where),
            output_points=output_points_of(data, where, length),
            section_points=section_points_of(data, where, length),
        )
        uniform = sections[0].mass_per_length if len({s.mass_per_length for s in sections}) == 1 \
            else None  # fmt: skip
        fields["torsion"] = torsion_of(data.get("torsion"), where, len(spans) + 1, uniform)
        fields["cross_section"] = cross_section_of(data.get("cross_section"), where)
        try:
            notes = (
                ()
                if "supports" in data
                else (f"{where}: no 'supports' given: pinned at all {len(spans) + 1} span ends",)
            )
            return cls(span_lengths=tuple(spans), sections=sections, supports=supports, notes=notes,
                       name=name, element_length=float(element_length), **fields)  # fmt: skip
        except InputError as exc:
            raise InputError(f"{where}: {str(exc).split(': ', 1)[-1]}") from None


def _element_matrices(h: float, m: float, ei: float) -> tuple[np.ndarray, np.ndarray]:
    """Stiffness (N/m) and consistent mass (kg) of a Hermite beam element of length h,
    DOFs (v0, theta0, v1, theta1)."""
    k = np.array(
        [
            [12, 6 * h, -12, 6 * h],
            [6 * h, 4 * h * h, -6 * h, 2 * h * h],
            [-12, -6 * h, 12, -6 * h],
            [6 * h, 2 * h * h, -6 * h, 4 * h * h],
        ]
    )
    mass = np.array(
        [
            [156, 22 * h, 54, -13 * h],
            [22 * h, 4 * h * h, 13 * h, -3 * h * h],
            [54, 13 * h, 156, -22 * h],
            [-13 * h, -3 * h * h, -22 * h, 4 * h * h],
        ]
    )
    return ei / h**3 * k, m * h / 420 * mass


@lru_cache(maxsize=32)
def _mesh(spans: tuple[float, ...], sections: tuple[Section, ...], element_length: float
          ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:  # fmt: skip
    """Nodes (m) and the global K (N/m), M (kg) of the beam, supports not yet applied."""
    ends = np.concatenate([[0.0], np.cumsum(spans)])
    breaks = np.unique(np.concatenate([ends, [s.x0 for s in sections], [s.x1 for s in sections]]))
    h_max = min(element_length, min(spans) / 20.0)
    parts = [np.linspace(a, b, max(1, math.ceil((b - a) / h_max - 1e-9)) + 1)[:-1]
             for a, b in itertools.pairwise(breaks)]  # fmt: skip
    x = np.concatenate([*parts, [breaks[-1]]])
    n_dof = 2 * x.size
    k_glob = np.zeros((n_dof, n_dof))
    m_glob = np.zeros((n_dof, n_dof))
    for e, (h, xm) in enumerate(zip(np.diff(x), 0.5 * (x[:-1] + x[1:]), strict=True)):
        sec = next(s for s in sections if s.x0 <= xm <= s.x1)
        m, ei = sec.mass_per_length, sec.bending_stiffness
        ke, me = _element_matrices(h, m, ei)
        idx = slice(2 * e, 2 * e + 4)
        k_glob[idx, idx] += ke
        m_glob[idx, idx] += me
    return x, k_glob, m_glob


def _supported(
    x: np.ndarray, k_beam: np.ndarray, spans: tuple[float, ...], supports: tuple[Support, ...]
) -> tuple[np.ndarray, np.ndarray, list[int]]:
    """The stiffness with the supports' springs added (a copy), the free DOFs (the fixed
    ones removed) and the support nodes, left to right."""
    k = k_beam.copy()
    ends = np.concatenate([[0.0], np.cumsum(spans)])
    nodes = [int(np.argmin(np.abs(x - xs))) for xs in ends]
    fixed = []
    for node, sup in zip(nodes, supports, strict=True):
        for dof, stiff in ((2 * node, sup.vertical), (2 * node + 1, sup.rotational)):
            if stiff == FIXED:
                fixed.append(dof)
            else:
                k[dof, dof] += stiff
    return k, np.setdiff1d(np.arange(2 * x.size), fixed), nodes


@lru_cache(maxsize=32)
def _eigen(
    spans: tuple[float, ...],
    sections: tuple[Section, ...],
    supports: tuple[Support, ...],
    element_length: float,
    n_modes: int,
    name: str,
) -> tuple[np.ndarray, np.ndarray]:
    """omega (rad/s) and full mass-normalised DOF vectors (2 n_nodes, n) of the first n modes
    (cached: the damping and EI handles make new bridge objects with the same matrices)."""
    from scipy.linalg import eigh

    x, k_beam, m_glob = _mesh(spans, sections, element_length)
    k_glob, free, _ = _supported(x, k_beam, spans, supports)
    if n_modes > free.size:
        raise InputError(f"bridge '{name}': {n_modes} modes asked for, the mesh has "
                         f"{free.size} DOFs; use a shorter element_length")  # fmt: skip
    lam, vec = eigh(k_glob[np.ix_(free, free)], m_glob[np.ix_(free, free)],
                    subset_by_index=[0, n_modes - 1])  # fmt: skip
    if lam[0] <= 1e-9 * max(1.0, abs(lam[-1])):
        raise InputError(f"bridge '{name}': the supports make a mechanism (a mode of zero "
                         "frequency)")  # fmt: skip
    full = np.zeros((2 * x.size, n_modes))
    full[free] = vec
    # sign: the first node beyond half the largest deflection deflects downward (+)
    values = full[0::2]
    first = np.argmax(np.abs(values) > 0.5 * np.abs(values).max(axis=0), axis=0)
    full *= np.sign(values[first, np.arange(n_modes)])
    full.flags.writeable = False
    return np.sqrt(lam), full


def _torsion_matrices(x: np.ndarray, sections: tuple[Section, ...], torsion: Torsion
                      ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:  # fmt: skip
    """The torsion elements (linear shape functions) on the beam's nodes x: stiffness K_t
    (N m / rad), mass M_t (kg m2) and the coupling C (n_bending_dofs, n_nodes) of the mass
    centre's offset, integral of m y_m N_w^T N_theta (Gauss, exact)."""
    n = x.size
    k_t, m_t, c = np.zeros((n, n)), np.zeros((n, n)), np.zeros((2 * n, n))
    gauss, weights = np.polynomial.legendre.leggauss(4)
    xi, wq = 0.5 * (gauss + 1.0), 0.5 * weights
    for e, (h, xm) in enumerate(zip(np.diff(x), 0.5 * (x[:-1] + x[1:]), strict=True)):
        idx = slice(e, e + 2)
        k_t[idx, idx] += torsion.stiffness / h * np.array([[1.0, -1.0], [-1.0, 1.0]])
        m_t[idx, idx] += torsion.inertia * h / 6 * np.array([[2.0, 1.0], [1.0, 2.0]])
        if torsion.coupled:
            m = next(s for s in sections if s.x0 <= xm <= s.x1).mass_per_length
            n_w = _hermite(xi, h)  # (4, q)
            n_t = np.stack([1 - xi, xi])  # (2, q)
            c[2 * e : 2 * e + 4, idx] += m * torsion.mass_offset * h * (n_w * wq) @ n_t.T
    return k_t, m_t, c


@lru_cache(maxsize=32)
def _deck_eigen(spans: tuple[float, ...], sections: tuple[Section, ...],
                supports: tuple[Support, ...], element_length: float, torsion: Torsion,
                n_modes: int, name: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:  # fmt: skip
    """omega (rad/s), mass-normalised DOF vectors (3 n_nodes, n: v and slope per node, then
    theta) and the bending-dominated flags of the first n modes of the beam with torsion."""
    from scipy.linalg import eigh

    x, k_beam, m_beam = _mesh(spans, sections, element_length)
    k_bend, free_b, nodes = _supported(x, k_beam, spans, supports)
    k_t, m_t, c = _torsion_matrices(x, sections, torsion)
    n_b, n = 2 * x.size, x.size
    k = np.block([[k_bend, np.zeros((n_b, n))], [np.zeros((n, n_b)), k_t]])
    mass = np.block([[m_beam, c], [c.T, m_t]])
    forks = [n_b + node for node, fork in zip(nodes, torsion.fork(len(nodes)), strict=True)
             if fork]  # fmt: skip
    free = np.concatenate([free_b, np.setdiff1d(np.arange(n_b, n_b + n), forks)])
    n_modes = min(n_modes, free.size)
    lam, vec = eigh(k[np.ix_(free, free)], mass[np.ix_(free, free)],
                    subset_by_index=[0, n_modes - 1])  # fmt: skip
    if lam[0] <= 1e-9 * max(1.0, abs(lam[-1])):
        raise InputError(f"bridge '{name}': the supports make a mechanism (a mode of zero "
                         "frequency)")  # fmt: skip
    full = np.zeros((n_b + n, n_modes))
    full[free] = vec
    share = np.einsum("in,ij,jn->n", full[:n_b], m_beam, full[:n_b])
    bending = share >= 0.5

    # sign, as the beam's: the first node beyond half the largest deflection (bending) or
    # rotation (torsion) moves positive
    def first_half(part: np.ndarray) -> np.ndarray:
        return np.argmax(np.abs(part) > 0.5 * np.abs(part).max(axis=0), axis=0)

    row = np.where(bending, 2 * first_half(full[0:n_b:2]), n_b + first_half(full[n_b:]))
    full *= np.sign(full[row, np.arange(n_modes)])
    full.flags.writeable = False
    return np.sqrt(lam), full, bending


@lru_cache(maxsize=32)
def _torsion_flexibility(spans: tuple[float, ...], sections: tuple[Section, ...],
                         supports: tuple[Support, ...], element_length: float,
                         torsion: Torsion) -> np.ndarray:  # fmt: skip
    """The inverse of the torsion elements' stiffness on the free (not fork) nodes, zero
    rows and columns at the forks: theta at the nodes for unit nodal torques."""
    x, _, _ = _mesh(spans, sections, element_length)
    k_t, _, _ = _torsion_matrices(x, sections, Torsion(torsion.stiffness, torsion.inertia))
    ends = np.concatenate([[0.0], np.cumsum(spans)])
    nodes = [int(np.argmin(np.abs(x - xs))) for xs in ends]
    forks = [node for node, fork in zip(nodes, torsion.fork(len(nodes)), strict=True) if fork]
    free = np.setdiff1d(np.arange(x.size), forks)
    flex = np.zeros((x.size, x.size))
    flex[np.ix_(free, free)] = np.linalg.inv(k_t[np.ix_(free, free)])
    flex.flags.writeable = False
    return flex


#: Step (m) of the tabulated support reactions of an FE bridge (interpolated between).
REACTION_STEP = 0.01


def _hermite(xi: np.ndarray, h: float) -> np.ndarray:
    """Hermite shape functions at xi = a / h in [0, 1] (consistent nodal loads of a unit
    point load), shape (4, xi.size): v0, theta0, v1, theta1."""
    return np.stack([1 - 3 * xi**2 + 2 * xi**3, h * (xi - 2 * xi**2 + xi**3),
                     3 * xi**2 - 2 * xi**3, h * (xi**3 - xi**2)])  # fmt: skip


@lru_cache(maxsize=32)
def _reactions(
    spans: tuple[float, ...],
    sections: tuple[Section, ...],
    supports: tuple[Support, ...],
    element_length: float,
) -> tuple[np.ndarray, np.ndarray]:
    """Upward reactions and reaction couples (n_grid, n_supports) of a unit downward load at
    s = 0, REACTION_STEP, ..., L: K u = F with the consistent load vector F (exact nodal
    displacements for a point load), then the support forces K_beam u - F."""
    x, k_beam, _ = _mesh(spans, sections, element_length)
    k, free, nodes = _supported(x, k_beam, spans, supports)
    length = float(sum(spans))
    s = np.linspace(0.0, length, max(2, round(length / REACTION_STEP)) + 1)
    e = np.clip(np.searchsorted(x, s, side="right") - 1, 0, x.size - 2)
    h = np.diff(x)[e]
    shape = _hermite((s - x[e]) / h, 1.0) * np.stack([np.ones_like(h), h, np.ones_like(h), h])
    load = np.zeros((2 * x.size, s.size))
    cols = np.arange(s.size)
    for i in range(4):
        np.add.at(load, (2 * e + i, cols), shape[i])
    u = np.zeros_like(load)
    u[free] = np.linalg.solve(k[np.ix_(free, free)], load[free])
    force = k_beam @ u - load  # what the supports apply, downward / in theta
    rows_v = [2 * n for n in nodes]
    rows_c = [2 * n + 1 for n in nodes]
    return np.ascontiguousarray(-force[rows_v].T), np.ascontiguousarray(force[rows_c].T)


def _number(value: Any, where: str, unit: str) -> float:
    number = as_number(value)
    if number is None or not (math.isfinite(number) and number > 0):
        raise InputError(f"{where} must be a number > 0 ({unit}), got {value!r}")
    return number


def _per_span(data: dict[str, Any], key: str, where: str, spans: list[float], unit: str):
    values = _given_per_span(data, key, where, spans, unit)
    listed = isinstance(data.get(key), list)
    for i, v in enumerate(values):
        within_physical(key, v, f"{where}: field '{key}" + (f"[{i}]'" if listed else "'"))
    return values


def _given_per_span(data: dict[str, Any], key: str, where: str, spans: list[float],
                    unit: str) -> list[float]:  # fmt: skip
    value = data.get(key)
    if value is None:
        raise InputError(f"{where}: field '{key}' is missing (one value in {unit}, one per "
                         "span, or use 'sections')")  # fmt: skip
    if isinstance(value, list):
        if len(value) != len(spans):
            raise InputError(f"{where}: field '{key}' must give one value or one per span "
                             f"({len(spans)}), got {len(value)}")  # fmt: skip
        return [_number(v, f"{where}: field '{key}[{i}]'", unit) for i, v in enumerate(value)]
    return [_number(value, f"{where}: field '{key}'", unit)] * len(spans)


def _sections(data: dict[str, Any], where: str, spans: list[float]) -> tuple[Section, ...]:
    ends = np.concatenate([[0.0], np.cumsum(spans)])
    if "sections" not in data:
        ms = _per_span(data, "mass_per_length", where, spans, "kg/m")
        eis = _per_span(data, "bending_stiffness", where, spans, "N m2")
        return tuple(Section(float(a), float(b), m, ei)
                     for a, b, m, ei in zip(ends[:-1], ends[1:], ms, eis, strict=True))  # fmt: skip
    if "mass_per_length" in data or "bending_stiffness" in data:
        raise InputError(f"{where}: give 'sections' or 'mass_per_length' and "
                         "'bending_stiffness', not both")  # fmt: skip
    raw = data["sections"]
    if not isinstance(raw, list) or not raw:
        raise InputError(f"{where}: field 'sections' must list {{from, to, m, EI}} segments")
    out = []
    at = 0.0
    for i, seg in enumerate(raw):
        here = f"{where}: field 'sections[{i}]'"
        if not isinstance(seg, dict) or set(seg) != {"from", "to", "m", "EI"}:
            raise InputError(f"{here} must be a mapping with from, to (m), m (kg/m), EI (N m2)")
        x0, x1 = (math.nan if as_number(seg[k]) is None else as_number(seg[k])
                  for k in ("from", "to"))  # fmt: skip
        if not (abs(x0 - at) <= 1e-9 * max(1.0, at) and x1 > x0):
            raise InputError(f"{here}: segments must follow each other from 0 without gaps "
                             f"or overlaps (expected from = {at:g} and to > from)")  # fmt: skip
        m = within_physical("mass_per_length", _number(seg["m"], f"{here}.m", "kg/m"),
                            f"{here}.m")  # fmt: skip
        ei = within_physical("bending_stiffness", _number(seg["EI"], f"{here}.EI", "N m2"),
                             f"{here}.EI")  # fmt: skip
        out.append(Section(at, x1, m, ei))
        at = x1
    if abs(at - ends[-1]) > 1e-9 * max(1.0, ends[-1]):
        raise InputError(f"{where}: field 'sections' must end at the deck end {ends[-1]:g} m, "
                         f"ends at {at:g} m")  # fmt: skip
    return tuple(out)


def _supports(raw: Any, where: str, n_spans: int) -> tuple[Support, ...]:
    if raw is None:
        return tuple(Support(FIXED) for _ in range(n_spans + 1))
    if not isinstance(raw, list):
        raise InputError(f"{where}: field 'supports' must list one support per span end")
    if len(raw) != n_spans + 1:
        raise InputError(f"{where}: field 'supports' must list {n_spans + 1} supports (one per "
                         f"span end), got {len(raw)}")  # fmt: skip
    out = []
    for i, item in enumerate(raw):
        here = f"{where}: field 'supports[{i}]'"
        named = {"pinned": Support(FIXED), "clamped": Support(FIXED, FIXED),
                 "free": Support(0.0)}  # fmt: skip
        if isinstance(item, str) and item in named:
            out.append(named[item])
        elif isinstance(item, dict) and item and set(item) <= {"spring", "rotational_spring"}:
            kv = _number(item["spring"], f"{here}.spring", "N/m") if "spring" in item else FIXED
            kr = (_number(item["rotational_spring"], f"{here}.rotational_spring", "N m/rad")
                  if "rotational_spring" in item else 0.0)  # fmt: skip
            out.append(Support(kv, kr))
        else:
            raise InputError(f"{here} must be one of {', '.join(SUPPORT_TYPES)}, got {item!r}")
    return tuple(out)
