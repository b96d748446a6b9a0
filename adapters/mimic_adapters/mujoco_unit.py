"""`MujocoUnit`: a generic co-simulation unit over any MJCF model (issue 5).

One MuJoCo model (through `mimic_sims.MujocoSim`) as a `mimic.Unit`. The system file picks
the model and what it exposes::

    [[units]]
    name = "arm"
    kind = "python"
    module = "mimic_adapters.mujoco_unit:MujocoUnit"
    parameters = { model = "planar3", keyframe = "home", substeps = 10, sites = ["p3_ee"] }

Parameters (all optional except `model`):

* ``model``: an MJCF file (absolute, or relative to the system file's directory; see
  :func:`resolve_model`) or the short name of a model shipped with mimic_sims ("planar3",
  "iiwa7", "hrp4", "airhockey", ...).
* ``substeps``: physics steps per communication step. The communication step must equal
  ``substeps * timestep``; when absent it is derived from the first step (it must be a whole
  multiple of the model's timestep).
* ``keyframe``: a ``<key>`` to start from; ``hold = true`` sets the initial controls of
  joint-driven actuators to the joints' present positions (position servos keep the pose).
* ``joints``: names of hinge/slide joints -> outputs ``q``, ``qd`` (default: all of them).
* ``actuators``: names -> input ``ctrl`` and output ``force`` (default: all).
* ``sites``: -> outputs ``<site>.pos`` (3,) and, per ``orientation`` ("quat" default, "rot",
  "both", "none"), ``<site>.quat`` (4,, w x y z) and/or ``<site>.rot`` (9,, row-major
  rotation site-to-world).
* ``bodies``: -> outputs ``<body>.pos`` (3,) and ``<body>.quat`` (4,).
* ``sensors``: -> one output per sensor, named as the sensor, shape (sensor_dim,).
* ``com = true``: output ``com`` (3,), the centre of mass of the whole model; ``com = "BODY"``:
  the centre of mass of that body's subtree (a robot's alone, without the free props of its
  scene).
* ``contacts``: a list of ``[geom1, geom2]`` pairs (or ``[geom]``: that geom touches
  anything) -> output ``contacts`` (k,), 1.0 while in contact, else 0.0.
* ``mocap``: mocap body names -> inputs ``<body>.mocap_pos`` (3,) and ``<body>.mocap_quat``
  (4,, normalised on set).
* ``qpos = true``: output ``qpos`` (nq,), the model's whole generalized position (free
  joints included), and, if the model has mocap bodies, ``mocap_pos`` (nmocap * 3,) and
  ``mocap_quat`` (nmocap * 4,) of all of them: record these (a coarse ``every`` suffices)
  and a report re-renders the run from them (`mimic_sims.render`, scenarios/reports/_render.py).
* ``grasps``: a list of ``[equality, site1, site2, within]``: a weld equality of the model
  (declared ``active="false"``) that closes only when the two sites are within ``within`` m
  of each other -> input ``<equality>.request`` (1,: > 0.5 asks to close, <= 0.5 opens),
  outputs ``<equality>.active`` (1,: 1.0 while welded) and ``<equality>.distance`` (1,, m,
  |site1 - site2|). Checked before every physics step: a requested weld closes at the first
  step the sites are within reach, holding the bodies' relative pose of that instant (no
  jump); an unrequested one opens at once. A weld never closes from farther away.
* ``distances``: a list of ``[a, b]`` pairs, each a body (all its colliding geoms) or a geom ->
  outputs ``distances`` (k,, m), the smallest signed distance between a geom of ``a`` and one
  of ``b`` (``mj_geomDistance``; negative = penetration; capped at ``distance_max``, default
  0.5 m), and ``distance_contacts`` (k,), the number of active contacts between them.
* ``render``: ``"frames/"`` (PNG files; a name without a suffix or ending in "/") or
  ``"out.mp4"`` (needs imageio), with ``render_every`` (communication steps, default 1),
  ``render_width`` / ``render_height`` (default 320 x 240) and ``render_camera``. Rendering is
  offscreen and needs ``MUJOCO_GL=egl`` or ``osmesa``; otherwise, or if the GL context cannot
  be made, it is skipped with a logged warning (the reason is in ``render_skipped``).

Names in variables are the MuJoCo names with every character outside ``[A-Za-z0-9_.]``
replaced by ``_``. All arrays are float64. Outputs are consistent with the state at the end
of the step (``mj_forward`` runs after the physics steps). The whole MuJoCo state (time,
qpos, qvel, act, warm start, mocap poses, ctrl) is saved and restored for rollback.
"""
from __future__ import annotations

import logging
import math
import os
import pathlib
import re
import sys
from typing import Any, Sequence

import mimic


def _import_mujoco():
    """Imports mujoco; if the GL backend named by MUJOCO_GL breaks the import itself (e.g.
    MUJOCO_GL=osmesa without libOSMesa), imports it again with GL disabled and returns why."""
    try:
        import mujoco

        return mujoco, None
    except Exception as e:  # noqa: BLE001 - PyOpenGL raises AttributeError, OSError, ...
        gl = os.environ.get("MUJOCO_GL")
        if not gl:
            raise
        reason = f"MUJOCO_GL={gl} failed when mujoco was imported: {type(e).__name__}: {e}"
        for name in [n for n in sys.modules if n == "mujoco" or n.startswith(("mujoco.", "OpenGL"))]:
            del sys.modules[name]
        os.environ["MUJOCO_GL"] = "disable"
        try:
            import mujoco
        finally:
            os.environ["MUJOCO_GL"] = gl
        return mujoco, reason


mujoco, _GL_IMPORT_ERROR = _import_mujoco()

import numpy as np  # noqa: E402
from mimic_sims import MODELS, MujocoSim, UnknownNameError, model_path  # noqa: E402

log = logging.getLogger(__name__)

_BAD = re.compile(r"[^A-Za-z0-9_.]")
_ORIENTATIONS = ("quat", "rot", "both", "none")
_ONE_DOF = (int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE))


class MujocoUnitError(ValueError):
    """A configuration or input error of a MujocoUnit (names the offending item)."""


def _var(name: str) -> str:
    return _BAD.sub("_", name)


def resolve_model(model: str, base_dir: str | os.PathLike | None = None) -> pathlib.Path:
    """The MJCF file for `model`: an absolute path; a path relative to `base_dir` if given,
    else to the directories on ``sys.path`` (the master puts the system file's directory
    there) and then the working directory; else a mimic_sims model name."""
    p = pathlib.Path(model)
    if p.is_absolute():
        if not p.is_file():
            raise MujocoUnitError(f"model file {str(p)!r} does not exist")
        return p
    dirs = [pathlib.Path(base_dir)] if base_dir is not None else [pathlib.Path(d or ".") for d in sys.path] + [pathlib.Path.cwd()]
    for d in dirs:
        if (d / p).is_file():
            return (d / p).resolve()
    if model in MODELS:
        return model_path(model)
    raise MujocoUnitError(
        f"model {model!r} is neither an MJCF file relative to the system file's directory "
        f"nor a shipped model (shipped: {', '.join(sorted(MODELS))})"
    )


def _names(model: mujoco.MjModel, obj: mujoco.mjtObj, count: int) -> list[str]:
    return [mujoco.mj_id2name(model, obj, i) or "" for i in range(count)]


class MujocoUnit(mimic.Unit):
    """a MuJoCo model (MJCF) as a co-simulation unit"""

    can_get_and_set_state = True
    can_handle_variable_step_size = False

    def __init__(self, model: str, substeps: int | None = None, keyframe: str | None = None,
                 hold: bool = False, joints: Sequence[str] | None = None,
                 actuators: Sequence[str] | None = None, sites: Sequence[str] = (),
                 bodies: Sequence[str] = (), sensors: Sequence[str] = (), com: bool | str = False,
                 contacts: Sequence[Sequence[str]] = (), mocap: Sequence[str] = (),
                 orientation: str = "quat", render: Any = None, render_every: int = 1,
                 render_width: int = 320, render_height: int = 240,
                 render_camera: str | int | None = None, base_dir: str | None = None,
                 grasps: Sequence[Sequence[Any]] = (),
                 qpos: bool = False, distances: Sequence[Sequence[str]] = (),
                 distance_max: float = 0.5):
        if substeps is not None and (isinstance(substeps, bool) or int(substeps) != substeps or substeps < 1):
            raise MujocoUnitError(f"substeps must be a positive integer, got {substeps!r}")
        if orientation not in _ORIENTATIONS:
            raise MujocoUnitError(f"orientation must be one of {', '.join(_ORIENTATIONS)}, got {orientation!r}")
        self.path = resolve_model(str(model), base_dir)
        try:
            self.sim = MujocoSim(self.path, substeps=int(substeps or 1), keyframe=keyframe)
        except UnknownNameError as e:
            raise MujocoUnitError(str(e)) from None
        self.substeps = None if substeps is None else int(substeps)
        m, d = self.sim.model, self.sim.data
        self.m, self.d = m, d
        self.timestep = float(m.opt.timestep)
        J = mujoco.mjtObj

        def ids(kind: str, obj, count: int, names: Sequence[str]) -> list[int]:
            out = []
            for n in names:
                i = mujoco.mj_name2id(m, obj, str(n))
                if i < 0:
                    valid = [x for x in _names(m, obj, count) if x]
                    raise MujocoUnitError(f"{self.path.name}: no {kind} named {n!r} (valid: {', '.join(valid) or 'none'})")
                out.append(i)
            return out

        one_dof = [n for j, n in enumerate(_names(m, J.mjOBJ_JOINT, m.njnt)) if int(m.jnt_type[j]) in _ONE_DOF]
        self.joint_names = list(joints) if joints is not None else one_dof
        self._jid = ids("joint", J.mjOBJ_JOINT, m.njnt, self.joint_names)
        for n, j in zip(self.joint_names, self._jid):
            if int(m.jnt_type[j]) not in _ONE_DOF:
                raise MujocoUnitError(f"joint {n!r} is not a hinge or slide joint (1-dof joints: {', '.join(one_dof) or 'none'})")
        self._qadr = np.array([m.jnt_qposadr[j] for j in self._jid], dtype=int)
        self._vadr = np.array([m.jnt_dofadr[j] for j in self._jid], dtype=int)

        self.actuator_names = list(actuators) if actuators is not None else _names(m, J.mjOBJ_ACTUATOR, m.nu)
        self._aid = np.array(ids("actuator", J.mjOBJ_ACTUATOR, m.nu, self.actuator_names), dtype=int)
        self.site_names = list(sites)
        self._sid = ids("site", J.mjOBJ_SITE, m.nsite, self.site_names)
        self.body_names = list(bodies)
        self._bid = ids("body", J.mjOBJ_BODY, m.nbody, self.body_names)
        self.sensor_names = list(sensors)
        self._sensor = [(int(m.sensor_adr[s]), int(m.sensor_dim[s])) for s in ids("sensor", J.mjOBJ_SENSOR, m.nsensor, self.sensor_names)]
        if isinstance(com, str):
            (self._com_body,) = ids("body", J.mjOBJ_BODY, m.nbody, [com])
            self.com = True
        else:
            self._com_body = 0
            self.com = bool(com)
        self._pairs = []
        for pair in contacts:
            pair = [pair] if isinstance(pair, str) else list(pair)
            if len(pair) not in (1, 2):
                raise MujocoUnitError(f"contacts: each entry is [geom] or [geom1, geom2], got {pair!r}")
            g = ids("geom", J.mjOBJ_GEOM, m.ngeom, pair)
            self._pairs.append((g[0], g[1] if len(g) == 2 else -1))
        self.mocap_names = list(mocap)
        self._mocap = []
        for n, b in zip(self.mocap_names, ids("body", J.mjOBJ_BODY, m.nbody, self.mocap_names)):
            if m.body_mocapid[b] < 0:
                valid = [x for i, x in enumerate(_names(m, J.mjOBJ_BODY, m.nbody)) if m.body_mocapid[i] >= 0]
                raise MujocoUnitError(f"body {n!r} is not a mocap body (mocap bodies: {', '.join(valid) or 'none'})")
            self._mocap.append(int(m.body_mocapid[b]))
        self.orientation = orientation
        self._grasps = []
        for g in grasps:
            if isinstance(g, str) or len(g) != 4:
                raise MujocoUnitError(f"grasps: each entry is [equality, site1, site2, within], got {g!r}")
            (e,) = ids("equality", J.mjOBJ_EQUALITY, m.neq, [g[0]])
            if int(m.eq_type[e]) != int(mujoco.mjtEq.mjEQ_WELD) or int(m.eq_objtype[e]) != int(J.mjOBJ_BODY):
                raise MujocoUnitError(f"grasps: equality {g[0]!r} is not a weld between two bodies")
            s1, s2 = ids("site", J.mjOBJ_SITE, m.nsite, [g[1], g[2]])
            within = float(g[3])
            if not within > 0.0:
                raise MujocoUnitError(f"grasps: {g[0]!r}: within must be > 0 m, got {g[3]!r}")
            self._grasps.append({"name": str(g[0]), "eq": e, "sites": (s1, s2), "within": within, "request": 0.0})
        if not isinstance(qpos, bool):
            raise MujocoUnitError(f"qpos must be true or false, got {qpos!r}")
        self.qpos = qpos
        self._distances = [self._distance_pair(pair) for pair in distances]
        if not float(distance_max) > 0.0:
            raise MujocoUnitError(f"distance_max must be > 0 m, got {distance_max!r}")
        self._distance_max = float(distance_max)

        if hold:
            self.sim.hold()
            mujoco.mj_forward(m, d)
        self._build_table()
        self._render_cfg = self._render_config(render, render_every, render_width, render_height, render_camera)
        self.render_skipped: str | None = None
        self._renderer = None
        self._writer = None
        self._frames = 0
        self._steps = 0

    # ----- variables ---------------------------------------------------------------------
    def _build_table(self) -> None:
        """name -> (causality, shape, getter, setter); in describe() order."""
        d, m = self.d, self.m
        t: dict[str, tuple] = {}

        def add(name, causality, shape, get, set_=None, unit=None, desc=None):
            if name in t:
                raise MujocoUnitError(f"two variables would be named {name!r}; rename one of the model's items or leave it out")
            t[name] = (causality, shape, get, set_, unit, desc)

        nj, na = len(self._jid), len(self._aid)
        if nj:
            add("q", "output", (nj,), lambda: d.qpos[self._qadr], desc=f"positions of {', '.join(self.joint_names)}")
            add("qd", "output", (nj,), lambda: d.qvel[self._vadr], desc="velocities of the joints of q")
        if na:
            add("ctrl", "input", (na,), lambda: d.ctrl[self._aid], self._set_ctrl, desc=f"controls of {', '.join(self.actuator_names)}")
            add("force", "output", (na,), lambda: d.actuator_force[self._aid], desc="actuator forces of ctrl's actuators")
        rot = self.orientation in ("rot", "both")
        quat = self.orientation in ("quat", "both")
        for n, s in zip(self.site_names, self._sid):
            add(f"{_var(n)}.pos", "output", (3,), lambda s=s: d.site_xpos[s], unit="m", desc=f"position of site {n} in the world")
            if quat:
                add(f"{_var(n)}.quat", "output", (4,), lambda s=s: self._mat2quat(d.site_xmat[s]), desc=f"orientation of site {n} (w x y z)")
            if rot:
                add(f"{_var(n)}.rot", "output", (9,), lambda s=s: d.site_xmat[s], desc=f"rotation site {n} to world, row-major")
        for n, b in zip(self.body_names, self._bid):
            add(f"{_var(n)}.pos", "output", (3,), lambda b=b: d.xpos[b], unit="m", desc=f"position of body {n} in the world")
            add(f"{_var(n)}.quat", "output", (4,), lambda b=b: d.xquat[b], desc=f"orientation of body {n} (w x y z)")
        for n, (a, k) in zip(self.sensor_names, self._sensor):
            add(_var(n), "output", (k,), lambda a=a, k=k: d.sensordata[a:a + k], desc=f"sensor {n}")
        if self.com:
            add("com", "output", (3,), lambda: d.subtree_com[self._com_body], unit="m",
                desc="centre of mass of the whole model" if self._com_body == 0 else f"centre of mass of the subtree of body {_names(m, mujoco.mjtObj.mjOBJ_BODY, m.nbody)[self._com_body]}")
        if self._pairs:
            add("contacts", "output", (len(self._pairs),), self._contacts, desc="1.0 per listed geom pair in contact, else 0.0")
        if self.qpos:
            add("qpos", "output", (m.nq,), lambda: d.qpos, desc="generalized positions of the whole model (for re-rendering)")
            if m.nmocap:
                add("mocap_pos", "output", (3 * m.nmocap,), lambda: d.mocap_pos.reshape(-1), unit="m", desc="positions of all mocap bodies")
                add("mocap_quat", "output", (4 * m.nmocap,), lambda: d.mocap_quat.reshape(-1), desc="orientations of all mocap bodies (w x y z)")
        for g in self._grasps:
            n, e, (s1, s2) = _var(g["name"]), g["eq"], g["sites"]
            add(f"{n}.request", "input", (1,), lambda g=g: np.array([g["request"]]),
                lambda v, g=g: g.__setitem__("request", float(self._vector(f"{g['name']}.request", v, 1)[0])),
                desc=f"> 0.5: close weld {g['name']} once its sites are within {g['within']:g} m; <= 0.5: open it")
            add(f"{n}.active", "output", (1,), lambda e=e: np.array([float(d.eq_active[e])]), desc=f"1.0 while weld {g['name']} holds")
            add(f"{n}.distance", "output", (1,), lambda s1=s1, s2=s2: np.array([np.linalg.norm(d.site_xpos[s1] - d.site_xpos[s2])]),
                unit="m", desc=f"distance between the sites of weld {g['name']}")
        if self._distances:
            add("distances", "output", (len(self._distances),), self._pair_distances, unit="m",
                desc="smallest signed distance per listed pair (" + ", ".join(f"{a}-{b}" for a, b, _, _ in self._distances) + ")")
            add("distance_contacts", "output", (len(self._distances),), self._pair_contacts,
                desc="number of active contacts per listed pair")
        for n, i in zip(self.mocap_names, self._mocap):
            add(f"{_var(n)}.mocap_pos", "input", (3,), lambda i=i: d.mocap_pos[i], lambda v, i=i, n=n: self._set_mocap(i, n, v, pos=True), unit="m")
            add(f"{_var(n)}.mocap_quat", "input", (4,), lambda i=i: d.mocap_quat[i], lambda v, i=i, n=n: self._set_mocap(i, n, v, pos=False))
        self._table = t

    def describe(self) -> list[mimic.Variable]:
        out = []
        for name, (causality, shape, get, _set, unit, desc) in self._table.items():
            start = np.array(get(), dtype=float).copy()
            ctor = mimic.input if causality == "input" else mimic.output
            out.append(ctor(name, start=start, shape=shape, unit=unit, description=desc))
        return out

    def setup(self, start: float, stop: float | None) -> None:
        self._t0 = float(start)
        if self.substeps is not None:
            self.sim.substeps = self.substeps

    def get(self, name: str) -> Any:
        entry = self._table.get(name)
        if entry is None:
            raise MujocoUnitError(f"no variable named {name!r} (variables: {', '.join(self._table)})")
        return np.array(entry[2](), dtype=float)

    def set(self, name: str, value: Any) -> None:
        entry = self._table.get(name)
        if entry is None or entry[0] != "input":
            inputs = [n for n, e in self._table.items() if e[0] == "input"]
            raise MujocoUnitError(f"no input named {name!r} (inputs: {', '.join(inputs) or 'none'})")
        entry[3](value)

    def _vector(self, what: str, value: Any, n: int) -> np.ndarray:
        a = np.asarray(value, dtype=float).reshape(-1) if np.ndim(value) else np.asarray([value], dtype=float)
        if a.shape != (n,):
            raise MujocoUnitError(f"{what} has {a.size} element(s), expected {n}")
        if not np.all(np.isfinite(a)):
            raise MujocoUnitError(f"{what} is not finite: {a}")
        return a

    def _set_ctrl(self, value: Any) -> None:
        a = self._vector(f"ctrl (actuators {', '.join(self.actuator_names)})", value, len(self._aid))
        self.d.ctrl[self._aid] = a

    def _set_mocap(self, i: int, name: str, value: Any, pos: bool) -> None:
        if pos:
            self.d.mocap_pos[i] = self._vector(f"{name}.mocap_pos", value, 3)
        else:
            q = self._vector(f"{name}.mocap_quat", value, 4)
            norm = float(np.linalg.norm(q))
            if norm == 0.0:
                raise MujocoUnitError(f"{name}.mocap_quat is zero")
            self.d.mocap_quat[i] = q / norm

    @staticmethod
    def _mat2quat(mat: np.ndarray) -> np.ndarray:
        q = np.empty(4)
        mujoco.mju_mat2Quat(q, mat)
        return q

    def _contacts(self) -> np.ndarray:
        n = self.d.ncon
        g1, g2 = self.d.contact.geom1[:n], self.d.contact.geom2[:n]
        out = np.zeros(len(self._pairs))
        for k, (a, b) in enumerate(self._pairs):
            hit = ((g1 == a) | (g2 == a)) if b < 0 else (((g1 == a) & (g2 == b)) | ((g1 == b) & (g2 == a)))
            out[k] = 1.0 if np.any(hit) else 0.0
        return out

    def _distance_pair(self, pair: Sequence[str]) -> tuple[str, str, np.ndarray, np.ndarray]:
        """`[a, b]` (body or geom names) -> (a, b, geom ids of a, geom ids of b)."""
        m, J = self.m, mujoco.mjtObj
        if isinstance(pair, str) or len(pair) != 2:
            raise MujocoUnitError(f"distances: each entry is [a, b] (bodies or geoms), got {pair!r}")
        out = []
        for n in pair:
            g = mujoco.mj_name2id(m, J.mjOBJ_GEOM, str(n))
            if g >= 0:
                out.append(np.array([g]))
                continue
            b = mujoco.mj_name2id(m, J.mjOBJ_BODY, str(n))
            if b < 0:
                raise MujocoUnitError(f"{self.path.name}: distances: {n!r} is neither a body nor a geom")
            geoms = [i for i in range(m.ngeom) if m.geom_bodyid[i] == b and (m.geom_contype[i] or m.geom_conaffinity[i])]
            if not geoms:
                raise MujocoUnitError(f"{self.path.name}: distances: body {n!r} has no colliding geom")
            out.append(np.array(geoms))
        return str(pair[0]), str(pair[1]), out[0], out[1]

    def _pair_distances(self) -> np.ndarray:
        out = np.empty(len(self._distances))
        for k, (_, _, ga, gb) in enumerate(self._distances):
            out[k] = min(mujoco.mj_geomDistance(self.m, self.d, int(a), int(b), self._distance_max, None) for a in ga for b in gb)
        return out

    def _pair_contacts(self) -> np.ndarray:
        n = self.d.ncon
        g1, g2 = self.d.contact.geom1[:n], self.d.contact.geom2[:n]
        out = np.zeros(len(self._distances))
        for k, (_, _, ga, gb) in enumerate(self._distances):
            out[k] = float(np.sum((np.isin(g1, ga) & np.isin(g2, gb)) | (np.isin(g1, gb) & np.isin(g2, ga))))
        return out

    # ----- stepping ----------------------------------------------------------------------
    def _substeps_for(self, dt: float) -> int:
        ts = self.timestep
        if self.substeps is not None:
            if not math.isclose(dt, self.substeps * ts, rel_tol=1e-9, abs_tol=1e-12):
                raise MujocoUnitError(
                    f"the communication step dt = {dt:g} s must equal substeps * timestep = "
                    f"{self.substeps} * {ts:g} s = {self.substeps * ts:g} s ({self.path.name}); "
                    f"change substeps or the system step"
                )
            return self.substeps
        n = round(dt / ts)
        if n < 1 or not math.isclose(dt, n * ts, rel_tol=1e-9, abs_tol=1e-12):
            raise MujocoUnitError(
                f"the communication step dt = {dt:g} s is not a whole multiple of the model timestep "
                f"{ts:g} s ({self.path.name}); choose step = k * {ts:g} s or set substeps"
            )
        self.substeps = n
        self.sim.substeps = n
        return n

    def _update_grasps(self) -> None:
        """Closes each requested weld whose sites are within reach (at the bodies' present
        relative pose: `eq_data` relpos / relquat = body2 in body1's frame) and opens each
        unrequested one."""
        m, d = self.m, self.d
        for g in self._grasps:
            e = g["eq"]
            if g["request"] <= 0.5:
                d.eq_active[e] = 0
                continue
            if d.eq_active[e]:
                continue
            s1, s2 = g["sites"]
            if np.linalg.norm(d.site_xpos[s1] - d.site_xpos[s2]) > g["within"]:
                continue
            b1, b2 = int(m.eq_obj1id[e]), int(m.eq_obj2id[e])
            q1inv = np.empty(4)
            mujoco.mju_negQuat(q1inv, d.xquat[b1])
            relpos = np.empty(3)
            mujoco.mju_rotVecQuat(relpos, d.xpos[b2] - d.xpos[b1], q1inv)
            relquat = np.empty(4)
            mujoco.mju_mulQuat(relquat, q1inv, d.xquat[b2])
            m.eq_data[e, 0:3] = 0.0
            m.eq_data[e, 3:6] = relpos
            m.eq_data[e, 6:10] = relquat
            d.eq_active[e] = 1

    def do_step(self, t: float, dt: float) -> None:
        n = self._substeps_for(dt)
        if self._grasps:
            for _ in range(n):
                self._update_grasps()
                mujoco.mj_step(self.m, self.d)
        else:
            mujoco.mj_step(self.m, self.d, nstep=n)
        mujoco.mj_forward(self.m, self.d)
        self._steps += 1
        if self._render_cfg is not None and self.render_skipped is None and self._steps % self._render_cfg["every"] == 0:
            self._render()
        return None

    # ----- state -------------------------------------------------------------------------
    def save_state(self) -> Any:
        # The solver's warm start is not part of mjSTATE_INTEGRATION; without it a restored
        # run differs from the original in the last bits (checkpoints must be bit-exact).
        grasps = ([g["request"] for g in self._grasps], self.m.eq_data.copy()) if self._grasps else None
        return (self.sim.get_state(), self.d.qacc_warmstart.copy(), self.substeps, self._steps, grasps)

    def restore_state(self, state: Any) -> None:
        s, warmstart, self.substeps, self._steps, grasps = state
        if grasps is not None:
            for g, r in zip(self._grasps, grasps[0]):
                g["request"] = r
            self.m.eq_data[:] = grasps[1]
        if self.substeps is not None:
            self.sim.substeps = self.substeps
        self.sim.set_state(s)
        self.d.qacc_warmstart[:] = warmstart

    # ----- rendering ---------------------------------------------------------------------
    @staticmethod
    def _render_config(render, every, width, height, camera) -> dict | None:
        if render is None or render is False or render == "":
            return None
        cfg = dict(render) if isinstance(render, dict) else {"file": str(render)}
        cfg.setdefault("every", every)
        cfg.setdefault("width", width)
        cfg.setdefault("height", height)
        cfg.setdefault("camera", camera)
        if "file" not in cfg:
            raise MujocoUnitError("render needs a file: \"frames/\" or \"out.mp4\"")
        if int(cfg["every"]) < 1:
            raise MujocoUnitError(f"render every must be >= 1, got {cfg['every']!r}")
        cfg["every"] = int(cfg["every"])
        return cfg

    def _skip_render(self, reason: str) -> None:
        self.render_skipped = reason
        log.warning("MujocoUnit(%s): rendering skipped: %s", self.path.name, reason)

    def _render(self) -> None:
        cfg = self._render_cfg
        if self._renderer is None:
            gl = os.environ.get("MUJOCO_GL", "").lower().strip()
            if _GL_IMPORT_ERROR is not None:
                return self._skip_render(_GL_IMPORT_ERROR)
            if gl not in ("egl", "osmesa"):
                return self._skip_render(f"no headless GL backend (MUJOCO_GL={gl or 'unset'}; set MUJOCO_GL=egl or osmesa)")
            path = pathlib.Path(cfg["file"])
            try:
                self._renderer = mujoco.Renderer(self.m, int(cfg["height"]), int(cfg["width"]))
            except Exception as e:  # noqa: BLE001 - any GL failure means: no rendering
                self._renderer = None
                return self._skip_render(f"cannot create a {gl} GL context: {type(e).__name__}: {e}")
            if path.suffix.lower() in (".mp4", ".gif", ".mkv", ".webm"):
                try:
                    import imageio.v2 as imageio
                    self._writer = imageio.get_writer(str(path), fps=max(1, round(1.0 / (self.substeps * self.timestep * cfg["every"]))))
                except Exception as e:  # noqa: BLE001
                    self._renderer.close()
                    self._renderer = None
                    return self._skip_render(f"cannot write {path.name}: {type(e).__name__}: {e} (use a frames/ directory)")
            else:
                path.mkdir(parents=True, exist_ok=True)
                self._dir = path
        cam = cfg["camera"]
        self._renderer.update_scene(self.d, camera=-1 if cam is None else cam)
        img = self._renderer.render()
        if self._writer is not None:
            self._writer.append_data(img)
        else:
            from PIL import Image

            Image.fromarray(img).save(self._dir / f"frame_{self._frames:06d}.png")
        self._frames += 1

    def terminate(self) -> None:
        if self._writer is not None:
            self._writer.close()
            self._writer = None
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
