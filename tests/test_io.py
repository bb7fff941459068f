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
        open(args[0], "wb").write(b"half")  # a partial file, then the crash
        raise KeyboardInterrupt

    monkeypatch.setattr(xr.Dataset, "to_netcdf", boom)
    with pytest.raises(KeyboardInterrupt):
        write_netcdf(ds, path)
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.nc"]


def test_same_inputs_same_numbers(ds):
    again = simulate("a", alpha=0.7)
    np.testing.assert_array_equal(again.a_mid_filtered.values, ds.a_mid_filtered.values)
