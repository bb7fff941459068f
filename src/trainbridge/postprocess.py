"""Post-processing of mid-span histories: static deflection, DAF, filtered acceleration."""

from __future__ import annotations

import numpy as np
from scipy import signal

from trainbridge.bridge import Bridge

#: Butterworth order of the low-pass filter (applied forward and backward: zero phase).
FILTER_ORDER = 4


def static_deflection(
    bridge: Bridge,
    axle_offset: np.ndarray,
    axle_load: np.ndarray,
    n_modes: int,
    x: float | None = None,
    step: float = 0.01,
) -> float:
    """Maximum static deflection u_sta (m, downward) at x (default mid-span).

    The train is placed at every position on a grid of `step` metres; the static modal
    solution q_n = sum_i F_i phi_n(x_i) / omega_n^2 uses the same n_modes as the dynamic
    run, so DAF_u -> 1 as the speed -> 0 exactly.
    """
    x = 0.5 * bridge.length if x is None else x
    omega2 = bridge.circular_frequencies(n_modes) ** 2
    phi_x = bridge.mode_shapes(np.array(x), n_modes)  # (n,)
    front = np.arange(0.0, axle_offset[-1] + bridge.length + step, step)
    positions = front[:, None] - axle_offset[None, :]  # (n_pos, n_axle)
    influence = bridge.mode_shapes(positions, n_modes) @ (phi_x / omega2)  # (n_pos, n_axle)
    return float(np.max(influence @ axle_load))


def lowpass(acc: np.ndarray, dt: float, cutoff: float, order: int = FILTER_ORDER) -> np.ndarray:
    """Zero-phase Butterworth low-pass (scipy sosfiltfilt) of a history sampled at dt (s).

    Zero phase keeps the peaks where they are; the forward-backward pass gives an effective
    order of 2 x `order` and a gain of 1/2 (-6 dB) at `cutoff` (Hz).
    """
    fs = 1.0 / dt
    if cutoff >= 0.5 * fs:
        raise ValueError(f"cut-off {cutoff:g} Hz is above the Nyquist frequency {fs / 2:g} Hz")
    sos = signal.butter(order, cutoff, btype="low", fs=fs, output="sos")
    return signal.sosfiltfilt(sos, acc, axis=0)


def daf(u_dyn: np.ndarray, u_static: float) -> float:
    """DAF_u = max u_dyn(L/2) / max u_sta(L/2) (paper section 3.1), displacements downward."""
    return float(np.max(u_dyn) / u_static)


def a_max(acc_filtered: np.ndarray) -> float:
    """Peak absolute filtered acceleration (m s-2)."""
    return float(np.max(np.abs(acc_filtered)))


def spectrum(acc: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """One-sided Fourier amplitude |A(f)| (m s-1, i.e. m s-2 per Hz) and frequencies (Hz)."""
    amp = np.abs(np.fft.rfft(acc)) * dt
    freq = np.fft.rfftfreq(acc.size, dt)
    return freq, amp
