"""Modal bases: what the integrator consumes, whatever the bridge.

A basis holds the circular frequencies omega_n (rad/s), a damping ratio per mode zeta_n and
mass-normalised mode shapes phi_n(x) along the track, 0 <= x <= length (m), with their
first and second derivatives (phi' in m^-1 kg^-1/2, phi'' in m^-2 kg^-1/2). Off the deck
the track is rigid: every shape is zero there.

- `SineBasis`: the exact modes of a uniform simply supported span (eq. 2 of Liu et al.).
- `HermiteBasis`: piecewise-cubic shapes given by their values and slopes at nodes. Cubic
  Hermite beam elements are exactly this (nodal displacement and rotation); a cubic spline
  through imported mode shapes is too (values and spline slopes at the knots). Inside an
  element phi is cubic, phi' quadratic and phi'' linear; phi'' jumps at the nodes (the
  moving-contact terms see an element-wise linear curvature, see docs/model.md).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np


@dataclass(frozen=True)
class ModalBasis:
    """Frequencies, damping and mass-normalised shapes of n modes over a deck of `length` m."""

    omega: np.ndarray  # (n,) rad/s
    zeta: np.ndarray  # (n,) -
    length: float  # m, the deck from x = 0 to x = length

    @property
    def n_modes(self) -> int:
        return int(self.omega.size)

    @property
    def frequencies(self) -> np.ndarray:
        """f_n (Hz)."""
        return self.omega / (2 * np.pi)

    def shapes(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """phi, phi', phi'' at positions x (m), each of shape x.shape + (n,); 0 off deck."""
        raise NotImplementedError

    def phi(self, x: np.ndarray) -> np.ndarray:
        """phi_n(x) (kg^-1/2), shape x.shape + (n,)."""
        return self.shapes(x)[0]

    def bending(self, x: np.ndarray, side: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The second and third derivatives of the shapes at positions x (m), each
        (x.size, n), taken just right of x where side > 0 and just left where side < 0
        (they jump at an element's nodes)."""
        raise NotImplementedError

    def truncated(self, n_modes: int) -> ModalBasis:
        """The first n_modes modes."""
        raise NotImplementedError


def _zero_off_deck(x: np.ndarray, length: float, arrays: tuple[np.ndarray, ...]):
    """The arrays (x.shape + (n,)) with zeros where x is off the deck [0, length]."""
    off = (x < 0.0) | (x > length)
    if not off.any():
        return arrays
    return tuple(np.where(off[..., None], 0.0, a) for a in arrays)


class _Sines:
    """Shapes a_n sin(k_n x) of sine modes, from the class's `_wave` (k_n, m^-1) and `_amp`
    (a_n, a number or one per mode); 0 off the deck (SineBasis, SineSeriesBasis)."""

    def shapes(self, x):
        x = np.asarray(x, dtype=float)
        wave, amp = self._wave, self._amp
        arg = x[..., None] * wave
        sn, cs = np.sin(arg), np.cos(arg)
        out = (amp * sn, cs * (amp * wave), sn * (-amp * wave * wave))
        return _zero_off_deck(x, self.length, out)

    def phi(self, x):
        x = np.asarray(x, dtype=float)
        return _zero_off_deck(x, self.length, (self._amp * np.sin(x[..., None] * self._wave),))[0]

    def bending(self, x, side):
        x = np.asarray(x, dtype=float).reshape(-1)
        wave, amp = self._wave, self._amp
        arg = x[:, None] * wave
        return -amp * wave**2 * np.sin(arg), -amp * wave**3 * np.cos(arg)


@dataclass(frozen=True)
class SineBasis(_Sines, ModalBasis):
    """phi_n(x) = A sin(n pi x / L), A = sqrt(2 / (m L)): uniform simply supported span."""

    amplitude: float  # kg^-1/2

    @property
    def _wave(self) -> np.ndarray:
        return np.arange(1, self.n_modes + 1) * np.pi / self.length

    @property
    def _amp(self) -> float:
        return self.amplitude

    def truncated(self, n_modes):
        return SineBasis(self.omega[:n_modes], self.zeta[:n_modes], self.length, self.amplitude)


@dataclass(frozen=True)
class HermiteBasis(ModalBasis):
    """Piecewise-cubic shapes from nodal values (n_nodes, n) and slopes (n_nodes, n)."""

    nodes: np.ndarray  # (n_nodes,) m, increasing, nodes[0] = 0, nodes[-1] = length
    values: np.ndarray  # (n_nodes, n) kg^-1/2
    slopes: np.ndarray  # (n_nodes, n) kg^-1/2 m^-1

    @cached_property
    def _cubics(self) -> np.ndarray:
        """Per element e: phi = c0 + c1 u + c2 u^2 + c3 u^3, u = x - nodes[e]; (n_el, 4, n)."""
        h = np.diff(self.nodes)[:, None]
        v0, v1 = self.values[:-1], self.values[1:]
        t0, t1 = self.slopes[:-1], self.slopes[1:]
        c2 = (3 * (v1 - v0) / h - 2 * t0 - t1) / h
        c3 = (2 * (v0 - v1) / h + t0 + t1) / (h * h)
        return np.ascontiguousarray(np.stack([v0, t0, c2, c3], axis=1))

    def _locate(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        flat = x.reshape(-1)
        e = np.clip(np.searchsorted(self.nodes, flat, side="right") - 1, 0, self.nodes.size - 2)
        return flat, (flat - self.nodes[e])[:, None], self._cubics[e]

    def shapes(self, x):
        x = np.asarray(x, dtype=float)
        _, u, c = self._locate(x)
        c0, c1, c2, c3 = c[:, 0], c[:, 1], c[:, 2], c[:, 3]
        phi = c0 + u * (c1 + u * (c2 + u * c3))
        dphi = c1 + u * (2 * c2 + u * (3 * c3))
        ddphi = 2 * c2 + u * (6 * c3)
        shape = (*x.shape, self.n_modes)
        return _zero_off_deck(x, self.length, tuple(a.reshape(shape) for a in (phi, dphi, ddphi)))

    def phi(self, x):
        x = np.asarray(x, dtype=float)
        _, u, c = self._locate(x)
        phi = c[:, 0] + u * (c[:, 1] + u * (c[:, 2] + u * c[:, 3]))
        return _zero_off_deck(x, self.length, (phi.reshape(*x.shape, self.n_modes),))[0]

    def bending(self, x, side):
        x = np.asarray(x, dtype=float).reshape(-1)
        side = np.broadcast_to(np.asarray(side), x.shape)
        right = np.searchsorted(self.nodes, x, side="right") - 1  # element starting at or left
        left = np.searchsorted(self.nodes, x, side="left") - 1  # element ending at or right
        e = np.clip(np.where(side > 0, right, left), 0, self.nodes.size - 2)
        u = (x - self.nodes[e])[:, None]
        c = self._cubics[e]
        return 2 * c[:, 2] + 6 * u * c[:, 3], 6 * c[:, 3]

    def truncated(self, n_modes):
        return HermiteBasis(
            self.omega[:n_modes],
            self.zeta[:n_modes],
            self.length,
            self.nodes,
            self.values[:, :n_modes],
            self.slopes[:, :n_modes],
        )


@dataclass(frozen=True)
class SineSeriesBasis(_Sines, ModalBasis):
    """phi_n(x) = a_n sin(k_n pi x / L): a sine per mode with its own half-wave number k_n
    and amplitude a_n (kg^-1/2, or rad kg^-1/2 m^-1 for a rotation): the modes of a uniform
    simply supported span with torsion (trainbridge.bridges.torsion), whose bending and
    torsional modes share the sines."""

    harmonics: np.ndarray  # (n,) k_n, whole numbers
    amplitudes: np.ndarray  # (n,) a_n (0 where the mode has no such part)

    @property
    def _wave(self) -> np.ndarray:
        return self.harmonics * np.pi / self.length

    @property
    def _amp(self) -> np.ndarray:
        return self.amplitudes

    def truncated(self, n_modes):
        return SineSeriesBasis(self.omega[:n_modes], self.zeta[:n_modes], self.length,
                               self.harmonics[:n_modes], self.amplitudes[:n_modes])  # fmt: skip


@dataclass(frozen=True)
class LinearBasis(ModalBasis):
    """Piecewise-linear shapes from nodal values (n_nodes, n): the rotations of torsion
    elements with linear shape functions (trainbridge.bridges.fe). Their second derivative
    is zero inside an element; they carry no bending (`bending` gives zeros)."""

    nodes: np.ndarray  # (n_nodes,) m, increasing, nodes[0] = 0, nodes[-1] = length
    values: np.ndarray  # (n_nodes, n)

    def _locate(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        flat = x.reshape(-1)
        e = np.clip(np.searchsorted(self.nodes, flat, side="right") - 1, 0, self.nodes.size - 2)
        return e, ((flat - self.nodes[e]) / (self.nodes[e + 1] - self.nodes[e]))[:, None]

    def shapes(self, x):
        x = np.asarray(x, dtype=float)
        e, u = self._locate(x)
        v0, v1 = self.values[e], self.values[e + 1]
        h = (self.nodes[e + 1] - self.nodes[e])[:, None]
        shape = (*x.shape, self.n_modes)
        out = ((v0 + u * (v1 - v0)).reshape(shape), ((v1 - v0) / h).reshape(shape),
               np.zeros(shape))  # fmt: skip
        return _zero_off_deck(x, self.length, out)

    def bending(self, x, side):
        x = np.asarray(x, dtype=float).reshape(-1)
        zero = np.zeros((x.size, self.n_modes))
        return zero, zero.copy()

    def truncated(self, n_modes):
        return LinearBasis(self.omega[:n_modes], self.zeta[:n_modes], self.length, self.nodes,
                           self.values[:, :n_modes])  # fmt: skip


@dataclass(frozen=True)
class LineBasis(ModalBasis):
    """The modes of a deck with torsion, seen along a line at y (m) across the deck from
    its reference axis (the shear centre): the vertical displacement there is w + y theta,
    so phi_n(x) = v_n(x) + y r_n(x), with v_n the vertical and r_n the rotation part of
    mode n (rad kg^-1/2 m^-1), both ModalBasis over the same modes. A load P on a track at
    y drives mode n by P phi_n(x), the response on a line at y reads phi_n; the bending
    moments and shears of the beam come from the vertical part alone (`bending`)."""

    vertical: ModalBasis
    rotation: ModalBasis
    y: float = 0.0
    #: (n,) whether each mode is torsion(-dominated); None: not told
    torsional: np.ndarray | None = None

    def shapes(self, x):
        v, r = self.vertical.shapes(x), self.rotation.shapes(x)
        return tuple(a + self.y * b for a, b in zip(v, r, strict=True))

    def phi(self, x):
        return self.vertical.phi(x) + self.y * self.rotation.phi(x)

    def bending(self, x, side):
        return self.vertical.bending(x, side)

    def at(self, y: float) -> LineBasis:
        """The same modes seen along the line at y (m)."""
        return LineBasis(self.omega, self.zeta, self.length, self.vertical, self.rotation,
                         float(y), self.torsional)  # fmt: skip

    def truncated(self, n_modes):
        kinds = None if self.torsional is None else self.torsional[:n_modes]
        return LineBasis(self.omega[:n_modes], self.zeta[:n_modes], self.length,
                         self.vertical.truncated(n_modes), self.rotation.truncated(n_modes),
                         self.y, kinds)  # fmt: skip


def free_state(tau, w, zeta, q0, qd0):
    """q, q' of free damped vibration from (q0, qd0) at tau = 0."""
    wd = w * np.sqrt(1.0 - zeta**2)
    a, b = q0, (qd0 + zeta * w * q0) / wd
    e = np.exp(-zeta * w * tau)
    c, s = np.cos(wd * tau), np.sin(wd * tau)
    q = e * (a * c + b * s)
    qd = e * ((-zeta * w * a + wd * b) * c + (-zeta * w * b - wd * a) * s)
    return q, qd


def free_vibration(
    omega: np.ndarray, zeta: np.ndarray, tau: np.ndarray, q0: np.ndarray, qd0: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Exact free vibration q, q', q'' (shape (tau.size, n)) of the unloaded bridge from the
    modal state (q0, qd0) at tau = 0; omega (rad/s) and zeta per mode."""
    w = np.asarray(omega, dtype=float)[None, :]
    z = np.asarray(zeta, dtype=float)[None, :]
    q, qd = free_state(np.asarray(tau, dtype=float)[:, None], w, z, q0[None, :], qd0[None, :])
    return q, qd, -2 * z * w * qd - w**2 * q
