"""The inputs of one simulation, checked on construction (light: no xarray, no numba)."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from trainbridge.errors import InputError
from trainbridge.loadmodels import MODELS

#: Default time step (s): 1/1000 s resolves the 36 Hz third mode with ~28 steps a period.
DEFAULT_DT = 1.0e-3
#: Default free-vibration time after the last axle has left the span (s).
DEFAULT_FREE_TIME = 1.0


@dataclass(frozen=True)
class SimulationParameters:
    """Every input of one simulation; SI units except speed_kmh (km/h).

    Give the speed as `speed_kmh` or as `alpha` = v / (f_b d) (eq. 12), not both.
    kappa, gamma: target frequency and mass ratios (None keeps the train's own);
    ei_factor: EI multiplier, the suspension follows so kappa and gamma stay (section 3.4);
    zeta: bridge modal damping (None keeps the bridge file's); n_modes: None for every mode
    up to max(30 Hz, 1.5 f1), at least 3; keep_damping_ratio: when suspension stiffness or
    masses are scaled, scale the dampers by sqrt(k-factor x m-factor) so the suspension
    damping ratios stay (False: dampers unchanged).
    """

    model: str
    speed_kmh: float | None = None
    alpha: float | None = None
    kappa: float | None = None
    gamma: float | None = None
    ei_factor: float = 1.0
    zeta: float | None = None
    n_modes: int | None = None
    dt: float = DEFAULT_DT
    free_time: float = DEFAULT_FREE_TIME
    convective: bool = True
    keep_damping_ratio: bool = True
    contact_forces: bool = False
    vehicle_dofs: bool = False

    def __post_init__(self) -> None:
        if self.model not in MODELS:
            raise InputError(f"'model' must be one of {', '.join(MODELS)}; got '{self.model}'")
        if (self.speed_kmh is None) == (self.alpha is None):
            raise InputError("give exactly one of 'speed_kmh' (km/h) and 'alpha' (-)")
        for name in ("speed_kmh", "alpha", "kappa", "gamma", "ei_factor", "dt"):
            value = getattr(self, name)
            if value is not None and not (_is_number(value) and value > 0):
                raise InputError(f"'{name}' must be a number > 0, got {value!r}")
        if self.zeta is not None and not (_is_number(self.zeta) and 0 <= self.zeta < 1):
            raise InputError(f"'zeta' must be in [0, 1), got {self.zeta!r}")
        if not (_is_number(self.free_time) and self.free_time >= 0):
            raise InputError(f"'free_time' must be a number >= 0 (s), got {self.free_time!r}")
        if self.n_modes is not None and (
            isinstance(self.n_modes, bool) or not isinstance(self.n_modes, int) or self.n_modes < 1
        ):
            raise InputError(f"'n_modes' must be an integer >= 1, got {self.n_modes!r}")

    def attrs(self) -> dict[str, str | float | int]:
        """The parameters as NetCDF attributes (None -> 'default', bool -> int)."""
        out: dict[str, str | float | int] = {}
        for key, value in dataclasses.asdict(self).items():
            if value is None:
                value = "default"
            elif isinstance(value, bool):
                value = int(value)
            out[f"param_{key}"] = value
        return out


def _is_number(value: object) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)
