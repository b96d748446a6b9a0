"""mimic_sims: MuJoCo simulators over MJCF files, array in, array out.

    from mimic_sims import MujocoSim
    sim = MujocoSim.from_name("hrp4", keyframe="stand", substeps=5)
    sim.hold()                       # position servos keep the current posture
    sim.step(100)                    # 100 control steps of 5 physics steps each
    pos, rot = sim.site_pose("l_hand")

The package knows nothing of any co-simulation protocol; adapters wrap it.
"""
from .errors import ShapeError, SimError, UnknownNameError
from .models import MODELS, MODELS_DIR, model_path
from .simulator import MujocoSim

__all__ = [
    "MODELS",
    "MODELS_DIR",
    "MujocoSim",
    "ShapeError",
    "SimError",
    "UnknownNameError",
    "model_path",
]
