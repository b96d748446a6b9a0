"""mimic: co-simulation engine for robot motion imitation, adaptation and reasoning.

    import mimic
    result = mimic.System.load("scenarios/msd_split.toml").run()
    x = result.recordings["msd.csv"]["mass.x"]           # numpy array

    with mimic.System.load("scenarios/msd_split.toml").start() as sim:
        sim.run_until(5.0)
        sim.set("coupled.kc", 250.0)                     # steer a tunable parameter
        sim.run()

Master scripts build systems in code too (``mimic.System(stop=..., step=...)`` with
``add_unit``, ``connect``, ``record``, ``event``) and sweep them (:func:`mimic.sweep`);
the tutorial is docs/python.md.

Units written in Python subclass :class:`mimic.Unit` and appear in system files as
``kind = "python"``, ``module = "package.module:Class"``.
"""

from ._native import (
    MimicError,
    RunError,
    SavedState,
    Simulation,
    SimulationError,
    System,
    SystemFileError,
    __version__,
    describe,
    kinds,
    serve,
)
from .result import Result
from .sweep import SweepResult, sweep
from .unit import Unit, Variable, input, local, output, parameter
from . import classify
from .classify import ClassifyError
from . import lte
from . import mesh
from . import fmu
from .fmu import export
from .lte import LteError
from .mesh import MeshError

__all__ = [
    "ClassifyError",
    "LteError",
    "MeshError",
    "MimicError",
    "Result",
    "RunError",
    "SavedState",
    "Simulation",
    "SimulationError",
    "SweepResult",
    "System",
    "SystemFileError",
    "Unit",
    "Variable",
    "__version__",
    "classify",
    "describe",
    "export",
    "fmu",
    "input",
    "kinds",
    "local",
    "lte",
    "mesh",
    "output",
    "parameter",
    "serve",
    "sweep",
]
