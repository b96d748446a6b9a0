"""Headless offscreen rendering of MuJoCo models at recorded states (issue 20).

Reports show what happened in a run by re-rendering the model at the states the run
recorded (a unit's ``qpos`` output, see `mimic_adapters.mujoco_unit`), not by rendering
inside the co-simulation loop: the loop stays as fast as without rendering, the frames can
be chosen after the run (times of interest, resolution, camera), and a GL failure cannot end
or slow the run. The cost is recording the state, a few dozen floats per row at a coarse
recorder rate (``every``), which is small beside the run's other recordings.

Rendering is offscreen and headless: EGL (``MUJOCO_GL=egl``) or OSMesa (``MUJOCO_GL=osmesa``).
MuJoCo fixes its GL backend when it is first imported, so:

* :func:`render_states` (what reports use) renders in a child process with ``MUJOCO_GL``
  set to the caller's ``egl``/``osmesa``, or, when it is unset or names something else,
  tries ``egl`` and then ``osmesa``. A missing backend, a GL context that cannot be made or
  a crashing driver raise :class:`RenderError` naming the backends tried and why each
  failed; the caller keeps its process (and its report).
* :class:`FrameRenderer` renders in the calling process; ``MUJOCO_GL`` must already be
  ``egl`` or ``osmesa`` when mujoco is first imported, else it raises :class:`RenderError`.

Usage::

    from mimic_sims.render import render_states, write_mp4
    frames = render_states("airhockey", qpos_rows, width=320, height=240,
                           camera={"lookat": [-0.4, 0.35, 0.0], "distance": 1.9, "elevation": -90})
    # frames: (n, 240, 320, 3) uint8, one per row of qpos_rows
    write_mp4(frames, "out/run.mp4", fps=20)   # None and a reason when no encoder is found

Parameters shared by both:

* ``model``: an MJCF path or a shipped model name (`mimic_sims.MODELS`).
* ``qpos``: rows of full ``qpos`` vectors (nq,), or of the coordinates at ``qpos_adr`` (the
  others stay at ``keyframe``'s, or the model's ``qpos0``); e.g. the joint angles of a
  kinematic arm.
* ``mocap_pos`` / ``mocap_quat``: optional rows of all mocap bodies' positions (nmocap * 3)
  and orientations (nmocap * 4, w x y z), for props that are mocap bodies.
* ``camera``: None (MuJoCo's default free camera over the whole model), a camera name or id
  of the model, or a free camera ``{"lookat": [x, y, z], "distance": d, "azimuth": deg,
  "elevation": deg}`` (missing keys keep the default camera's values).
* ``width``, ``height``: pixels (at most the model's offscreen buffer,
  ``<visual><global offwidth/offheight>``, 640 x 480 by default).
* ``shadows``: shadows and reflections (off by default: with software GL they cost about
  4x, 134 against 33 ms for a 200 x 240 HRP-4 frame here).

MP4s are written with imageio + imageio-ffmpeg (pinned in requirements.txt; its wheel ships
an ffmpeg binary); without them :func:`write_mp4` returns None and :func:`encoder_problem`
says why. Command line (the child process): ``python -m mimic_sims.render JOB.npz OUT.npz``.
"""
from __future__ import annotations

import json
import os
import pathlib
import subprocess
import sys
import tempfile
from typing import Any, Sequence

import numpy as np

#: the headless backends, in the order :func:`render_states` tries them
HEADLESS = ("egl", "osmesa")


class RenderError(RuntimeError):
    """Rendering is not possible or failed: names the backend(s) and the reason."""


def _model(model: Any):
    import mujoco

    if isinstance(model, mujoco.MjModel):
        return model
    from .models import MODELS, model_path

    p = pathlib.Path(str(model))
    if not p.is_file():
        if str(model) in MODELS:
            p = model_path(str(model))
        else:
            raise RenderError(f"model {str(model)!r} is neither an MJCF file nor a shipped model "
                              f"({', '.join(sorted(MODELS))})")
    return mujoco.MjModel.from_xml_path(str(p))


def _camera(m, camera: Any):
    """MuJoCo's camera argument for `camera` (module doc); checks names and ids."""
    import mujoco as mj

    if camera is None:
        return -1
    if isinstance(camera, (int, np.integer)) and not isinstance(camera, bool):
        if not (-1 <= int(camera) < m.ncam):
            raise RenderError(f"camera id {camera} out of range (the model has {m.ncam} cameras)")
        return int(camera)
    if isinstance(camera, str):
        if mj.mj_name2id(m, mj.mjtObj.mjOBJ_CAMERA, camera) < 0:
            names = [mj.mj_id2name(m, mj.mjtObj.mjOBJ_CAMERA, i) for i in range(m.ncam)]
            raise RenderError(f"no camera named {camera!r} (cameras: {', '.join(n for n in names if n) or 'none'})")
        return camera
    if isinstance(camera, dict):
        unknown = set(camera) - {"lookat", "distance", "azimuth", "elevation"}
        if unknown:
            raise RenderError(f"free camera keys are lookat, distance, azimuth, elevation; got {sorted(unknown)}")
        cam = mj.MjvCamera()
        mj.mjv_defaultFreeCamera(m, cam)
        if "lookat" in camera:
            cam.lookat[:] = np.asarray(camera["lookat"], dtype=float).reshape(3)
        for k in ("distance", "azimuth", "elevation"):
            if k in camera:
                setattr(cam, k, float(camera[k]))
        return cam
    raise RenderError(f"camera must be None, a name, an id or a free-camera dict, got {camera!r}")


def _check(m, width: int, height: int, qpos_adr, keyframe, q=None, mp=None, mq=None) -> None:
    """Configuration and state shapes against the model (before any GL is touched)."""
    import mujoco

    if int(width) < 1 or int(height) < 1:
        raise RenderError(f"width and height must be >= 1 pixel, got {width} x {height}")
    if int(width) > m.vis.global_.offwidth or int(height) > m.vis.global_.offheight:
        raise RenderError(f"{width} x {height} exceeds the model's offscreen buffer "
                          f"{m.vis.global_.offwidth} x {m.vis.global_.offheight} (<visual><global offwidth/offheight>)")
    if keyframe is not None and mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_KEY, keyframe) < 0:
        raise RenderError(f"no keyframe named {keyframe!r}")
    adr = None if qpos_adr is None else np.asarray(qpos_adr, dtype=int).reshape(-1)
    if adr is not None and (adr.min(initial=0) < 0 or adr.max(initial=0) >= m.nq):
        raise RenderError(f"qpos_adr must lie in [0, {m.nq}), got {adr.tolist()}")
    want = m.nq if adr is None else adr.size
    if q is not None and q.shape[1] != want:
        raise RenderError(f"qpos has {q.shape[1]} values, expected {want}"
                          + (" (the model's nq; pass qpos_adr for a part of qpos)" if adr is None else " (len(qpos_adr))"))
    for name, a, k in (("mocap_pos", mp, 3), ("mocap_quat", mq, 4)):
        if a is not None and a.shape[1] != k * m.nmocap:
            raise RenderError(f"{name} has {a.shape[1]} values per row, expected {k} x {m.nmocap} mocap bodies")


class FrameRenderer:
    """Renders one model at given states, in this process (see the module doc).

    Args:
        model: MJCF path, shipped model name or an ``mujoco.MjModel``.
        width, height: image size in pixels.
        camera: None, a camera name or id, or a free-camera dict (module doc).
        qpos_adr: the qpos addresses of the values passed to :meth:`frame` (None: all of qpos).
        keyframe: the ``<key>`` whose qpos fills the addresses not in ``qpos_adr``.
        shadows: shadows and reflections (module doc).
    """

    def __init__(self, model: Any, width: int = 320, height: int = 240, camera: Any = None,
                 qpos_adr: Sequence[int] | None = None, keyframe: str | None = None, shadows: bool = False):
        gl = os.environ.get("MUJOCO_GL", "").lower().strip()
        if gl not in HEADLESS:
            raise RenderError(f"no headless GL backend in this process (MUJOCO_GL={gl or 'unset'}; "
                              "set MUJOCO_GL=egl or osmesa before mujoco is imported, or use render_states)")
        import mujoco

        self._mj = mujoco
        self.model = _model(model)
        m = self.model
        _check(m, width, height, qpos_adr, keyframe)
        self.data = mujoco.MjData(m)
        if keyframe is not None:
            mujoco.mj_resetDataKeyframe(m, self.data, mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_KEY, keyframe))
        self.qpos_adr = None if qpos_adr is None else np.asarray(qpos_adr, dtype=int)
        self.camera = _camera(m, camera)
        try:
            self._renderer = mujoco.Renderer(m, int(height), int(width))
        except Exception as e:  # noqa: BLE001 - any GL failure: say which backend and why
            raise RenderError(f"MUJOCO_GL={gl}: cannot create a GL context: {type(e).__name__}: {e}") from e
        for flag in (mujoco.mjtRndFlag.mjRND_SHADOW, mujoco.mjtRndFlag.mjRND_REFLECTION):
            self._renderer.scene.flags[flag] = bool(shadows)

    def frame(self, qpos: Any = None, mocap_pos: Any = None, mocap_quat: Any = None) -> np.ndarray:
        """The image (height, width, 3) uint8 of the model at this state."""
        mj, m, d = self._mj, self.model, self.data
        if qpos is not None:
            q = np.asarray(qpos, dtype=float).reshape(-1)
            want = m.nq if self.qpos_adr is None else self.qpos_adr.size
            if q.size != want:
                raise RenderError(f"qpos has {q.size} values, expected {want}")
            if self.qpos_adr is None:
                d.qpos[:] = q
            else:
                d.qpos[self.qpos_adr] = q
        if mocap_pos is not None:
            d.mocap_pos[:] = np.asarray(mocap_pos, dtype=float).reshape(m.nmocap, 3)
        if mocap_quat is not None:
            d.mocap_quat[:] = np.asarray(mocap_quat, dtype=float).reshape(m.nmocap, 4)
        mj.mj_forward(m, d)
        self._renderer.update_scene(d, camera=self.camera)
        return self._renderer.render().copy()

    def close(self) -> None:
        if getattr(self, "_renderer", None) is not None:
            self._renderer.close()
            self._renderer = None

    def __enter__(self) -> "FrameRenderer":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _rows(name: str, a: Any, n: int | None) -> np.ndarray | None:
    if a is None:
        return None
    a = np.asarray(a, dtype=float)
    a = a.reshape(1, -1) if a.ndim == 1 else a
    if a.ndim != 2 or (n is not None and a.shape[0] != n):
        raise RenderError(f"{name} must be {n} rows of values, got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise RenderError(f"{name} contains NaN or infinite values")
    return a


def render_states(model: str | os.PathLike, qpos: Any, *, width: int = 320, height: int = 240,
                  camera: Any = None, qpos_adr: Sequence[int] | None = None,
                  keyframe: str | None = None, mocap_pos: Any = None, mocap_quat: Any = None,
                  backend: str | None = None, timeout: float = 600.0, shadows: bool = False) -> np.ndarray:
    """Renders ``model`` at each row of ``qpos`` in a child process: (n, height, width, 3) uint8.

    ``backend``: "egl" or "osmesa"; None uses ``MUJOCO_GL`` if it names one, else tries
    both (egl first). Raises :class:`RenderError` (reasons of every backend tried).
    """
    q = _rows("qpos", qpos, None)
    n = q.shape[0]
    mp, mq = _rows("mocap_pos", mocap_pos, n), _rows("mocap_quat", mocap_quat, n)
    env_gl = os.environ.get("MUJOCO_GL", "").lower().strip()
    if backend is not None:
        if backend not in HEADLESS:
            raise RenderError(f"backend must be one of {', '.join(HEADLESS)}, got {backend!r}")
        backends = [backend]
    else:
        backends = [env_gl] if env_gl in HEADLESS else list(HEADLESS)
    mdl = _model(model)  # loading a model needs no GL
    _check(mdl, width, height, qpos_adr, keyframe, q, mp, mq)
    _camera(mdl, camera)
    cfg = {"model": str(model), "width": int(width), "height": int(height), "camera": camera,
           "qpos_adr": None if qpos_adr is None else [int(i) for i in qpos_adr], "keyframe": keyframe,
           "shadows": bool(shadows)}
    errors = []
    with tempfile.TemporaryDirectory(prefix="mimic_render_") as tmp:
        job, out = pathlib.Path(tmp) / "job.npz", pathlib.Path(tmp) / "out.npz"
        arrays = {"qpos": q, "config": np.array(json.dumps(cfg))}
        if mp is not None:
            arrays["mocap_pos"] = mp
        if mq is not None:
            arrays["mocap_quat"] = mq
        np.savez(job, **arrays)
        for gl in backends:
            env = dict(os.environ, MUJOCO_GL=gl)
            if gl == "osmesa":
                env.setdefault("PYOPENGL_PLATFORM", "osmesa")
            elif gl == "egl":
                env.setdefault("PYOPENGL_PLATFORM", "egl")
            try:
                r = subprocess.run([sys.executable, "-m", "mimic_sims.render", str(job), str(out)], env=env,
                                   capture_output=True, text=True, timeout=timeout)
            except subprocess.TimeoutExpired:
                errors.append(f"MUJOCO_GL={gl}: timed out after {timeout:g} s")
                continue
            if r.returncode == 0 and out.is_file():
                with np.load(out) as f:
                    return f["frames"]
            tail = (r.stderr or r.stdout).strip().splitlines()
            why = tail[-1] if tail else f"exit status {r.returncode}"
            if r.returncode < 0:
                why = f"killed by signal {-r.returncode} ({why})"
            errors.append(f"MUJOCO_GL={gl}: {why}")
    raise RenderError("offscreen rendering failed: " + "; ".join(errors))


def encoder_problem() -> str | None:
    """None when MP4s can be written, else why not."""
    try:
        import imageio.v2  # noqa: F401
        import imageio_ffmpeg

        imageio_ffmpeg.get_ffmpeg_exe()
    except Exception as e:  # noqa: BLE001 - ImportError, RuntimeError (no ffmpeg binary)
        return f"no MP4 encoder (imageio + imageio-ffmpeg): {type(e).__name__}: {e}"
    return None


def write_mp4(frames: Any, path: str | os.PathLike, fps: float = 20.0) -> pathlib.Path | None:
    """Writes frames (n, h, w, 3) uint8 as an H.264 MP4; None when no encoder is found
    (:func:`encoder_problem` says why). Odd sizes are padded by one black pixel."""
    if encoder_problem() is not None:
        return None
    import imageio.v2 as imageio

    frames = np.asarray(frames, dtype=np.uint8)
    if frames.ndim != 4 or frames.shape[-1] != 3 or frames.shape[0] == 0:
        raise RenderError(f"frames must be (n, h, w, 3) with n >= 1, got {frames.shape}")
    h, w = frames.shape[1:3]
    if h % 2 or w % 2:
        frames = np.pad(frames, ((0, 0), (0, h % 2), (0, w % 2), (0, 0)))
    path = pathlib.Path(path)
    with imageio.get_writer(str(path), fps=float(fps), codec="libx264", macro_block_size=1,
                            ffmpeg_log_level="error", pixelformat="yuv420p") as wr:
        for f in frames:
            wr.append_data(f)
    return path


def _main(argv: list[str]) -> int:
    if len(argv) != 2:
        print("usage: python -m mimic_sims.render JOB.npz OUT.npz", file=sys.stderr)
        return 2
    with np.load(argv[0]) as f:
        cfg = json.loads(str(f["config"]))
        q = f["qpos"]
        mp = f["mocap_pos"] if "mocap_pos" in f else None
        mq = f["mocap_quat"] if "mocap_quat" in f else None
    try:
        with FrameRenderer(cfg["model"], cfg["width"], cfg["height"], cfg["camera"], cfg["qpos_adr"], cfg["keyframe"],
                           cfg["shadows"]) as r:
            frames = np.stack([r.frame(q[i], None if mp is None else mp[i], None if mq is None else mq[i])
                               for i in range(q.shape[0])])
    except Exception as e:  # noqa: BLE001 - the parent reports the last line
        print(f"{type(e).__name__}: {e}", file=sys.stderr)
        return 1
    np.savez(argv[1], frames=frames)
    return 0


if __name__ == "__main__":
    sys.exit(_main(sys.argv[1:]))
