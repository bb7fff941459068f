"""Faults: a diverging simulation, a full disk or file-size limit, a read-only folder.

Each stops with one clear line and leaves no output file, partial or whole.
"""

import dataclasses
import os
import resource
import signal
import subprocess
import sys

import numpy as np
import pytest

from trainbridge import SimulationParameters, assemble
from trainbridge.errors import InputError, OutputError, SimulationError
from trainbridge.io import write_netcdf
from trainbridge.simulation import passage, resolve


def test_diverging_simulation_names_model_step_and_time():
    # a negative primary spring: the coupled system is unstable and grows without bound
    params = SimulationParameters(model="c", alpha=1.0)
    case = resolve(params)
    system = assemble("c", case.train)
    unstable = dataclasses.replace(system, wheel_stiffness=-50 * system.wheel_stiffness)
    with pytest.raises(SimulationError) as err:
        passage(params, case, unstable)
    text = str(err.value)
    assert "model c" in text and "step " in text and "t = " in text and "dt = 0.001" in text


def test_non_finite_load_is_caught():
    params = SimulationParameters(model="moving", alpha=1.0)
    case = resolve(params)
    system = assemble("moving", case.train)
    loads = system.axle_load.copy()
    loads[3] = np.nan
    with pytest.raises(SimulationError, match="non-finite"):
        passage(params, case, dataclasses.replace(system, axle_load=loads))


def _limit_file_size(limit: int):
    def apply() -> None:
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # write() then fails with EFBIG

    return apply


def test_file_size_limit_during_write(tmp_path):
    out = tmp_path / "out.nc"
    proc = subprocess.run(
        [sys.executable, "-m", "trainbridge", "simulate", "--model", "moving,c", "--alpha",
         "1", "--out", str(out)],
        capture_output=True, text=True, check=False, preexec_fn=_limit_file_size(50_000),
    )  # fmt: skip
    assert proc.returncode == 1, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in proc.stderr, proc.stderr
    assert "cannot write" in lines[0] and str(out) in lines[0]
    assert list(tmp_path.iterdir()) == []  # no partial file, no temporary file


def test_read_only_folder(tmp_path, monkeypatch):
    import xarray as xr

    folder = tmp_path / "results"
    folder.mkdir()
    ds = xr.Dataset({"x": ("t", np.arange(3.0))})
    if os.geteuid() != 0:
        folder.chmod(0o500)
    else:  # root writes anywhere: make the folder refuse new files as a read-only one does
        import tempfile

        def refuse(*args, **kwargs):
            raise PermissionError(13, "Permission denied")

        monkeypatch.setattr(tempfile, "mkstemp", refuse)
    try:
        with pytest.raises(OutputError, match="read-only"):
            write_netcdf(ds, folder / "a.nc")
    finally:
        folder.chmod(0o700)
    assert list(folder.iterdir()) == []


def test_disk_full_leaves_no_partial_file(tmp_path, monkeypatch):
    """The write fails half-way (as on a full disk): the error says so, nothing is left."""
    import xarray as xr

    ds = xr.Dataset({"x": ("t", np.arange(1000.0))})

    def full(self, path, *args, **kwargs):
        with open(path, "wb") as f:
            f.write(b"\x89HDF\r\n\x1a\n half a file")
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", full)
    with pytest.raises(OutputError, match="disk full"):
        write_netcdf(ds, tmp_path / "a.nc")
    assert list(tmp_path.iterdir()) == []


def _truncate(path, keep: float = 0.5) -> None:
    data = path.read_bytes()
    path.write_bytes(data[: int(len(data) * keep)])


def test_damaged_point_file_is_named_before_aggregation(tmp_path):
    from trainbridge.aggregate import aggregate
    from trainbridge.cli import main

    files = []
    for alpha in ("0.9", "1"):
        files.append(tmp_path / f"a{alpha}.nc")
        assert main(["simulate", "--model", "moving", "--alpha", alpha, "--out",
                     str(files[-1])]) == 0  # fmt: skip
    grid = {"name": "s", "models": ["moving"], "dims": ["alpha"], "sweep": {"alpha": [0.9, 1.0]},
            "points": [{"values": [0.9], "file": str(files[0])},
                       {"values": [1.0], "file": str(files[1])}], "train": "t"}  # fmt: skip
    assert aggregate(grid).sizes["alpha"] == 2
    _truncate(files[1])
    with pytest.raises(InputError) as err:
        aggregate(grid)
    text = str(err.value)
    assert str(files[1]) in text and "delete it" in text and "damaged" in text
    files[1].write_bytes(b"\x00" * 4096)  # corrupted instead of truncated
    with pytest.raises(InputError, match=r"a1\.nc"):
        aggregate(grid)


def test_damaged_study_file_is_named_before_a_figure(tmp_path):
    from trainbridge.plots import paper as figures

    study = tmp_path / "speed.nc"
    study.write_bytes(b"CDF\x01 not really")
    out = {"pdf": str(tmp_path / "f.pdf"), "png": str(tmp_path / "f.png")}
    with pytest.raises(InputError, match=r"speed\.nc.*delete it"):
        figures.draw("fig03_daf_alpha", {"speed": str(study)}, out, "caption")
    assert not (tmp_path / "f.png").exists()


def test_a_workflow_scripts_error_is_in_its_log(tmp_path, monkeypatch):
    """Snakemake points a failed job at its log: the traceback must be there (it went to the
    terminal only, leaving an empty log), and the error still raised."""
    from pathlib import Path
    from types import SimpleNamespace

    monkeypatch.syspath_prepend(str(Path(__file__).parents[1] / "workflow" / "scripts"))
    from _helpers import run

    def main(smk):
        print("drawing")
        raise KeyError("twist_max")

    log = tmp_path / "job.log"
    with pytest.raises(KeyError):
        run(main, SimpleNamespace(log=[str(log)]))
    text = log.read_text()
    assert text.startswith("drawing\n") and "Traceback" in text and "KeyError: 'twist_max'" in text
    assert sys.stderr is sys.__stderr__
