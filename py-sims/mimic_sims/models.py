"""The MJCF models shipped with mimic_sims (files in `py-sims/models/`)."""
from __future__ import annotations

import pathlib

from .errors import UnknownNameError

MODELS_DIR = pathlib.Path(__file__).resolve().parent.parent / "models"

#: name -> file: robots, then scenes that include a robot.
MODELS = {
    "planar3": "planar3.xml",
    "iiwa7": "iiwa7.xml",
    "hrp4": "hrp4.xml",
    "airhockey": "scene_airhockey.xml",
    "bin_litter": "scene_bin_litter.xml",
    "button": "scene_button.xml",
    "cup": "scene_cup.xml",
}


def model_path(name: str) -> pathlib.Path:
    """Path of a shipped model by short name (see `MODELS`)."""
    try:
        return MODELS_DIR / MODELS[name]
    except KeyError:
        raise UnknownNameError("model", name, sorted(MODELS)) from None
