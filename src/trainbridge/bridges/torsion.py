"""Torsion of the deck and its cross-section: the tracks and the lines across the deck.

A deck with a `torsion:` block in its bridge file is a beam that bends and twists about
its reference axis (the shear centre): St Venant torsion (no warping), torsional stiffness
GJ (N m2), mass moment of inertia per length about the axis I_m (kg m = kg m2 / m), fork
supports (no rotation about the deck axis at a bearing) unless a support is declared
`free` in torsion. The mass centre may sit y_m (m) off the axis: the mass then couples
bending and torsion (M = [[m, m y_m], [m y_m, I_m]] per length); a symmetric deck (y_m = 0)
has bending and torsional modes apart.

Coordinates across the deck: y (m) from the reference axis, positive towards the side the
file calls positive (e.g. the right looking along x); a track's eccentricity e_i and an
output line's y are measured so. The vertical displacement (downward positive) on a line
at y is w + y theta; an axle load P on a track at e drives mode n by P (v_n(x) + e r_n(x))
(trainbridge.modal.LineBasis). Twist (EN 1990 A2.4.4.2.2): the difference of the rails'
level over 3 m, t = s (theta(x) - theta(x + 3 m)) at the gauge s = 1.435 m.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from trainbridge._fields import as_number
from trainbridge.errors import InputError

#: EN 1990 A2.4.4.2.2: the twist is measured over 3 m at the track gauge s (m)
TWIST_LENGTH = 3.0
GAUGE = 1.435
TORSION_SUPPORTS = ("fork", "free")
#: What no deck can have (refused): GJ (N m2) and I_m (kg m), the tool's wide bounds
GJ_BOUNDS = (1.0e5, 1.0e15)
INERTIA_BOUNDS = (10.0, 1.0e8)


@dataclass(frozen=True)
class Torsion:
    """St Venant torsion of the deck: GJ (N m2), I_m (kg m) about the reference axis, the
    mass centre's offset y_m (m), and per support 'fork' (theta = 0) or 'free'."""

    stiffness: float
    inertia: float
    mass_offset: float = 0.0
    supports: tuple[str, ...] = ()  # () : fork at every support

    @property
    def coupled(self) -> bool:
        return self.mass_offset != 0.0

    def fork(self, n_supports: int) -> tuple[bool, ...]:
        """Whether each of the n supports holds the rotation (fork)."""
        if not self.supports:
            return (True,) * n_supports
        return tuple(s == "fork" for s in self.supports)

    def scaled_mass(self, factor: float) -> Torsion:
        """I_m scaled with the mass (EN 1991-2 6.4.6.3.2's mass estimates)."""
        return Torsion(self.stiffness, self.inertia * factor, self.mass_offset, self.supports)

    def describe(self) -> str:
        offset = f", mass centre {self.mass_offset:g} m off the axis" if self.coupled else ""
        forks = "fork supports" if not self.supports else "supports " + "/".join(self.supports)
        return (f"torsion GJ = {self.stiffness:.4g} N m2, I_m = {self.inertia:.4g} kg m, "
                f"{forks}{offset}")  # fmt: skip


@dataclass(frozen=True)
class CrossSection:
    """Where the tracks are and where the response is read, across the deck (m from the
    reference axis): track eccentricities, named output lines (the deck edges by default,
    from the width), the gauge of the twist."""

    tracks: tuple[float, ...] = (0.0,)
    lines: tuple[tuple[str, float], ...] = ()
    gauge: float = GAUGE
    width: float = math.nan

    @property
    def output_lines(self) -> tuple[tuple[str, float], ...]:
        """Every line the deck acceleration is read on: the tracks' and the named lines."""
        out = [(f"track_{i + 1}", e) for i, e in enumerate(self.tracks)]
        out += [(n, y) for n, y in self.lines if all(abs(y - o) > 1e-9 for _, o in out)]
        return tuple(out)

    def describe(self) -> str:
        tracks = ", ".join(f"{e:+g} m" for e in self.tracks)
        lines = ", ".join(f"{n} {y:+g} m" for n, y in self.lines)
        return f"{len(self.tracks)} track(s) at {tracks}" + (f"; lines {lines}" if lines else "")


def torsion_of(data: Any, where: str, n_supports: int, mass_per_length: float | None
               ) -> Torsion | None:  # fmt: skip
    """A bridge file's `torsion:` block (None where absent): torsional_stiffness (N m2),
    mass_moment_of_inertia (kg m) or radius_of_gyration (m, with the mass per length:
    I_m = m r^2), mass_offset (m), supports (one per support, fork or free)."""
    if data is None:
        return None
    field_ = f"{where}: field 'torsion"
    known = {"torsional_stiffness", "mass_moment_of_inertia", "radius_of_gyration",
             "mass_offset", "supports"}  # fmt: skip
    if not isinstance(data, dict) or set(data) - known:
        raise InputError(f"{field_}' must be a mapping of {', '.join(sorted(known))}, got "
                         f"{data!r}")  # fmt: skip

    def number(key: str, low: float, high: float, unit: str) -> float:
        v = as_number(data.get(key))
        if v is None or not math.isfinite(v):
            raise InputError(f"{field_}.{key}' must be a number ({unit}), got {data.get(key)!r}")
        if not low <= v <= high:
            raise InputError(f"{field_}.{key}' must be from {low:g} to {high:g} {unit}, got "
                             f"{v:g}")  # fmt: skip
        return float(v)

    gj = number("torsional_stiffness", *GJ_BOUNDS, "N m2")
    if ("mass_moment_of_inertia" in data) == ("radius_of_gyration" in data):
        raise InputError(f"{field_}': give mass_moment_of_inertia (kg m) or radius_of_gyration "
                         "(m), one of them")  # fmt: skip
    if "radius_of_gyration" in data:
        if mass_per_length is None:
            raise InputError(f"{field_}.radius_of_gyration' needs a uniform mass_per_length; "
                             "give mass_moment_of_inertia (kg m)")  # fmt: skip
        inertia = mass_per_length * number("radius_of_gyration", 0.05, 50.0, "m") ** 2
    else:
        inertia = number("mass_moment_of_inertia", *INERTIA_BOUNDS, "kg m")
    offset = number("mass_offset", -20.0, 20.0, "m") if "mass_offset" in data else 0.0
    supports = data.get("supports", [])
    if isinstance(supports, str):
        supports = [supports] * n_supports
    if not isinstance(supports, list) or (
        supports
        and (len(supports) != n_supports or any(s not in TORSION_SUPPORTS for s in supports))
    ):
        raise InputError(f"{field_}.supports' must list {n_supports} of "
                         f"{', '.join(TORSION_SUPPORTS)} (one per support), or one for all, "
                         f"got {data.get('supports')!r}")  # fmt: skip
    if supports and sum(s == "fork" for s in supports) == 0:
        raise InputError(f"{field_}.supports': at least one support must be a fork (else the "
                         "deck spins freely about its axis)")  # fmt: skip
    return Torsion(gj, inertia, offset, tuple(supports))


def cross_section_of(data: Any, where: str) -> CrossSection | None:
    """A bridge file's `cross_section:` block (None where absent): tracks (eccentricities,
    m), width (m: lines edge_left, edge_right at -width/2, +width/2), lines ({name: y}),
    gauge (m, default 1.435)."""
    if data is None:
        return None
    field_ = f"{where}: field 'cross_section"
    known = {"tracks", "width", "lines", "gauge"}
    if not isinstance(data, dict) or set(data) - known:
        raise InputError(f"{field_}' must be a mapping of {', '.join(sorted(known))}, got "
                         f"{data!r}")  # fmt: skip
    tracks = data.get("tracks", [0.0])
    values = [as_number(t) for t in (tracks if isinstance(tracks, list) else [tracks])]
    if not values or any(v is None or not (math.isfinite(v) and abs(v) <= 30) for v in values):
        raise InputError(f"{field_}.tracks' must list the tracks' eccentricities from the axis "
                         f"(m, within +-30 m), got {tracks!r}")  # fmt: skip
    lines: list[tuple[str, float]] = []
    width = math.nan
    if "width" in data:
        width = as_number(data["width"])
        if width is None or not (math.isfinite(width) and 1.0 <= width <= 60.0):
            raise InputError(f"{field_}.width' must be the deck's width, 1 to 60 m, got "
                             f"{data['width']!r}")  # fmt: skip
        lines += [("edge_left", -width / 2), ("edge_right", width / 2)]
    given = data.get("lines", {})
    if not isinstance(given, dict) or any(as_number(v) is None for v in given.values()):
        raise InputError(f"{field_}.lines' must map names to positions across the deck (m), "
                         f"got {given!r}")  # fmt: skip
    lines += [(str(k), float(as_number(v))) for k, v in given.items()]
    gauge = as_number(data.get("gauge", GAUGE))
    if gauge is None or not (0.5 <= gauge <= 2.0):
        raise InputError(f"{field_}.gauge' must be the track gauge, 0.5 to 2 m, got "
                         f"{data.get('gauge')!r}")  # fmt: skip
    if math.isfinite(width):  # the tracks' rails and the named lines on the deck
        half = width / 2
        off = [v for v in values if abs(v) + gauge / 2 > half + 1e-9]
        if off:
            raise InputError(f"{field_}.tracks' must lie on the deck: each track's rails, e "
                             f"+- gauge/2 ({gauge:g} m), within +-width/2 = +-{half:g} m; the "
                             f"track at {off[0]:+g} m is not")  # fmt: skip
        off_lines = [(n, y) for n, y in lines[2:] if abs(y) > half + 1e-9]
        if off_lines:
            name, y = off_lines[0]
            raise InputError(f"{field_}.lines' must lie on the deck, within +-width/2 = "
                             f"+-{half:g} m; '{name}' at {y:+g} m is not")  # fmt: skip
    return CrossSection(tuple(float(v) for v in values), tuple(lines), float(gauge),
                        float(width))  # fmt: skip


def deck_mode_pick(omega: np.ndarray, bending: np.ndarray, n_bending: int,
                   f_cut: float) -> np.ndarray:  # fmt: skip
    """Which of a deck's coupled modes (omega rad/s, bending-dominated flags, in increasing
    frequency) a track's loads drive (BridgeBase.deck_modes): the first n_bending bending
    ones and every torsion(-dominated) one up to f_cut (Hz), in the order of the modes."""
    bend = np.flatnonzero(bending)[:n_bending]
    tors = np.flatnonzero(~bending & (omega <= 2 * np.pi * f_cut * (1 + 1e-12)))
    return np.sort(np.concatenate([bend, tors]))


def within(key: str, value: float, where: str) -> float:
    """A GJ or I_m given in code (a line's row), within the bounds a file's would be."""
    low, high = {"torsional_stiffness": GJ_BOUNDS, "mass_moment_of_inertia": INERTIA_BOUNDS}[key]
    if not low <= value <= high:
        raise InputError(f"{where}: field '{key}' must be from {low:g} to {high:g}, got "
                         f"{value:g}")  # fmt: skip
    return value


@dataclass(frozen=True)
class SpanModes:
    """The modes of a uniform simply supported span with fork supports, per harmonic k:
    the bending-dominated and the torsion-dominated one (exact: both are sin(k pi x / L)
    in w and theta; with y_m != 0 a 2x2 eigenproblem per k couples them)."""

    omega: np.ndarray  # (n,) rad/s, increasing
    harmonic: np.ndarray  # (n,) k
    vertical: np.ndarray  # (n,) amplitude of w (kg^-1/2)
    rotation: np.ndarray  # (n,) amplitude of theta (rad kg^-1/2 m^-1)
    bending: np.ndarray = field(default_factory=lambda: np.zeros(0, bool))  # (n,) dominated


def span_modes(length: float, m: float, ei: float, torsion: Torsion, k_max: int) -> SpanModes:
    """Both families of modes of harmonics 1..k_max (module docstring), each mass-normalised
    ((L / 2) (m a^2 + 2 m y_m a b + I_m b^2) = 1), sorted by frequency."""
    k = np.arange(1, k_max + 1, dtype=float)
    wave = k * np.pi / length
    gj, im, ym = torsion.stiffness, torsion.inertia, torsion.mass_offset
    rows = []
    for kk, w in zip(k, wave, strict=True):
        stiff = np.diag([ei * w**4, gj * w**2])
        mass = np.array([[m, m * ym], [m * ym, im]])
        if ym == 0.0:
            lam, vec = np.array([stiff[0, 0] / m, stiff[1, 1] / im]), np.eye(2)
        else:
            from scipy.linalg import eigh

            lam, vec = eigh(stiff, mass)
        for j in range(2):
            a, b = vec[:, j]
            norm = math.sqrt(0.5 * length * (m * a * a + 2 * m * ym * a * b + im * b * b))
            a, b = a / norm, b / norm
            share = m * a * a / (m * a * a + 2 * m * ym * a * b + im * b * b)
            if (a if share >= 0.5 else b) < 0:  # the dominant part positive
                a, b = -a, -b
            rows.append((math.sqrt(lam[j]), kk, a, b, share >= 0.5))
    rows.sort(key=lambda r: r[0])
    omega, harmonic, a, b, dominated = (np.array(c) for c in zip(*rows, strict=True))
    return SpanModes(omega, harmonic, a, b, dominated.astype(bool))
