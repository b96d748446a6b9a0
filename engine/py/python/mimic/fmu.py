"""Third-party FMUs (FMI 2.0 / 3.0 Co-Simulation) in mimic.

    import mimic
    info = mimic.fmu.inspect("models/plant.fmu")
    [v["name"] for v in info["variables"] if v["causality"] == "output"]

A system file runs an FMU as a unit with ``kind = "fmu"`` and ``fmu = "models/plant.fmu"``
(see ``docs/fmi.md``); ``mimic.System.load`` runs such systems like any other.
"""

import os
import shutil
from pathlib import Path

from ._native import fmu_export as _export
from ._native import fmu_inspect as _inspect


def inspect(path):
    """What mimic sees in the FMU at ``path``: ``fmi_version``, ``model_name``,
    ``model_identifier``, ``instantiation_token``, ``capabilities``,
    ``default_experiment`` and ``variables`` (a list of dicts with ``name``, ``vr``
    (mimic's), ``fmu_vr`` (the FMU's), ``type`` (FMI), ``lane`` (mimic's), ``causality``,
    ``variability``, ``initial``, ``dims``, ``start``, ``unit``, ``description``).
    Reads the archive only; loads no code. Raises :class:`mimic.SystemFileError` naming
    the archive for a file that is not a usable FMU."""
    return _inspect(str(path))


def _library():
    """libmimic_fmu.so: $MIMIC_FMU_LIBRARY, else beside this package, else the repository's
    target/release (a development install), else beside the `mimic` binary on PATH."""
    env = os.environ.get("MIMIC_FMU_LIBRARY")
    if env:
        return Path(env)
    here = Path(__file__).resolve().parent
    candidates = [here / "libmimic_fmu.so", here.parents[3] / "target" / "release" / "libmimic_fmu.so"]
    exe = shutil.which("mimic")
    if exe:
        candidates.append(Path(exe).resolve().parent / "libmimic_fmu.so")
    for c in candidates:
        if c.is_file():
            return c
    raise FileNotFoundError(
        "libmimic_fmu.so not found (build it with `cargo build --release -p mimic-fmu`, or set MIMIC_FMU_LIBRARY); looked in: "
        + ", ".join(str(c) for c in candidates)
    )


def export(kind, path, library=None, **params):
    """Exports the unit kind ``kind`` with ``params`` as an FMI 3.0 Co-Simulation FMU at
    ``path`` (what ``mimic export KIND -p k=v -o PATH`` writes) and returns its
    modelIdentifier. Raises :class:`mimic.SystemFileError` for an unknown kind, a kind that
    cannot be exported, or a bad parameter."""
    return _export(kind, str(path), str(library or _library()), params)


__all__ = ["export", "inspect"]
