"""NetCDF I/O: the Dataset schema of one simulation, written atomically."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import xarray as xr

from trainbridge import postprocess
from trainbridge.version import __version__

if TYPE_CHECKING:
    from trainbridge.integrator import NewmarkResult
    from trainbridge.loadmodels import CouplingSystem
    from trainbridge.simulation import Case, SimulationParameters

#: Compression of time histories; shuffle + zlib keeps a passage to a few hundred kB.
ENCODING = {"zlib": True, "complevel": 4, "shuffle": True}


def _var(dims, data, units: str, long_name: str, **extra) -> xr.Variable:
    return xr.Variable(dims, data, attrs={"units": units, "long_name": long_name, **extra})


def to_dataset(
    *,
    params: SimulationParameters,
    case: Case,
    system: CouplingSystem,
    result: NewmarkResult,
    a_filtered: np.ndarray,
    u_static: float,
    a_deck_max: float,
) -> xr.Dataset:
    """The simulation's Dataset (CF-style units and long_name on every variable).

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
        "time": _var("time", result.time, "s", "time since the first axle entered the deck"),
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
        coords["vehicle_dof"] = ("vehicle_dof", list(system.dof_names))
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
    return xr.Dataset(data, coords=coords, attrs=attrs)


#: Variables that differ between load models at one parameter point.
MODEL_VARIABLES = ("u_mid", "a_mid", "a_mid_filtered", "daf_u", "a_max", "a_deck_max",
                   "u_point", "a_point", "a_point_filtered", "contact_force")  # fmt: skip


def stack_models(datasets: list[xr.Dataset]) -> xr.Dataset:
    """Several load models at one parameter point in one Dataset with a `model` dimension.

    Variables that depend on the model (MODEL_VARIABLES) gain the dimension; the axle
    geometry, u_static, speed and the ratios are shared. Attributes that differ between the
    models (model, title, param_model) are dropped; `model` becomes a coordinate.
    """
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


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_netcdf(ds: xr.Dataset, path: str | Path) -> Path:
    """Write `ds` to `path` atomically: a temporary file in the same folder, then rename.

    A crash leaves either the old file or none, never a half-written one.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    for stale in path.parent.glob(f".{path.name}.*.tmp"):  # left by a killed writer
        stale.unlink(missing_ok=True)
    encoding = {name: dict(ENCODING) for name, var in ds.data_vars.items() if var.ndim > 0}
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; the result is an ordinary file
    try:
        ds.to_netcdf(tmp, engine="netcdf4", encoding=encoding)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path
