"""The two kernels (compiled C, numba) and the light job path give the same numbers."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

from trainbridge import InputError, simulate
from trainbridge.integrator import _c_library, kernel_name

TWO_SPAN = "config/bridges/two_span_2x20.yaml"
needs_c = pytest.mark.skipif(_c_library() is None, reason="the C kernel was not built")


@pytest.fixture
def kernel(monkeypatch):
    def use(name: str) -> None:
        monkeypatch.setenv("TRAINBRIDGE_KERNEL", name)

    return use


@needs_c
@pytest.mark.parametrize("model", ["moving", "a", "b", "c"])
@pytest.mark.parametrize("bridge", [None, TWO_SPAN], ids=["paper", "two-span"])
def test_c_and_numba_kernels_agree(kernel, model, bridge):
    runs = {}
    for name in ("c", "numba"):
        kernel(name)
        assert kernel_name() == name
        runs[name] = simulate(model, speed_kmh=300.0, bridge=bridge, contact_forces=True,
                              vehicle_dofs=model != "moving")  # fmt: skip
    for var in ("u_mid", "a_mid", "a_mid_filtered", "contact_force", "vehicle_displacement"):
        if var not in runs["c"]:
            continue
        a, b = runs["c"][var].values, runs["numba"][var].values
        scale = np.max(np.abs(b)) or 1.0
        assert np.max(np.abs(a - b)) <= 1e-12 * scale, var


def test_unknown_kernel_is_refused(kernel):
    kernel("fortran")
    with pytest.raises(InputError, match="TRAINBRIDGE_KERNEL"):
        kernel_name()


def _job(tmp_path, kernel_env: str) -> tuple[dict, str]:
    """One workflow job's command in a fresh process; which heavy modules it imported."""
    out = tmp_path / f"{kernel_env}.nc"
    code = (
        "import sys, json\n"
        "from trainbridge.cli import main\n"
        f"code = main(['simulate', '--model', 'moving,c', '--alpha', '1', '--out', '{out}'])\n"
        "heavy = sorted({m.split('.')[0] for m in sys.modules} & "
        "{'xarray', 'pandas', 'numba', 'scipy', 'matplotlib'})\n"
        "print(json.dumps({'code': code, 'heavy': heavy}))\n"
    )
    env = {**os.environ, "TRAINBRIDGE_KERNEL": kernel_env}
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          env=env, check=True)  # fmt: skip
    return json.loads(proc.stdout.strip().splitlines()[-1]), str(out)


@needs_c
def test_a_job_imports_neither_xarray_nor_numba(tmp_path):
    info, _ = _job(tmp_path, "auto")
    assert info["code"] == 0 and info["heavy"] == []


def test_numba_fallback_job_writes_the_same_file(tmp_path):
    """Where the C kernel cannot be built, jobs run on numba: same file, same numbers."""
    numba_info, numba_file = _job(tmp_path, "numba")
    assert numba_info["code"] == 0 and "numba" in numba_info["heavy"]
    assert "xarray" not in numba_info["heavy"]
    _, auto_file = _job(tmp_path, "auto")
    with xr.open_dataset(numba_file) as a, xr.open_dataset(auto_file) as b:
        assert list(a.variables) == list(b.variables) and a.attrs == b.attrs
        for var in a.data_vars:
            np.testing.assert_allclose(a[var].values, b[var].values, rtol=1e-12, atol=0)


@pytest.mark.parametrize("name", ["c", "numba"])
@pytest.mark.parametrize("deck_of", ["paper", "two-span", "two-track"])
def test_a_speed_gives_the_same_envelope_whatever_runs_beside_it(kernel, name, deck_of):
    """The compiled sweep runs speeds several at a time, in the lanes of a vector; a
    passage's extremes must not depend on which speeds share its pack, on their order or
    on their passages' lengths (a lane that ends first idles): every speed alone, in the
    sweep of all, and in the reversed sweep gives the same numbers, bitwise."""
    from trainbridge.bridges import load_bridge
    from trainbridge.envelope import Deck, moving_sweep
    from trainbridge.trains import hslm_a

    if name == "c" and _c_library() is None:
        pytest.skip("the C kernel was not built")
    kernel(name)
    if deck_of == "two-track":
        from trainbridge.eurocode.checkfile import load_check
        from trainbridge.eurocode.jobs import variant_deck

        deck = variant_deck(load_check("config/checks/two_track_25m.yaml"), "lower")[1]
    else:
        deck = Deck.of(load_bridge(TWO_SPAN if deck_of == "two-span" else
                                   "config/bridges/liu2009.yaml"))  # fmt: skip
    speeds = np.array([150.0, 331.0, 212.0, 270.0, 180.5, 299.0, 244.0]) / 3.6  # not 4 n
    train, dt = hslm_a("hslm-a4"), 1e-3
    together = moving_sweep(deck, train, speeds, dt, recursion="exact", crossings=True)
    backwards = moving_sweep(deck, train, speeds[::-1], dt, recursion="exact", crossings=True)
    for s, speed in enumerate(speeds):
        alone = moving_sweep(deck, train, speeds[s : s + 1], dt, recursion="exact",
                             crossings=True)  # fmt: skip
        for key, value in alone.items():
            if key.endswith("_static"):  # the train's, not the passage's
                continue
            np.testing.assert_array_equal(together[key][s], value[0], err_msg=(key, speed))
            np.testing.assert_array_equal(backwards[key][-1 - s], value[0],
                                          err_msg=(key, speed))  # fmt: skip
