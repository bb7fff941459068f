"""Simply supported Euler-Bernoulli bridge by modal superposition (Liu et al. 2009, eqs. 1-2).

Mode n of a uniform simply supported beam, mass-normalised (phi^T M phi = 1):

    phi_n(x) = sqrt(2 / (m L)) sin(n pi x / L),    omega_n = (n pi / L)^2 sqrt(EI / m).

Displacements are downward positive; modal coordinates q_n follow eq. (2):
q'' + 2 zeta Omega q' + Omega^2 q = Phi^T P.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from trainbridge._fields import load_yaml, positive
from trainbridge.errors import InputError

DATA_DIR = Path(__file__).parent / "data"
DEFAULT_BRIDGE_FILE = DATA_DIR / "liu2009_bridge.yaml"

#: EN 1991-2, 6.4.6.5: deck acceleration assessed up to max(30 Hz, 1.5 f1), >= 3 modes.
EUROCODE_MIN_CUTOFF_HZ = 30.0


@dataclass(frozen=True)
class Bridge:
    """Uniform simply supported beam.

    length: span L (m); mass_per_length: m (kg/m); bending_stiffness: EI (N m2);
    damping_ratio: modal damping zeta (-), equal in every mode.
    """

    length: float
    mass_per_length: float
    bending_stiffness: float
    damping_ratio: float = 0.02
    name: str = "bridge"

    def __post_init__(self) -> None:
        for field, unit in (
            ("length", "m"),
            ("mass_per_length", "kg/m"),
            ("bending_stiffness", "N m2"),
        ):
            value = getattr(self, field)
            if not (math.isfinite(value) and value > 0):
                raise InputError(f"bridge: field '{field}' must be > 0 ({unit}), got {value:g}")
        if not (0.0 <= self.damping_ratio < 1.0):
            raise InputError(
                f"bridge: 'zeta' (damping_ratio) must be in [0, 1), got {self.damping_ratio:g}"
            )

    @property
    def mass(self) -> float:
        """Total bridge mass M_b = m L (kg), the denominator of gamma (eq. 14)."""
        return self.mass_per_length * self.length

    def circular_frequencies(self, n_modes: int) -> np.ndarray:
        """omega_n (rad/s) of modes 1..n_modes."""
        n = np.arange(1, n_modes + 1)
        return (n * np.pi / self.length) ** 2 * math.sqrt(
            self.bending_stiffness / self.mass_per_length
        )

    def frequencies(self, n_modes: int) -> np.ndarray:
        """f_n = n^2 pi / (2 L^2) sqrt(EI/m) (Hz) of modes 1..n_modes."""
        return self.circular_frequencies(n_modes) / (2 * np.pi)

    @property
    def f1(self) -> float:
        """Fundamental bending frequency f_b (Hz)."""
        return float(self.frequencies(1)[0])

    @property
    def cutoff_frequency(self) -> float:
        """Eurocode upper frequency for deck acceleration: max(30 Hz, 1.5 f1) (Hz)."""
        return max(EUROCODE_MIN_CUTOFF_HZ, 1.5 * self.f1)

    def default_n_modes(self) -> int:
        """Every mode up to the Eurocode cut-off, at least three (EN 1991-2, 6.4.6.5)."""
        f_cut = self.cutoff_frequency
        n = math.floor(math.sqrt(f_cut / self.f1) + 1e-12)
        return max(3, n)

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

    def with_ei_factor(self, factor: float) -> Bridge:
        """The same bridge with EI multiplied by `factor` (section 3.4)."""
        if not (math.isfinite(factor) and factor > 0):
            raise InputError(f"'ei_factor' must be > 0, got {factor:g}")
        return dataclasses.replace(self, bending_stiffness=self.bending_stiffness * factor)

    def with_damping_ratio(self, zeta: float) -> Bridge:
        """The same bridge with modal damping ratio `zeta` (section 3.5)."""
        return dataclasses.replace(self, damping_ratio=zeta)

    @classmethod
    def from_file(cls, path: str | Path = DEFAULT_BRIDGE_FILE) -> Bridge:
        """Read a bridge YAML file (SI units: m, kg/m, N m2, -)."""
        data = load_yaml(path, "bridge")
        where = f"bridge file '{path}'"
        zeta = positive(data, "damping_ratio", where, "-", allow_zero=True)
        if zeta >= 1:
            raise InputError(f"{where}: field 'damping_ratio' must be in [0, 1), got {zeta:g}")
        return cls(
            length=positive(data, "length", where, "m"),
            mass_per_length=positive(data, "mass_per_length", where, "kg/m"),
            bending_stiffness=positive(data, "bending_stiffness", where, "N m2"),
            damping_ratio=zeta,
            name=str(data.get("name", Path(path).stem)),
        )
