"""NetCDF writing: atomic (nothing half-written survives a crash), round trip exact."""

import numpy as np
import pytest
import xarray as xr

from trainbridge import simulate, write_netcdf


@pytest.fixture(scope="module")
def ds():
    return simulate("a", alpha=0.7)


def test_round_trip(ds, tmp_path):
    path = write_netcdf(ds, tmp_path / "sub" / "a.nc")
    with xr.open_dataset(path) as back:
        np.testing.assert_array_equal(back.u_mid.values, ds.u_mid.values)
        assert float(back.daf_u) == float(ds.daf_u)
        assert back.attrs == ds.attrs


def test_crash_while_writing_leaves_old_file(ds, tmp_path, monkeypatch):
    path = write_netcdf(ds, tmp_path / "a.nc")
    before = path.read_bytes()

    def boom(self, *args, **kwargs):
        with open(args[0], "wb") as f:
            f.write(b"half")  # a partial file, then the crash
        raise KeyboardInterrupt

    monkeypatch.setattr(xr.Dataset, "to_netcdf", boom)
    with pytest.raises(KeyboardInterrupt):
        write_netcdf(ds, path)
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.nc"]


def test_same_inputs_same_numbers(ds):
    again = simulate("a", alpha=0.7)
    np.testing.assert_array_equal(again.a_mid_filtered.values, ds.a_mid_filtered.values)


def _structure(path):
    """Everything a reader sees of a NetCDF file: dims, variables, dtypes, attributes,
    compression, chunking and values."""
    import netCDF4

    with netCDF4.Dataset(path) as nc:
        out = {"dims": [(k, len(v)) for k, v in nc.dimensions.items()],
               "attrs": [(k, repr(nc.getncattr(k)), type(nc.getncattr(k)).__name__)
                         for k in nc.ncattrs()], "vars": []}  # fmt: skip
        for name, var in nc.variables.items():
            var.set_auto_maskandscale(False)
            values = var[...]
            out["vars"].append((
                name, var.dimensions, str(var.dtype), var.filters(), var.chunking(),
                [(k, repr(var.getncattr(k))) for k in var.ncattrs()],
                np.asarray(values).tobytes() if var.dtype != str else list(values),
            ))  # fmt: skip
    return out


@pytest.mark.parametrize(
    ("models", "extra"),
    [(["c"], {}), (["moving", "a", "b", "c"], {}), (["moving", "c"], {"bridge":
     "config/bridges/two_span_2x20.yaml"}), (["c"], {"vehicle_dofs": True,
     "contact_forces": True})],
    ids=["one-model", "four-models", "two-span", "vehicle-dofs"],
)  # fmt: skip
def test_job_writer_matches_xarray(tmp_path, models, extra):
    """write_record (netCDF4 directly, what a job uses) writes what xarray writes."""
    from trainbridge.io import stack_models, stack_records, to_dataset, write_record
    from trainbridge.parameters import SimulationParameters
    from trainbridge.simulation import run_record

    bridge = extra.pop("bridge", None)
    records = [run_record(SimulationParameters(model=m, alpha=1.0, **extra), bridge=bridge)
               for m in models]  # fmt: skip
    if len(records) == 1:
        record, ds = records[0], to_dataset(records[0])
    else:
        record, ds = stack_records(records), stack_models([to_dataset(r) for r in records])
    record.attrs["code_version"] = ds.attrs["code_version"] = "abc"
    ours = write_record(record, tmp_path / "ours.nc")
    theirs = write_netcdf(ds, tmp_path / "xarray.nc")
    assert _structure(ours) == _structure(theirs)
