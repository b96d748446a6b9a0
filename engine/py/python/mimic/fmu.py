"""Third-party FMUs (FMI 2.0 / 3.0 Co-Simulation) in mimic.

    import mimic
    info = mimic.fmu.inspect("models/plant.fmu")
    [v["name"] for v in info["variables"] if v["causality"] == "output"]

A system file runs an FMU as a unit with ``kind = "fmu"`` and ``fmu = "models/plant.fmu"``
(see ``docs/fmi.md``); ``mimic.System.load`` runs such systems like any other.
"""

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


__all__ = ["inspect"]
