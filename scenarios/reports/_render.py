"""Rendered frames of a MuJoCo run in a scenario report (issue 20): a contact sheet and an MP4.

A report re-renders the model at the states the run recorded (see `mimic_sims.render` for
why: the co-simulation loop stays free of rendering). Record the state with the MuJoCo
unit's ``qpos = true`` (outputs ``qpos``, and ``mocap_pos`` / ``mocap_quat`` if the model has
mocap bodies) in a coarse recorder of its own::

    [[units]]
    name = "robot"
    ...
    parameters = { model = "../py-sims/models/hrp4.xml", qpos = true, ... }

    [[recorders]]
    file = "frames.csv"
    variables = ["robot.qpos"]
    every = 5                      # 50 ms at a 10 ms step

and in the report script::

    from _render import Strip, qpos_columns, render_sheet

    rec = load_csv(args.out / "frames.csv")
    render_sheet(rep, Strip(args.system.parent / "../py-sims/models/hrp4.xml", rec["time"],
                            qpos_columns(rec, "robot.qpos"), label="mesh"),
                 count=8, camera={"lookat": [0, 0, 0.8], "distance": 2.5, "azimuth": 150,
                                  "elevation": -15},
                 video="robot.mp4")

`render_sheet` picks ``count`` times spread over [start, stop] (or one every ``every``
seconds), renders each strip (one model and its recorded states; several strips: one row
each, e.g. three arms side by side) at the recorded samples nearest to them, tiles the frames
into one PNG with the time on every tile (``DIR/name``, linked from report.md with its
caption) and, if ``video`` is given and an encoder is found (imageio-ffmpeg), writes
``DIR/video`` at ``video_fps`` in real time (strips side by side, at most
``max_video_frames`` frames; ``shadows`` as in `mimic_sims.render`). A kinematic model without a MuJoCo unit works the same way:
pass its recorded joint angles with ``qpos_adr`` (the singularity report does).

It never loses the report: when rendering is impossible (no EGL or OSMesa, no GL context, a
crashing driver; `mimic_sims.render.RenderError`), the report gets a "Rendered frames"
section saying it was skipped and why, a line goes to stderr, and the call returns None.
Programming errors (a strip's times and states of different lengths) still raise.
"""

from __future__ import annotations

import os
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Sequence

import numpy as np


@dataclass
class Strip:
    """One model and its recorded states: a row of a contact sheet.

    ``times`` (n,) s and ``qpos`` (n, k): full qpos rows, or the coordinates at ``qpos_adr``
    (the rest from ``keyframe`` or qpos0). ``mocap_pos`` (n, 3 nmocap) / ``mocap_quat``
    (n, 4 nmocap): all mocap bodies. ``camera`` overrides the sheet's camera for this strip.
    """

    model: str | os.PathLike
    times: Any
    qpos: Any
    label: str = ""
    qpos_adr: Sequence[int] | None = None
    keyframe: str | None = None
    mocap_pos: Any = None
    mocap_quat: Any = None
    camera: Any = None

    def checked(self) -> "Strip":
        t = np.asarray(self.times, dtype=float).reshape(-1)
        q = np.asarray(self.qpos, dtype=float)
        q = q.reshape(-1, 1) if q.ndim == 1 else q
        if q.shape[0] != t.size or t.size == 0:
            raise ValueError(f"strip {self.label or self.model}: {t.size} times but {q.shape[0]} qpos rows")
        for name in ("mocap_pos", "mocap_quat"):
            a = getattr(self, name)
            if a is not None and np.asarray(a).shape[0] != t.size:
                raise ValueError(f"strip {self.label or self.model}: {name} has {np.asarray(a).shape[0]} rows, expected {t.size}")
        return Strip(self.model, t, q, self.label, self.qpos_adr, self.keyframe, self.mocap_pos, self.mocap_quat, self.camera)

    def rows(self, idx: np.ndarray) -> dict[str, Any]:
        take = lambda a: None if a is None else np.asarray(a, dtype=float)[idx]  # noqa: E731
        return {"qpos": self.qpos[idx], "mocap_pos": take(self.mocap_pos), "mocap_quat": take(self.mocap_quat)}


def qpos_columns(rec: dict[str, np.ndarray], name: str) -> np.ndarray:
    """The array variable ``name`` (e.g. "robot.qpos") of a `load_csv` recording as (n, k)."""
    cols = []
    while f"{name}[{len(cols)}]" in rec:
        cols.append(rec[f"{name}[{len(cols)}]"])
    if not cols:
        if name in rec:
            return rec[name].reshape(-1, 1)
        raise KeyError(f"{name!r} is not in the recording (record it: the MuJoCo unit's qpos = true)")
    return np.column_stack(cols)


def pick_times(times: Any, count: int = 8, every: float | None = None, start: float | None = None,
               stop: float | None = None) -> np.ndarray:
    """Times for the frames: ``count`` spread evenly over [start, stop] (the recording's span by
    default), or one every ``every`` seconds from ``start``."""
    t = np.asarray(times, dtype=float)
    lo = float(t[0]) if start is None else float(start)
    hi = float(t[-1]) if stop is None else float(stop)
    if every is not None:
        if every <= 0:
            raise ValueError(f"every must be > 0 s, got {every!r}")
        return np.arange(lo, hi + 1e-9, float(every))
    if count < 1:
        raise ValueError(f"count must be >= 1, got {count!r}")
    return np.linspace(lo, hi, int(count)) if count > 1 else np.array([lo])


def _nearest(times: np.ndarray, want: np.ndarray) -> np.ndarray:
    i = np.clip(np.searchsorted(times, want), 1, max(times.size - 1, 1))
    left = np.clip(i - 1, 0, times.size - 1)
    right = np.clip(i, 0, times.size - 1)
    return np.where(np.abs(times[left] - want) <= np.abs(times[right] - want), left, right)


def _font(size: int):
    from PIL import ImageFont

    try:
        return ImageFont.load_default(size=size)
    except TypeError:  # Pillow < 10.1
        return ImageFont.load_default()


def _label(img, text: str, where: str = "top-left"):
    from PIL import ImageDraw

    draw = ImageDraw.Draw(img)
    font = _font(max(10, img.height // 16))
    x0, y0, x1, y1 = draw.textbbox((0, 0), text, font=font)
    x = 4 if where.endswith("left") else img.width - (x1 - x0) - 8
    y = 3 if where.startswith("top") else img.height - (y1 - y0) - 8
    draw.rectangle((x - 2, y - 1, x + (x1 - x0) + 4, y + (y1 - y0) + 5), fill=(0, 0, 0))
    draw.text((x - x0 + 1, y - y0 + 2), text, fill=(255, 255, 255), font=font)
    return img


def contact_sheet(tiles: Sequence[Sequence[np.ndarray]], times: Sequence[Sequence[float]],
                  labels: Sequence[str] | None = None, columns: int | None = None, gap: int = 4):
    """Tiles frames into one PIL image: ``tiles[r][c]`` (h, w, 3) uint8, each labelled with its
    ``times[r][c]`` ("t = 1.25 s") and, on a row's first tile, ``labels[r]``. One row per
    entry of ``tiles``, or, with ``columns``, a single entry wrapped into rows of that many."""
    from PIL import Image

    rows = [list(r) for r in tiles]
    rtimes = [list(t) for t in times]
    rlabels = list(labels) if labels is not None else [""] * len(rows)
    if len(rows) == 1 and columns:
        flat, ft = rows[0], rtimes[0]
        rows = [flat[i:i + columns] for i in range(0, len(flat), columns)]
        rtimes = [ft[i:i + columns] for i in range(0, len(ft), columns)]
        rlabels = [rlabels[0]] + [""] * (len(rows) - 1)
    if not rows or not rows[0]:
        raise ValueError("a contact sheet needs at least one frame")
    h, w = rows[0][0].shape[:2]
    ncol = max(len(r) for r in rows)
    sheet = Image.new("RGB", (ncol * w + (ncol + 1) * gap, len(rows) * h + (len(rows) + 1) * gap), (255, 255, 255))
    for r, (row, ts) in enumerate(zip(rows, rtimes)):
        for c, (frame, t) in enumerate(zip(row, ts)):
            tile = _label(Image.fromarray(np.asarray(frame, dtype=np.uint8)), f"t = {t:.2f} s")
            if c == 0 and rlabels[r]:
                _label(tile, rlabels[r], "bottom-left")
            sheet.paste(tile, (gap + c * (w + gap), gap + r * (h + gap)))
    return sheet


def render_sheet(rep, strips: Strip | Sequence[Strip], *, name: str = "frames.png", caption: str | None = None,
                 count: int = 8, every: float | None = None, start: float | None = None,
                 stop: float | None = None, columns: int | None = None, width: int = 320, height: int = 240,
                 camera: Any = None, video: str | None = None, video_fps: float = 20.0,
                 video_start: float | None = None, video_stop: float | None = None,
                 max_video_frames: int = 600, shadows: bool = False) -> Path | None:
    """Renders ``strips`` and links the contact sheet ``DIR/name`` from the report (module
    doc); returns its path, or None when rendering was skipped (the report says why)."""
    from mimic_sims.render import RenderError, encoder_problem, render_states, write_mp4

    strips = [s.checked() for s in ([strips] if isinstance(strips, Strip) else list(strips))]
    if not strips:
        raise ValueError("render_sheet needs at least one strip")
    want = pick_times(strips[0].times, count, every, start, stop)
    caption = caption or f"Rendered frames (MuJoCo, offscreen) at {want.size} times"
    out = Path(rep.out)

    def render(s: Strip, idx: np.ndarray) -> np.ndarray:
        return render_states(s.model, width=width, height=height, camera=s.camera if s.camera is not None else camera,
                             qpos_adr=s.qpos_adr, keyframe=s.keyframe, shadows=shadows, **s.rows(idx))

    try:
        tiles, times = [], []
        for s in strips:
            idx = _nearest(s.times, want)
            tiles.append(list(render(s, idx)))
            times.append(s.times[idx].tolist())
    except RenderError as e:
        msg = f"Rendering skipped ({name}): {e}"
        print(msg, file=sys.stderr)
        rep.section("Rendered frames", msg)
        return None
    sheet = contact_sheet(tiles, times, [s.label for s in strips], columns=(columns or 4) if len(strips) == 1 else None)
    path = out / name
    sheet.save(path)
    rep.image(name, caption)
    if video:
        why = encoder_problem()
        if why is not None:
            rep.section("Video", f"No MP4 written ({video}): {why}.")
            return path
        lo = float(strips[0].times[0]) if video_start is None else float(video_start)
        hi = float(strips[0].times[-1]) if video_stop is None else float(video_stop)
        n = int(max(1, min(max_video_frames, round((hi - lo) * video_fps) + 1)))
        vt = np.linspace(lo, hi, n)
        try:
            parts = [render(s, _nearest(s.times, vt)) for s in strips]
        except RenderError as e:
            rep.section("Video", f"No MP4 written ({video}): {e}")
            return path
        frames = np.concatenate(parts, axis=2) if len(parts) > 1 else parts[0]
        from PIL import Image

        labelled = np.stack([np.asarray(_label(Image.fromarray(f), f"t = {t:.2f} s")) for f, t in zip(frames, vt)])
        fps = (n - 1) / (hi - lo) if n > 1 and hi > lo else video_fps
        write_mp4(labelled, out / video, fps=fps)
        rep.section("Video", f"[{video}]({video}): {n} frames, {lo:.2f}-{hi:.2f} s in real time ({fps:.3g} fps)"
                    + (f", strips left to right: {', '.join(s.label for s in strips)}" if len(strips) > 1 else "") + ".")
    return path
