"""The analytic bridge: a uniform simply supported Euler-Bernoulli span (Liu et al. 2009,
eqs. 1-2),

    phi_n(x) = sqrt(2 / (m L)) sin(n pi x / L),    omega_n = (n pi / L)^2 sqrt(EI / m).

What a bridge file without `model:` (or with `model: analytic`) describes.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import InitVar, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from trainbridge._fields import as_number, positive, within_physical
from trainbridge.bridges import damping as damping_rules
from trainbridge.bridges.base import (
    DEFAULT_BRIDGE_FILE,
    BridgeBase,
    _check_factor,
    _check_range,
    damping_of,
    frequency_range_of,
    load_bridge,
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
from trainbridge.modal import ModalBasis, SineBasis

#: Damping ratio of a `Bridge` made without one (the paper's 2 %).
DEFAULT_DAMPING_RATIO = 0.02


@dataclass(frozen=True)
class Bridge(BridgeBase, model="analytic"):
    """Uniform simply supported beam (analytic modes).

    length: span L (m); mass_per_length: m (kg/m); bending_stiffness: EI (N m2);
    damping_ratio: modal damping zeta (-) in every mode (default 0.02), or `damping`, a
    rule (not both). The bridge keeps one damping state, `damping`; `damping_ratio` reads
    it back (NaN where the modes differ).
    """

    length: float
    mass_per_length: float
    bending_stiffness: float
    damping_ratio: InitVar[float | None] = None
    name: str = "bridge"
    damping: damping_rules.Damping | None = None
    frequency_range: str = "en1991-2"
    output_points: tuple[float, ...] = ()
    section_points: tuple[float, ...] = ()  # m, sections besides the default ones
    #: St Venant torsion and the cross-section (trainbridge.bridges.torsion); None: a 2-D
    #: beam under one centred track
    torsion: Torsion | None = None
    cross_section: CrossSection | None = None

    def __post_init__(self, damping_ratio: float | None) -> None:
        for field, unit in (
            ("length", "m"),
            ("mass_per_length", "kg/m"),
            ("bending_stiffness", "N m2"),
        ):
            value = getattr(self, field)
            if not (math.isfinite(value) and value > 0):
                raise InputError(f"bridge: field '{field}' must be > 0 ({unit}), got {value:g}")
        if damping_ratio is not None and math.isnan(damping_ratio):
            damping_ratio = None  # dataclasses.replace passes back a per-mode rule's NaN
        if damping_ratio is not None and self.damping is not None:
            if self.damping.uniform != damping_ratio:
                raise InputError("bridge: give 'damping_ratio' or 'damping', not both (to "
                                 "change a bridge's damping, use bridge.with_damping)")  # fmt: skip
        if self.damping is None:
            zeta = DEFAULT_DAMPING_RATIO if damping_ratio is None else damping_ratio
            if not (math.isfinite(zeta) and 0.0 <= zeta < 1.0):
                raise InputError(f"bridge: 'zeta' (damping_ratio) must be in [0, 1), got {zeta:g}")
            object.__setattr__(self, "damping", damping_rules.uniform(zeta))
        _check_range(self.frequency_range, "bridge")
        if self.torsion is not None and not all(self.torsion.fork(2)):
            raise InputError(f"bridge '{self.name}': field 'torsion.supports': an analytic span "
                             "has fork supports at both ends (model fe for a support free in "
                             "torsion)")  # fmt: skip

    def _replace(self, **changes) -> Bridge:
        # damping_ratio is init-only: without it, dataclasses.replace would pass back the
        # old ratio beside a new `damping`
        return dataclasses.replace(self, damping_ratio=None, **changes)

    @property
    def spans(self) -> tuple[float, ...]:
        return (self.length,)

    @property
    def mass(self) -> float:
        """Total bridge mass M_b = m L (kg), the denominator of gamma (eq. 14)."""
        return self.mass_per_length * self.length

    def circular_frequencies(self, n_modes: int) -> np.ndarray:
        """omega_n (rad/s) of modes 1..n_modes (the bending modes; with coupled torsion,
        the bending-dominated ones)."""
        if self.torsion is not None and self.torsion.coupled:
            modes = self._span_modes(n_modes)
            return modes.omega[modes.bending][:n_modes]
        n = np.arange(1, n_modes + 1)
        return (n * np.pi / self.length) ** 2 * math.sqrt(
            self.bending_stiffness / self.mass_per_length
        )

    def _span_modes(self, k_max: int):
        """Both families of modes of harmonics 1..k_max (trainbridge.bridges.torsion)."""
        from trainbridge.bridges.torsion import span_modes

        return span_modes(self.length, self.mass_per_length, self.bending_stiffness,
                          self.torsion, k_max)  # fmt: skip

    def _deck_modes_basis(self, n_bending: int, f_cut: float) -> ModalBasis:
        """The bending modes 1..n_bending and every torsion(-dominated) mode up to f_cut
        (Hz), on the axis: a LineBasis of sines."""
        from trainbridge.modal import LineBasis, SineSeriesBasis

        torsion = self.torsion
        k_t = math.ceil(2 * f_cut * self.length / math.sqrt(torsion.stiffness / torsion.inertia))
        modes = self._span_modes(max(n_bending, k_t) + 2)
        pick = deck_mode_pick(modes.omega, modes.bending, n_bending, f_cut)
        omega, k = modes.omega[pick], modes.harmonic[pick]
        zeros = np.zeros(pick.size)
        vertical = SineSeriesBasis(omega, zeros, self.length, k, modes.vertical[pick])
        rotation = SineSeriesBasis(omega, zeros, self.length, k, modes.rotation[pick])
        return LineBasis(omega, zeros, self.length, vertical, rotation, 0.0,
                         ~modes.bending[pick])  # fmt: skip

    def torsion_influence(self, x: np.ndarray, s: np.ndarray) -> np.ndarray:
        """theta (rad) at x (m) for a unit torque (N m) at each s (m) of the span with fork
        supports: G(x, s) / GJ, G = x (L - s) / L for x <= s, s (L - x) / L beyond;
        (s.size, x.size); 0 for a torque off the deck."""
        x = np.asarray(x, float).reshape(-1)[None, :]
        s = np.asarray(s, float).reshape(-1)[:, None]
        length = self.length
        green = np.where(x <= s, x * (length - s), s * (length - x)) / length
        on = (s >= 0) & (s <= length) & (x >= 0) & (x <= length)
        return np.where(on, green, 0.0) / self.torsion.stiffness

    def frequencies(self, n_modes: int) -> np.ndarray:
        """f_n = n^2 pi / (2 L^2) sqrt(EI/m) (Hz) of modes 1..n_modes."""
        return self.circular_frequencies(n_modes) / (2 * np.pi)

    @property
    def modal_amplitude(self) -> float:
        """Amplitude sqrt(2 / (m L)) (kg^-1/2) of the mass-normalised sine modes."""
        return math.sqrt(2.0 / self.mass)

    def mode_shapes(self, x: np.ndarray, n_modes: int) -> np.ndarray:
        """phi_n(x), shape x.shape + (n_modes,); zero outside [0, L] (rigid track)."""
        x = np.asarray(x, dtype=float)
        n = np.arange(1, n_modes + 1)
        phi = self.modal_amplitude * np.sin(np.multiply.outer(x, n) * np.pi / self.length)
        on = (x >= 0.0) & (x <= self.length)
        return np.where(on[..., None], phi, 0.0)

    def _shapes_basis(self, n_modes: int) -> ModalBasis:
        return SineBasis(self.circular_frequencies(n_modes), np.zeros(n_modes), self.length,
                         self.modal_amplitude)  # fmt: skip

    def support_reactions(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Simple span: R = ((L - s) / L, s / L), no couples; 0 for a load off the deck."""
        s = np.asarray(s, dtype=float).reshape(-1)
        on = (s >= 0.0) & (s <= self.length)
        right = np.where(on, s / self.length, 0.0)
        reactions = np.stack([np.where(on, 1.0 - right, 0.0), right], axis=1)
        return reactions, np.zeros_like(reactions)

    def bending_stiffness_at(self, x: np.ndarray, side: np.ndarray) -> np.ndarray:
        return np.full(np.shape(x), self.bending_stiffness)

    def mass_per_length_at(self, x: np.ndarray) -> np.ndarray:
        """m (kg/m) at each x (m): uniform."""
        return np.full(np.shape(x), self.mass_per_length)

    def with_ei_factor(self, factor: float) -> Bridge:
        """The same bridge with EI multiplied by `factor` (section 3.4)."""
        _check_factor(factor)
        return self._replace(bending_stiffness=self.bending_stiffness * factor)

    def with_mass_factor(self, factor: float) -> Bridge:
        _check_factor(factor, "mass_factor")
        torsion = None if self.torsion is None else self.torsion.scaled_mass(factor)
        return self._replace(
            mass_per_length=self.mass_per_length * factor,
            damping=self.damping.at_mass_factor(factor),
            **({} if torsion is None else {"torsion": torsion}),
        )

    @classmethod
    def from_file(cls, path: str | Path = DEFAULT_BRIDGE_FILE) -> BridgeBase:
        """Read a bridge YAML file (any `model:`; see `load_bridge`)."""
        return load_bridge(path)

    @classmethod
    def from_data(
        cls, data: dict[str, Any], where: str, name: str, folder: Path | None = None
    ) -> Bridge:
        """The analytic span of a parsed bridge file (`folder`: unused, no data file)."""
        length = positive(data, "length", where, "m")
        return cls(
            length=length,
            mass_per_length=within_physical(
                "mass_per_length",
                positive(data, "mass_per_length", where, "kg/m"),
                f"{where}: field 'mass_per_length'",
            ),
            bending_stiffness=within_physical(
                "bending_stiffness",
                positive(data, "bending_stiffness", where, "N m2"),
                f"{where}: field 'bending_stiffness'",
            ),
            name=name,
            damping=damping_of(data, where, length),
            torsion=torsion_of(
                data.get("torsion"), where, 2, as_number(data.get("mass_per_length"))
            ),
            cross_section=cross_section_of(data.get("cross_section"), where),
            frequency_range=frequency_range_of(data, where),
            output_points=output_points_of(data, where, length),
            section_points=section_points_of(data, where, length),
        )


# the dataclass field above is an init-only argument; reading it gives the damping state's
# uniform ratio (BridgeBase.damping_ratio), not the argument's default
Bridge.damping_ratio = BridgeBase.damping_ratio  # type: ignore[assignment]
