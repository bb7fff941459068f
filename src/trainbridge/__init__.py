"""trainbridge: train-bridge dynamic interaction by modal superposition.

Data flow: Bridge -> Train -> load model (assemble) -> Newmark integrator -> post-processing
-> xarray Dataset / NetCDF. Reproduces Liu, Reynders, De Roeck & Lombaert (2009).
"""

from trainbridge.bridge import Bridge
from trainbridge.errors import InputError
from trainbridge.io import write_netcdf
from trainbridge.loadmodels import MODELS, CouplingSystem, assemble
from trainbridge.simulate import SimulationParameters, run, simulate
from trainbridge.train import Train, VehicleType
from trainbridge.version import __version__

__all__ = [
    "MODELS",
    "Bridge",
    "CouplingSystem",
    "InputError",
    "SimulationParameters",
    "Train",
    "VehicleType",
    "__version__",
    "assemble",
    "run",
    "simulate",
    "write_netcdf",
]
