"""trainbridge: train-bridge dynamic interaction by modal superposition.

Data flow: Bridge -> Train -> load model (assemble) -> Newmark integrator -> post-processing
-> xarray Dataset / NetCDF. Reproduces Liu, Reynders, De Roeck & Lombaert (2009).

Names are imported lazily, so `import trainbridge.studies` (used while a workflow is
parsed) does not pay for xarray and numba.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

from trainbridge.version import __version__

_EXPORTS = {
    "AxleTrain": "trainbridge.catalogue",
    "load_train": "trainbridge.catalogue",
    "load_bridge": "trainbridge.bridge",
    "Bridge": "trainbridge.bridge",
    "InputError": "trainbridge.errors",
    "write_netcdf": "trainbridge.io",
    "MODELS": "trainbridge.loadmodels",
    "CouplingSystem": "trainbridge.loadmodels",
    "assemble": "trainbridge.loadmodels",
    "SimulationParameters": "trainbridge.parameters",
    "run": "trainbridge.simulation",
    "simulate": "trainbridge.simulation",
    "Train": "trainbridge.train",
    "VehicleType": "trainbridge.train",
}

__all__ = [
    "MODELS",
    "AxleTrain",
    "Bridge",
    "CouplingSystem",
    "InputError",
    "SimulationParameters",
    "Train",
    "VehicleType",
    "__version__",
    "assemble",
    "load_bridge",
    "load_train",
    "run",
    "simulate",
    "write_netcdf",
]

if TYPE_CHECKING:
    from trainbridge.bridge import Bridge, load_bridge
    from trainbridge.catalogue import AxleTrain, load_train
    from trainbridge.errors import InputError
    from trainbridge.io import write_netcdf
    from trainbridge.loadmodels import MODELS, CouplingSystem, assemble
    from trainbridge.parameters import SimulationParameters
    from trainbridge.simulation import run, simulate
    from trainbridge.train import Train, VehicleType


def __getattr__(name: str):
    if name in _EXPORTS:
        return getattr(importlib.import_module(_EXPORTS[name]), name)
    raise AttributeError(f"module 'trainbridge' has no attribute {name!r}")
