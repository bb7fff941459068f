"""Bridges as modal bases: the analytic simply supported span, FE beams, imported modes.

Every bridge gives the integrator a `ModalBasis` (trainbridge.modal): circular frequencies,
a damping ratio per mode and mass-normalised shapes along the track, x from 0 to the deck
length. Three kinds, chosen by the `model:` field of a bridge file (`load_bridge`):

- `analytic` (the default, and what a file without `model:` is): `Bridge`, a uniform simply
  supported Euler-Bernoulli span (Liu et al. 2009, eqs. 1-2),

      phi_n(x) = sqrt(2 / (m L)) sin(n pi x / L),    omega_n = (n pi / L)^2 sqrt(EI / m);

- `fe`: `trainbridge.fe.FEBridge`, continuous spans, varying section, elastic supports;
- `modes`: `trainbridge.imported.ModesBridge`, shapes exported from another FE program.

Displacements are downward positive; modal coordinates q_n follow eq. (2):
q'' + 2 zeta_n omega_n q' + omega_n^2 q = Phi^T P.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from trainbridge import damping as damping_rules
from trainbridge._fields import as_number, load_yaml, positive
from trainbridge.errors import InputError
from trainbridge.modal import ModalBasis, SineBasis

DATA_DIR = Path(__file__).parent / "data"
DEFAULT_BRIDGE_FILE = DATA_DIR / "liu2009_bridge.yaml"

#: EN 1991-2, 6.4.6.5: deck acceleration assessed up to max(30 Hz, 1.5 f1, f3), >= 3 modes.
EUROCODE_MIN_CUTOFF_HZ = 30.0
#: How the upper frequency of the deck acceleration is set (`frequency_range:` of a file):
#: 'en1991-2': max(30 Hz, 1.5 f1, f3); 'liu2009': max(30 Hz, 1.5 f1), the paper's reading
#: in its section 3.1 (the same 30 Hz for its bridge; docs/reproduction.md §4).
FREQUENCY_RANGES = ("en1991-2", "liu2009")
#: Points per span of the grid on which the deck maximum of the acceleration is sought.
DECK_GRID_PER_SPAN = 40
BRIDGE_MODELS = ("analytic", "fe", "modes")
#: How many modes past the cut-off default_n_modes may add so that every output point moves.
MODES_TO_REACH_EVERY_POINT = 50


class BridgeBase:
    """What every bridge offers (mixed into the frozen dataclasses of each kind).

    A subclass has the fields name, damping (a damping_rules.Damping), frequency_range,
    output_points, and defines length (the deck, m), spans, mass, frequencies(n) and
    _shapes_basis(n).
    """

    name: str
    damping: damping_rules.Damping
    frequency_range: str
    output_points: tuple[float, ...]
    length: float

    # --- geometry
    @property
    def spans(self) -> tuple[float, ...]:
        raise NotImplementedError

    @property
    def supports_x(self) -> np.ndarray:
        """Positions of the supports (m), left to right."""
        return np.concatenate([[0.0], np.cumsum(self.spans)])

    @property
    def outputs(self) -> np.ndarray:
        """Output points (m): the file's, else the middle of every span."""
        if self.output_points:
            return np.array(self.output_points, dtype=float)
        x = self.supports_x
        return 0.5 * (x[:-1] + x[1:])

    def deck_grid(self) -> np.ndarray:
        """Points along the whole deck where the maximum deck acceleration is sought (m)."""
        x = self.supports_x
        grid = [np.linspace(a, b, DECK_GRID_PER_SPAN + 1) for a, b in itertools.pairwise(x)]
        return np.unique(np.concatenate([*grid, self.outputs]))

    # --- modes
    @property
    def mass(self) -> float:
        raise NotImplementedError

    def frequencies(self, n_modes: int) -> np.ndarray:
        raise NotImplementedError

    def circular_frequencies(self, n_modes: int) -> np.ndarray:
        """omega_n (rad/s) of modes 1..n_modes."""
        return 2 * np.pi * self.frequencies(n_modes)

    @property
    def f1(self) -> float:
        """Fundamental bending frequency f_b (Hz)."""
        return float(self.frequencies(1)[0])

    @property
    def cutoff_frequency(self) -> float:
        """Upper frequency of the deck acceleration (Hz): EN 1991-2 6.4.6.5,
        max(30 Hz, 1.5 f1, f3); with frequency_range 'liu2009', max(30 Hz, 1.5 f1)."""
        f = self.frequencies(3)
        cut = max(EUROCODE_MIN_CUTOFF_HZ, 1.5 * float(f[0]))
        if self.frequency_range == "en1991-2":
            cut = max(cut, float(f[2]))
        return cut

    def default_n_modes(self) -> int:
        """Every mode up to the cut-off frequency, at least three (EN 1991-2, 6.4.6.5), and
        at least up to the first mode that moves each output point: a span cut off by
        clamped supports has modes of its own, which may lie above the cut-off."""
        f_cut = self.cutoff_frequency
        n = 3
        while n < self.max_modes and float(self.frequencies(n + 1)[n]) <= f_cut * (1 + 1e-12):
            n += 1
        limit = min(self.max_modes, n + MODES_TO_REACH_EVERY_POINT)
        while n < limit:
            phi = np.abs(self._shapes_basis(n).phi(self.outputs))  # (n_out, n)
            if np.all(phi.max(axis=1) > 1e-9 * phi.max()):
                break
            n += 1
        return n

    @property
    def max_modes(self) -> float:
        """How many modes the bridge can give (inf, but for imported modes)."""
        return math.inf

    @property
    def damping_ratio(self) -> float:
        """The damping ratio if every mode has the same, else NaN."""
        value = self.damping.uniform
        return float("nan") if value is None else value

    def basis(self, n_modes: int) -> ModalBasis:
        """The first n_modes modes with their damping ratios."""
        basis = self._shapes_basis(n_modes)
        zeta = self.damping.ratios(basis.omega)
        return dataclasses.replace(basis, zeta=np.asarray(zeta, dtype=float))

    def _shapes_basis(self, n_modes: int) -> ModalBasis:
        raise NotImplementedError

    def with_damping_ratio(self, zeta: float):
        """The same bridge with modal damping ratio `zeta` in every mode (section 3.5)."""
        if not (math.isfinite(zeta) and 0.0 <= zeta < 1.0):
            raise InputError(f"bridge: 'zeta' (damping ratio) must be in [0, 1), got {zeta:g}")
        return dataclasses.replace(self, damping=damping_rules.uniform(zeta))

    def with_ei_factor(self, factor: float):
        raise NotImplementedError

    def with_mass_factor(self, factor: float):
        """The same bridge with its mass multiplied by `factor` (EN 1991-2 6.4.6.3.2: lower
        and upper estimates of the mass); damping ratios per mode are kept."""
        raise NotImplementedError

    def describe(self) -> str:
        """One line: kind, spans, damping."""
        spans = " + ".join(f"{s:g}" for s in self.spans)
        return f"{type(self).__name__} '{self.name}': spans {spans} m, damping " + (
            self.damping.description or "?"
        )


@dataclass(frozen=True)
class Bridge(BridgeBase):
    """Uniform simply supported beam (analytic modes).

    length: span L (m); mass_per_length: m (kg/m); bending_stiffness: EI (N m2);
    damping_ratio: modal damping zeta (-), equal in every mode, unless `damping` is given.
    """

    length: float
    mass_per_length: float
    bending_stiffness: float
    damping_ratio: float = 0.02
    name: str = "bridge"
    damping: damping_rules.Damping | None = None
    frequency_range: str = "en1991-2"
    output_points: tuple[float, ...] = ()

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
        if self.damping is None:
            object.__setattr__(self, "damping", damping_rules.uniform(self.damping_ratio))
        elif self.damping.uniform is not None:
            object.__setattr__(self, "damping_ratio", self.damping.uniform)
        _check_range(self.frequency_range, "bridge")

    @property
    def spans(self) -> tuple[float, ...]:
        return (self.length,)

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

    def with_ei_factor(self, factor: float) -> Bridge:
        """The same bridge with EI multiplied by `factor` (section 3.4)."""
        _check_factor(factor)
        return dataclasses.replace(self, bending_stiffness=self.bending_stiffness * factor)

    def with_mass_factor(self, factor: float) -> Bridge:
        _check_factor(factor, "mass_factor")
        return dataclasses.replace(self, mass_per_length=self.mass_per_length * factor)

    def with_damping_ratio(self, zeta: float) -> Bridge:
        """The same bridge with modal damping ratio `zeta` (section 3.5)."""
        return dataclasses.replace(self, damping_ratio=zeta, damping=None)

    @classmethod
    def from_file(cls, path: str | Path = DEFAULT_BRIDGE_FILE) -> BridgeBase:
        """Read a bridge YAML file (any `model:`; see `load_bridge`)."""
        return load_bridge(path)

    @classmethod
    def from_data(cls, data: dict[str, Any], where: str, name: str) -> Bridge:
        """The analytic span of a parsed bridge file."""
        _only(data, {"model", "name", "description", "length", "mass_per_length",
                     "bending_stiffness", "damping_ratio", "damping", "frequency_range",
                     "output_points"}, where)  # fmt: skip
        length = positive(data, "length", where, "m")
        return cls(
            length=length,
            mass_per_length=positive(data, "mass_per_length", where, "kg/m"),
            bending_stiffness=positive(data, "bending_stiffness", where, "N m2"),
            name=name,
            damping=damping_of(data, where, length),
            frequency_range=frequency_range_of(data, where),
            output_points=output_points_of(data, where, length),
        )


def _check_factor(factor: float, name: str = "ei_factor") -> None:
    if not (math.isfinite(factor) and factor > 0):
        raise InputError(f"'{name}' must be > 0, got {factor:g}")


def _check_range(value: str, where: str) -> None:
    if value not in FREQUENCY_RANGES:
        raise InputError(f"{where}: field 'frequency_range' must be one of "
                         f"{', '.join(FREQUENCY_RANGES)}, got {value!r}")  # fmt: skip


def _only(data: dict[str, Any], accepted: set[str], where: str) -> None:
    unknown = sorted(map(str, set(data) - accepted))
    if unknown:
        raise InputError(f"{where}: unknown field(s) {', '.join(unknown)} "
                         f"(accepted: {', '.join(sorted(accepted))})")  # fmt: skip


def damping_of(data: dict[str, Any], where: str, span: float) -> damping_rules.Damping:
    """`damping_ratio: z` (today's files) or `damping:` (a ratio or a rule), not both."""
    if "damping_ratio" in data and "damping" in data:
        raise InputError(f"{where}: give 'damping_ratio' or 'damping', not both")
    if "damping" in data:
        return damping_rules.parse(data["damping"], where, span)
    if "damping_ratio" not in data:
        raise InputError(f"{where}: no damping: give 'damping_ratio' (e.g. 0.02) or 'damping' "
                         "(a ratio, per_mode, rayleigh or en1991-2)")  # fmt: skip
    zeta = positive(data, "damping_ratio", where, "-", allow_zero=True)
    if zeta >= 1:
        raise InputError(f"{where}: field 'damping_ratio' must be in [0, 1), got {zeta:g}")
    return damping_rules.uniform(zeta)


def frequency_range_of(data: dict[str, Any], where: str) -> str:
    value = data.get("frequency_range", "en1991-2")
    _check_range(value, where)
    return value


def output_points_of(data: dict[str, Any], where: str, length: float) -> tuple[float, ...]:
    """`output_points: [x, ...]` (m, on the deck, increasing); () for the mid-spans."""
    points = data.get("output_points", [])
    if not isinstance(points, list) or any(as_number(x) is None for x in points):
        raise InputError(f"{where}: field 'output_points' must be a list of positions (m)")
    points = [as_number(x) for x in points]
    for x in points:
        if not (math.isfinite(x) and 0 < x < length):
            raise InputError(f"{where}: field 'output_points' must lie inside the deck "
                             f"(0, {length:g}) m, got {x!r}")  # fmt: skip
    return tuple(float(x) for x in points)


def load_bridge(path: str | Path = DEFAULT_BRIDGE_FILE) -> BridgeBase:
    """Read a bridge file: `model: analytic` (default), `fe` or `modes` (SI units)."""
    data = load_yaml(path, "bridge")
    where = f"bridge file '{path}'"
    model = data.get("model", "analytic")
    name = str(data.get("name", Path(path).stem))
    if model == "analytic":
        return Bridge.from_data(data, where, name)
    if model == "fe":
        from trainbridge.fe import FEBridge

        return FEBridge.from_data(data, where, name)
    if model == "modes":
        from trainbridge.imported import ModesBridge

        return ModesBridge.from_data(data, where, name, Path(path).parent)
    raise InputError(f"{where}: field 'model' must be one of {', '.join(BRIDGE_MODELS)}, "
                     f"got {model!r}")  # fmt: skip
