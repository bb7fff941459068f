"""Post-processing: the low-pass filter, DAF and the spectrum."""

import dataclasses

import numpy as np
import pytest
from scipy import signal

from trainbridge import SimulationParameters, assemble, simulate
from trainbridge.postprocess import free_vibration_tail, lowpass, spectrum
from trainbridge.simulation import integrate, resolve


def test_lowpass_gain_is_butterworth_squared():
    dt, fc = 1e-3, 30.0
    t = np.arange(20000) * dt
    for f, expected in ((4.0, 1.0), (30.0, 0.5), (60.0, 1 / (1 + 2.0**8))):
        x = np.sin(2 * np.pi * f * t) * np.hanning(t.size)
        y = lowpass(x, dt, fc)
        assert np.max(np.abs(y)) / np.max(np.abs(x)) == pytest.approx(expected, rel=2e-3)


def test_lowpass_agrees_with_scipy_sosfiltfilt():
    # reference: sosfiltfilt on a record that runs on for 15 s of free vibration, so its
    # edge handling no longer matters; ours filters the 1 s record with its exact tail
    short = simulate("c", alpha=1.0)
    long = simulate("c", alpha=1.0, free_time=15.0)
    n = short.sizes["time"]
    np.testing.assert_allclose(long.a_mid.values[:n], short.a_mid.values, rtol=0, atol=1e-12)
    sos = signal.butter(4, 30.0, fs=1000.0, output="sos")
    rest = np.zeros(2000)  # the bridge at rest before the train arrives
    ref = signal.sosfiltfilt(sos, np.concatenate([rest, long.a_mid.values]))[2000 : 2000 + n]
    ours = short.a_mid_filtered.values
    assert float(short.a_max) == pytest.approx(np.max(np.abs(ref)), rel=1e-3)
    assert np.max(np.abs(ours - ref)) < 2e-3 * np.max(np.abs(ref))


def test_free_vibration_tail_continues_the_record():
    # the analytic tail of a 1 s record equals what the integrator computes past it
    params = SimulationParameters(model="moving", alpha=1.0)
    case = resolve(params)
    system = assemble("moving", case.train)
    short = integrate(params, case, system)
    longer = integrate(dataclasses.replace(params, free_time=1.5), case, system)
    n, dt = short.time.size, params.dt
    modal_tail = free_vibration_tail(
        case.basis, short.modal_displacement_end, short.modal_velocity_end, dt, 0.5
    )
    tail = modal_tail @ case.basis.phi(np.array([0.5 * case.bridge.length])).T[:, 0]
    ahead = longer.acceleration[n : n + tail.size, 0]
    assert np.max(np.abs(tail - ahead)) < 2e-3 * np.max(np.abs(ahead))


def test_lowpass_rejects_cutoff_above_nyquist():
    with pytest.raises(ValueError, match="Nyquist"):
        lowpass(np.zeros(10), 0.02, 30.0)


def test_spectrum_peaks_at_bridge_frequency_at_resonance():
    ds = simulate("moving", alpha=1.0)
    freq, amp = spectrum(ds.a_mid_filtered.values, float(ds.attrs["dt"]))
    assert freq[np.argmax(amp)] == pytest.approx(float(ds.f_b), abs=0.15)


def test_daf_definition():
    ds = simulate("moving", alpha=0.5)
    assert float(ds.daf_u) == pytest.approx(float(ds.u_mid.max()) / float(ds.u_static))


@pytest.mark.parametrize(("cutoff", "fs"), [(30.0, 1000.0), (50.27, 1000.0), (30.0, 500.0)])
def test_butterworth_sections_filter_as_scipy_designs_them(cutoff, fs):
    from scipy.signal import butter, sosfilt, sosfreqz

    from trainbridge.postprocess import butterworth_sos

    ours, theirs = butterworth_sos(cutoff, fs), butter(4, cutoff, fs=fs, output="sos")
    x = np.random.default_rng(1).normal(size=4000)
    np.testing.assert_allclose(sosfilt(ours, x), sosfilt(theirs, x), atol=1e-12)
    _, h = sosfreqz(ours, worN=[0.0, cutoff], fs=fs)
    np.testing.assert_allclose(np.abs(h), [1.0, 2**-0.5], rtol=1e-12)  # -3 dB at the cut-off
