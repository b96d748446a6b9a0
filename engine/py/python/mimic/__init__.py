"""mimic: co-simulation engine for robot motion imitation, adaptation and reasoning.

    import mimic
    result = mimic.System.load("scenarios/msd_split.toml").run()
    x = result["recordings"]["msd.csv"]["mass.x"]        # numpy array

Units written in Python subclass :class:`mimic.Unit` and appear in system files as
``kind = "python"``, ``module = "package.module:Class"``.
"""

from ._native import MimicError, RunError, System, SystemFileError, __version__, describe, kinds, serve
from .unit import Unit, Variable, input, local, output, parameter
from . import classify
from .classify import ClassifyError
from . import lte
from . import fmu
from .fmu import export
from .lte import LteError

__all__ = [
    "ClassifyError",
    "LteError",
    "MimicError",
    "RunError",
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
    "output",
    "parameter",
    "serve",
]
