"""`MujocoSim`: a small array-based simulator over any MJCF file.

Time advances in control steps of `substeps` physics steps (`control_dt = substeps *
timestep`). Inputs are actuator controls (for the position servos of the shipped models: joint
targets in rad or m) and mocap poses; outputs are joint positions and velocities, site and body
poses, centres of mass, contacts and sensors, all as numpy arrays with the shapes given in the
docstrings. The full state round-trips through `get_state`/`set_state` (`mj_getState` /
`mj_setState` with `mjSTATE_INTEGRATION`: the full physics state — time, qpos, qvel, act,
warm start, mocap poses — plus the user inputs ctrl and applied forces), so a caller can roll
back and replay bit for bit (`mjSTATE_FULLPHYSICS` alone replays only to ~1e-16 here).

Conventions: positions in m in the world frame; rotation matrices `rot_frame_to_world` (3, 3);
quaternions (w, x, y, z); free joint velocities as in MuJoCo (linear in world, angular in the
body frame).
"""
from __future__ import annotations

import pathlib
from typing import Sequence

import mujoco
import numpy as np

from .errors import ShapeError, UnknownNameError
from .models import model_path

_STATE = mujoco.mjtState.mjSTATE_INTEGRATION


def _names(model: mujoco.MjModel, obj: mujoco.mjtObj, count: int) -> list[str]:
    return [mujoco.mj_id2name(model, obj, i) or "" for i in range(count)]


class MujocoSim:
    """One MuJoCo model and its state.

    Args:
        model_path: an MJCF file (includes resolve relative to it).
        substeps: physics steps per control step (`step()` runs `substeps * n` `mj_step`s).
        keyframe: name of a `<key>` to start from (and to `reset()` to); None starts at qpos0.
    """

    def __init__(self, model_path: str | pathlib.Path, *, substeps: int = 1,
                 keyframe: str | None = None):
        if substeps < 1:
            raise ValueError(f"substeps must be >= 1, got {substeps}")
        self.path = pathlib.Path(model_path)
        self.model = mujoco.MjModel.from_xml_path(str(self.path))
        self.data = mujoco.MjData(self.model)
        self.substeps = int(substeps)
        self.keyframe = keyframe
        self.reset()

    @classmethod
    def from_name(cls, name: str, **kwargs) -> "MujocoSim":
        """A shipped model by short name (`mimic_sims.MODELS`), e.g. "hrp4", "airhockey"."""
        return cls(model_path(name), **kwargs)

    # ----- sizes and names ---------------------------------------------------------------
    @property
    def timestep(self) -> float:
        """Physics step in s."""
        return float(self.model.opt.timestep)

    @property
    def control_dt(self) -> float:
        """Duration of one control step in s."""
        return self.timestep * self.substeps

    @property
    def time(self) -> float:
        """Simulated time in s."""
        return float(self.data.time)

    @property
    def nq(self) -> int:
        return int(self.model.nq)

    @property
    def nv(self) -> int:
        return int(self.model.nv)

    @property
    def nu(self) -> int:
        return int(self.model.nu)

    @property
    def joint_names(self) -> list[str]:
        return _names(self.model, mujoco.mjtObj.mjOBJ_JOINT, self.model.njnt)

    @property
    def actuator_names(self) -> list[str]:
        return _names(self.model, mujoco.mjtObj.mjOBJ_ACTUATOR, self.model.nu)

    def _id(self, obj: mujoco.mjtObj, kind: str, name: str, count: int) -> int:
        i = mujoco.mj_name2id(self.model, obj, name)
        if i < 0:
            raise UnknownNameError(kind, name, _names(self.model, obj, count))
        return i

    def _check(self, what: str, x, shape: tuple) -> np.ndarray:
        a = np.asarray(x, dtype=float)
        if a.shape != shape:
            raise ShapeError(what, shape, a.shape)
        return a

    # ----- lifecycle ---------------------------------------------------------------------
    def reset(self, keyframe: str | None = None) -> None:
        """Back to the keyframe (the constructor's unless given) or to qpos0; runs mj_forward."""
        key = keyframe if keyframe is not None else self.keyframe
        if key is None:
            mujoco.mj_resetData(self.model, self.data)
        else:
            k = self._id(mujoco.mjtObj.mjOBJ_KEY, "keyframe", key, self.model.nkey)
            mujoco.mj_resetDataKeyframe(self.model, self.data, k)
        mujoco.mj_forward(self.model, self.data)

    def step(self, n: int = 1) -> None:
        """Advance `n` control steps (`n * substeps` physics steps) with the current controls."""
        mujoco.mj_step(self.model, self.data, nstep=n * self.substeps)

    # ----- inputs ------------------------------------------------------------------------
    @property
    def ctrl(self) -> np.ndarray:
        """Actuator controls, shape (nu,) (a copy)."""
        return self.data.ctrl.copy()

    def set_ctrl(self, ctrl) -> None:
        """Set all actuator controls, shape (nu,); for position servos these are joint targets."""
        self.data.ctrl[:] = self._check("ctrl", ctrl, (self.nu,))

    def set_actuator_targets(self, names: Sequence[str], values) -> None:
        """Set the controls of the named actuators, `values` shape (len(names),)."""
        v = self._check("values", values, (len(names),))
        for name, x in zip(names, v):
            self.data.ctrl[self._id(mujoco.mjtObj.mjOBJ_ACTUATOR, "actuator", name, self.nu)] = x

    def hold(self) -> None:
        """The hold controller: every joint-driven actuator targets its joint's current position.

        With the shipped models' position servos this keeps the present posture.
        """
        for a in range(self.nu):
            if self.model.actuator_trntype[a] == mujoco.mjtTrn.mjTRN_JOINT:
                j = self.model.actuator_trnid[a, 0]
                self.data.ctrl[a] = self.data.qpos[self.model.jnt_qposadr[j]]

    def set_mocap_pose(self, body: str, pos, quat=None) -> None:
        """Move a mocap body: `pos` (3,) in m, `quat` (4,) (w, x, y, z) or None to keep it.

        Body and site poses are updated at once (mj_kinematics); dynamics see it next step.
        """
        b = self._id(mujoco.mjtObj.mjOBJ_BODY, "body", body, self.model.nbody)
        m = int(self.model.body_mocapid[b])
        if m < 0:
            mocap = [n for i, n in enumerate(_names(self.model, mujoco.mjtObj.mjOBJ_BODY, self.model.nbody))
                     if self.model.body_mocapid[i] >= 0]
            raise UnknownNameError("mocap body", body, mocap)
        self.data.mocap_pos[m] = self._check("pos", pos, (3,))
        if quat is not None:
            q = self._check("quat", quat, (4,))
            self.data.mocap_quat[m] = q / np.linalg.norm(q)
        mujoco.mj_kinematics(self.model, self.data)

    # ----- outputs -----------------------------------------------------------------------
    @property
    def qpos(self) -> np.ndarray:
        """Generalized positions, shape (nq,) (a copy)."""
        return self.data.qpos.copy()

    @property
    def qvel(self) -> np.ndarray:
        """Generalized velocities, shape (nv,) (a copy)."""
        return self.data.qvel.copy()

    def joint_positions(self, names: Sequence[str]) -> np.ndarray:
        """Positions of 1-dof (hinge, slide) joints, shape (len(names),)."""
        return np.array([self.data.qpos[self.model.jnt_qposadr[self._joint(n)]] for n in names])

    def joint_velocities(self, names: Sequence[str]) -> np.ndarray:
        """Velocities of 1-dof (hinge, slide) joints, shape (len(names),)."""
        return np.array([self.data.qvel[self.model.jnt_dofadr[self._joint(n)]] for n in names])

    def _joint(self, name: str) -> int:
        return self._id(mujoco.mjtObj.mjOBJ_JOINT, "joint", name, self.model.njnt)

    def site_pose(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """`(pos_site_in_world (3,), rot_site_to_world (3, 3))`."""
        s = self._id(mujoco.mjtObj.mjOBJ_SITE, "site", name, self.model.nsite)
        return self.data.site_xpos[s].copy(), self.data.site_xmat[s].reshape(3, 3).copy()

    def site_positions(self, names: Sequence[str]) -> np.ndarray:
        """Positions of several sites in the world, shape (len(names), 3)."""
        ids = [self._id(mujoco.mjtObj.mjOBJ_SITE, "site", n, self.model.nsite) for n in names]
        return self.data.site_xpos[ids].copy()

    def body_pose(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """`(pos_body_in_world (3,), quat_body_to_world (4,) w x y z)`."""
        b = self._id(mujoco.mjtObj.mjOBJ_BODY, "body", name, self.model.nbody)
        return self.data.xpos[b].copy(), self.data.xquat[b].copy()

    def com(self, body: str = "world") -> np.ndarray:
        """Centre of mass of a body's subtree in the world, shape (3,) ("world": everything)."""
        b = self._id(mujoco.mjtObj.mjOBJ_BODY, "body", body, self.model.nbody)
        return self.data.subtree_com[b].copy()

    def contacts(self) -> list[tuple[str, str, float]]:
        """Active contacts as `(geom1, geom2, signed distance in m)`."""
        out = []
        for c in self.data.contact[: self.data.ncon]:
            g1 = mujoco.mj_id2name(self.model, mujoco.mjtObj.mjOBJ_GEOM, c.geom1) or f"#{c.geom1}"
            g2 = mujoco.mj_id2name(self.model, mujoco.mjtObj.mjOBJ_GEOM, c.geom2) or f"#{c.geom2}"
            out.append((g1, g2, float(c.dist)))
        return out

    def contact_flags(self, geoms: Sequence[str], other: str | None = None) -> np.ndarray:
        """For each named geom, whether it touches anything (or geom `other`), shape (k,) bool."""
        ids = [self._id(mujoco.mjtObj.mjOBJ_GEOM, "geom", g, self.model.ngeom) for g in geoms]
        oid = None if other is None else self._id(mujoco.mjtObj.mjOBJ_GEOM, "geom", other, self.model.ngeom)
        flags = np.zeros(len(ids), dtype=bool)
        g1 = self.data.contact.geom1[: self.data.ncon]
        g2 = self.data.contact.geom2[: self.data.ncon]
        for k, g in enumerate(ids):
            if oid is None:
                flags[k] = bool(np.any((g1 == g) | (g2 == g)))
            else:
                flags[k] = bool(np.any(((g1 == g) & (g2 == oid)) | ((g1 == oid) & (g2 == g))))
        return flags

    def sensor(self, name: str) -> np.ndarray:
        """A sensor's reading, shape (sensor_dim,)."""
        s = self._id(mujoco.mjtObj.mjOBJ_SENSOR, "sensor", name, self.model.nsensor)
        a, n = self.model.sensor_adr[s], self.model.sensor_dim[s]
        return self.data.sensordata[a:a + n].copy()

    # ----- state -------------------------------------------------------------------------
    @property
    def state_size(self) -> int:
        """Length of the full physics state vector."""
        return int(mujoco.mj_stateSize(self.model, _STATE))

    def get_state(self) -> np.ndarray:
        """Physics state and user inputs (`mjSTATE_INTEGRATION`), shape (state_size,)."""
        s = np.empty(self.state_size)
        mujoco.mj_getState(self.model, self.data, s, _STATE)
        return s

    def set_state(self, state) -> None:
        """Restore a state from `get_state` (controls included) and run mj_forward."""
        s = self._check("state", state, (self.state_size,))
        mujoco.mj_setState(self.model, self.data, s, _STATE)
        mujoco.mj_forward(self.model, self.data)
