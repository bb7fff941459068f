"""NetCDF I/O: the schema of one simulation (a `Record`), written atomically.

A simulation's result is first a `Record`: plain numpy variables with their dimensions and
CF attributes. `to_dataset` turns it into an xarray.Dataset (the Python API and every
reader); `write_record` writes it with netCDF4 directly, exactly as xarray would write the
Dataset (same variables, attributes, fill values, compression), so that a workflow job does
not pay for importing xarray and pandas (~0.3 s). tests/test_io.py compares the two files.
"""

from __future__ import annotations

import os
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from trainbridge import postprocess
from trainbridge.errors import DamagedResultError, OutputError
from trainbridge.version import __version__

if TYPE_CHECKING:
    import xarray as xr

    from trainbridge.integrator import NewmarkResult
    from trainbridge.loadmodels import CouplingSystem
    from trainbridge.simulation import Case, SimulationParameters

#: Compression of time histories; shuffle + zlib keeps a passage to a few hundred kB.
ENCODING = {"zlib": True, "complevel": 4, "shuffle": True}

Variable = tuple[tuple[str, ...], np.ndarray, dict[str, Any]]

#: CF-1.10 time coordinate (section 4.4 asks for "units since epoch"): seconds since the
#: moment the first axle enters the deck, written with the Unix epoch standing for that
#: moment. Readers get seconds with xr.open_dataset(..., decode_times=False), as
#: open_result does; decoded, t = 0 reads 1970-01-01T00:00:00.
TIME_UNITS = "seconds since 1970-01-01 00:00:00"
TIME_ATTRS = {"standard_name": "time", "axis": "T", "calendar": "proleptic_gregorian"}


@dataclass
class Record:
    """A Dataset without xarray: name -> (dims, values, attrs) for data and coordinates."""

    data: dict[str, Variable]
    coords: dict[str, Variable]
    attrs: dict[str, Any] = field(default_factory=dict)

    def value(self, name: str) -> float:
        """A scalar data variable as a float."""
        return float(self.data[name][1])


def _var(dims, data, units: str, long_name: str, **extra) -> Variable:
    dims = (dims,) if isinstance(dims, str) else tuple(dims)
    return dims, np.asarray(data), {"units": units, "long_name": long_name, **extra}


def to_dataset(record: Record) -> xr.Dataset:
    """The Record as an xarray.Dataset (CF-style units and long_name on every variable)."""
    import xarray as xr

    def var(v: Variable) -> xr.Variable:
        return xr.Variable(v[0], v[1], attrs=dict(v[2]))

    return xr.Dataset(
        {k: var(v) for k, v in record.data.items()},
        coords={k: var(v) for k, v in record.coords.items()},
        attrs=dict(record.attrs),
    )


def point_record(
    *,
    params: SimulationParameters,
    case: Case,
    system: CouplingSystem,
    result: NewmarkResult,
    a_filtered: np.ndarray,
    u_static: float,
    a_deck_max: float,
) -> xr.Dataset:
    """The simulation's Record (CF-style units and long_name on every variable).

    `u_mid`, `a_mid`, `a_mid_filtered`, `daf_u` and `a_max` are at the first output point
    (mid-span of span 1 by default); with more than one output point, `u_point`, `a_point`
    and `a_point_filtered` hold them all on a `point` dimension (position along the deck).
    """
    b, t = case.bridge, case.train
    down = {"positive": "down"}
    u_mid, a_mid = result.displacement[:, 0], result.acceleration[:, 0]
    where = "mid-span" if not b.output_points else f"x = {b.outputs[0]:g} m"
    filt = dict(filter=f"zero-phase Butterworth, order {postprocess.FILTER_ORDER} forward-backward")
    data = {
        "u_mid": _var("time", u_mid, "m", f"{where} vertical displacement", **down),
        "a_mid": _var("time", a_mid, "m s-2", f"{where} vertical acceleration, unfiltered",
                      **down),
        "a_mid_filtered": _var(
            "time", a_filtered[:, 0], "m s-2",
            f"{where} vertical acceleration, low-pass {b.cutoff_frequency:g} Hz", **down, **filt,
        ),
        "axle_offset": _var("axle", system.axle_offset, "m", "axle distance behind first axle"),
        "axle_load": _var("axle", system.axle_load, "N", "static axle load F_G"),
        "daf_u": _var((), postprocess.daf(u_mid, u_static), "1",
                      f"dynamic amplification factor of {where} displacement"),
        "u_static": _var((), u_static, "m", f"maximum static {where} displacement", **down),
        "a_max": _var((), postprocess.a_max(a_filtered[:, 0]), "m s-2",
                      f"maximum absolute filtered {where} acceleration"),
        "a_deck_max": _var((), a_deck_max, "m s-2",
                           "maximum absolute filtered acceleration anywhere on the deck"),
        "speed": _var((), case.speed, "m s-1", "train speed"),
        "alpha": _var((), case.speed / t.critical_speed(b), "1", "speed parameter v/(f_b d)"),
        "kappa": _var((), t.kappa(b), "1", "frequency ratio f_vb/f_b"),
        "gamma": _var((), t.gamma(b), "1", "mass ratio M_v/M_b"),
        "f_b": _var((), b.f1, "Hz", "fundamental bridge frequency"),
        "mode_frequency": _var("mode", case.basis.frequencies, "Hz", "natural frequency"),
        "mode_damping_ratio": _var("mode", case.basis.zeta, "1", "modal damping ratio"),
    }  # fmt: skip
    coords = {
        "time": _var(
            "time",
            result.time,
            TIME_UNITS,
            "time since the first axle entered the deck (the epoch stands for that moment)",
            **TIME_ATTRS,
        ),
        "axle": _var("axle", np.arange(1, system.axle_offset.size + 1), "1", "axle number"),
        "mode": _var("mode", np.arange(1, case.basis.n_modes + 1), "1", "bridge mode number"),
    }
    if b.outputs.size > 1:
        coords["point"] = _var("point", b.outputs, "m", "output point along the deck")
        data["u_point"] = _var(
            ("time", "point"),
            result.displacement,
            "m",
            "vertical displacement at the output points",
            **down,
        )
        data["a_point"] = _var(
            ("time", "point"),
            result.acceleration,
            "m s-2",
            "vertical acceleration at the output points, unfiltered",
            **down,
        )
        data["a_point_filtered"] = _var(
            ("time", "point"), a_filtered, "m s-2",
            f"vertical acceleration at the output points, low-pass {b.cutoff_frequency:g} Hz",
            **down, **filt,
        )  # fmt: skip
    if result.contact_force is not None:
        data["contact_force"] = _var(("time", "axle"), result.contact_force, "N",
                                     "wheel-rail contact force", **down)  # fmt: skip
    if result.unit_displacement is not None:
        data["vehicle_displacement"] = _var(
            ("time", "vehicle_dof"), result.unit_displacement, "m",
            "vehicle displacement from static equilibrium", **down,
        )  # fmt: skip
    if result.unit_displacement is not None:
        coords["vehicle_dof"] = (("vehicle_dof",), np.array(system.dof_names), {})
    bridge_attrs = {
        "bridge_model": type(b).__name__,
        "bridge_length": b.length,
        "bridge_spans": ", ".join(f"{s:g}" for s in b.spans),
        "bridge_damping": b.damping.description,
    }
    if hasattr(b, "bending_stiffness"):  # the analytic span
        bridge_attrs.update(bridge_mass_per_length=b.mass_per_length,
                            bridge_bending_stiffness=b.bending_stiffness)  # fmt: skip
    bridge_attrs["bridge_damping_ratio"] = b.damping_ratio
    attrs = {
        "title": f"{params.model} passage of {t.name} over {b.name}",
        "Conventions": "CF-1.10",
        "history": f"trainbridge {__version__} simulate",
        "source": f"trainbridge {__version__}",
        "trainbridge_version": __version__,
        "model": params.model,
        "train": t.name,
        "bridge": b.name,
        **bridge_attrs,
        "n_modes": case.n_modes,
        "dt": params.dt,
        "cutoff_frequency": b.cutoff_frequency,
        "newmark_beta": 0.25,
        "newmark_gamma": 0.5,
        **case.scale,
        **params.attrs(),
        "references": "Liu, Reynders, De Roeck, Lombaert (2009), J. Sound Vib. 325, 240-251",
    }
    return Record(data, coords, attrs)


#: Variables that differ between load models at one parameter point.
MODEL_VARIABLES = ("u_mid", "a_mid", "a_mid_filtered", "daf_u", "a_max", "a_deck_max",
                   "u_point", "a_point", "a_point_filtered", "contact_force")  # fmt: skip


def stack_records(records: list[Record]) -> Record:
    """Several load models at one parameter point in one Record with a `model` dimension.

    Variables that depend on the model (MODEL_VARIABLES) gain the dimension, first; the axle
    geometry, u_static, speed and the ratios are shared (and must be equal). Attributes that
    differ between the models (model, title, param_model) are dropped; `model` becomes a
    coordinate. The same as xarray.concat(..., combine_attrs="drop_conflicts").
    """
    models = [r.attrs["model"] for r in records]
    if len(set(models)) != len(models):
        raise ValueError(f"models repeat: {models}")
    if any("vehicle_displacement" in r.data for r in records):
        raise ValueError("vehicle DOFs differ between models: write one model per file")
    first = records[0]
    data = {}
    for name, (dims, values, attrs) in first.data.items():
        if name in MODEL_VARIABLES:
            data[name] = (("model", *dims), np.stack([r.data[name][1] for r in records]), attrs)
        else:
            if not all(np.array_equal(r.data[name][1], values) for r in records[1:]):
                raise ValueError(f"'{name}' differs between the models")
            data[name] = (dims, values, attrs)
    coords = dict(first.coords)
    coords["model"] = (("model",), np.array(models), {"long_name": "load model"})
    attrs = {k: v for k, v in first.attrs.items()
             if all(k in r.attrs and _same(r.attrs[k], v) for r in records[1:])}  # fmt: skip
    attrs["models"] = ",".join(models)
    attrs["title"] = f"{', '.join(models)} at one parameter point"
    return Record(data, coords, attrs)


def stack_models(datasets: list[xr.Dataset]) -> xr.Dataset:
    """stack_records for Datasets (see there)."""
    import xarray as xr

    models = [ds.attrs["model"] for ds in datasets]
    if len(set(models)) != len(models):
        raise ValueError(f"models repeat: {models}")
    if any("vehicle_displacement" in ds for ds in datasets):
        raise ValueError("vehicle DOFs differ between models: write one model per file")
    names = [v for v in MODEL_VARIABLES if v in datasets[0]]
    out = xr.concat(
        datasets,
        dim=xr.Variable("model", models, attrs={"long_name": "load model"}),
        data_vars=names,
        coords="minimal",
        compat="equals",
        combine_attrs="drop_conflicts",
    )
    out.attrs["models"] = ",".join(models)
    out.attrs["title"] = f"{', '.join(models)} at one parameter point"
    return out


def _same(a: Any, b: Any) -> bool:
    return bool(np.array_equal(a, b)) if isinstance(a, np.ndarray | list) else a == b


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _atomic(path: str | Path, write) -> Path:
    """Call write(tmp) for a temporary file in the same folder, then rename it to `path`.

    A crash leaves either the old file or none, never a half-written one.
    """
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        for stale in path.parent.glob(f".{path.name}.*.tmp"):  # left by a killed writer
            stale.unlink(missing_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    except OSError as exc:
        raise OutputError(f"cannot write '{path}': {exc.strerror or exc} (is the folder "
                          "read-only?)") from None  # fmt: skip
    os.close(fd)
    os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; the result is an ordinary file
    try:
        write(tmp)
        os.replace(tmp, path)
    except (OSError, RuntimeError) as exc:  # netCDF4 reports a full disk as RuntimeError
        Path(tmp).unlink(missing_ok=True)
        raise OutputError(f"cannot write '{path}': {exc} (disk full or a file-size limit?); "
                          "no partial file was left") from None  # fmt: skip
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def write_netcdf(ds: xr.Dataset, path: str | Path) -> Path:
    """Write `ds` to `path` atomically (a temporary file in the same folder, then rename);
    every data variable with dimensions is compressed (ENCODING)."""
    encoding = {name: dict(ENCODING) for name, var in ds.data_vars.items() if var.ndim > 0}
    # CF 2.5.1: a coordinate variable must not have a _FillValue
    encoding.update({name: {"_FillValue": None} for name in ds.coords})
    return _atomic(path, lambda tmp: ds.to_netcdf(tmp, engine="netcdf4", encoding=encoding))


def write_text(path: str | Path, text: str) -> Path:
    """Write a text file atomically (as write_netcdf)."""
    return _atomic(path, lambda tmp: Path(tmp).write_text(text))


def write_record(record: Record, path: str | Path) -> Path:
    """Write a Record atomically with netCDF4, as write_netcdf(to_dataset(record)) would."""
    return _atomic(path, lambda tmp: _write_nc4(record, tmp))


def _write_nc4(record: Record, path: str) -> None:
    """In xarray's order: global attributes, dimensions, every variable, then the data."""
    import netCDF4

    variables = {**record.data, **record.coords}  # xarray's order: data, then coordinates
    with netCDF4.Dataset(path, "w", format="NETCDF4") as nc:
        nc.setncatts(record.attrs)
        for dims, values, _ in variables.values():
            for dim, size in zip(dims, np.shape(values), strict=True):
                if dim not in nc.dimensions:
                    nc.createDimension(dim, size)
        created = []
        for name, (dims, values, attrs) in variables.items():
            values = np.asarray(values)
            if values.dtype.kind == "U":  # strings: variable-length, as xarray writes them
                var = nc.createVariable(name, str, dims)
                values = values.astype(object)
            else:
                compress = name in record.data and values.ndim > 0
                fill = np.nan if values.dtype.kind == "f" and name in record.data else None
                var = nc.createVariable(
                    name, values.dtype, dims, zlib=compress, complevel=4, shuffle=True,
                    fill_value=fill,
                )  # fmt: skip
            var.setncatts(attrs)
            created.append((var, values))
        for var, values in created:
            var.set_auto_maskandscale(False)
            var[...] = values


def open_result(path: str | Path, required: tuple[str, ...] = ()) -> xr.Dataset:
    """Open a results file (point, study) fully into memory, or raise DamagedResultError
    naming it and how to recover: a truncated or corrupted file is found here, before any
    aggregate or figure is made from it."""
    import xarray as xr

    try:
        with xr.open_dataset(path, decode_times=False) as ds:
            missing = [v for v in required if v not in ds.variables]
            if missing:
                raise ValueError(f"variables {', '.join(missing)} are missing")
            return ds.load()
    except (OSError, ValueError, RuntimeError, KeyError, IndexError) as exc:
        raise DamagedResultError(
            f"results file '{path}' is damaged or incomplete ({str(exc).splitlines()[0]}); "
            "delete it and run snakemake again: only that file, and what is made from it, "
            "will be remade"
        ) from None
