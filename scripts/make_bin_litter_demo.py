#!/usr/bin/env python3
"""Makes the keyframed "human" demonstration of the bin-the-litter task (thesis Sec. 2.10.2).

The thesis records both hands of a person with motion capture at 200 Hz (7.5 s). We have no
capture, so the demonstration is scripted: keyframes of both hands joined by minimum-jerk
segments (with via points that lift the hands over the table edge), a 2 Hz shake while the bag
is emptied, and a small "human" sway. It is expressed in the demonstrator's frame, i.e. scaled
by 1.15 about the shoulders' midpoint and shifted (a taller person standing a little further
back), so that the multiresolution LTE fit of the `bin_litter_planner` unit has to map it onto
the robot's figure and the scene: it pins the grasp/release instants to the scene's grips.

Writes ``scenarios/data/bin_litter_demo.csv``: ``t, lx, ly, lz, rx, ry, rz, phase`` with
phase 0 = hands free, 1 = left hand carries the bin, 2 = both hands hold the bag.

    .venv/bin/python scripts/make_bin_litter_demo.py
"""
from __future__ import annotations

import pathlib

import numpy as np

RATE = 200.0
DURATION = 7.5
# robot-frame keypoints of the hand sites (metres); the scene's numbers live in the system file
L0 = (0.087, 0.226, 0.692)
R0 = (0.087, -0.226, 0.692)
HANDLE_STAND = (0.24, 0.40, 0.80)
HANDLE_TABLE = (0.42, 0.00, 1.00)
BAG_L, BAG_R = (0.37, -0.09, 0.80), (0.37, -0.29, 0.80)
DUMP_L, DUMP_R = (0.45, 0.10, 1.06), (0.45, -0.10, 1.06)
# the demonstrator: 1.15 x the robot's size about the shoulders' midpoint, 4 cm further back
SCALE, CENTRE, SHIFT = 1.15, np.array([0.0, 0.0, 1.253]), np.array([-0.04, 0.0, 0.0])

# (time, point) keyframes per hand; a point None repeats the previous one (hold)
LEFT = [
    (0.0, L0), (0.4, L0),
    (0.95, (0.20, 0.40, 0.92)),            # via: above the handle
    (1.5, HANDLE_STAND), (1.8, HANDLE_STAND),  # grasp at 1.6
    (2.5, (0.34, 0.22, 1.06)),             # via: carry over the table
    (3.2, HANDLE_TABLE), (3.4, HANDLE_TABLE),  # release at 3.3
    (4.0, (0.34, -0.05, 0.92)),            # via: out of the bin, towards the bag
    (4.6, BAG_L), (4.9, BAG_L),            # grasp at 4.75
    (5.45, (0.40, 0.0, 1.02)),             # via: lift the bag
    (6.0, DUMP_L), (6.8, DUMP_L),          # shake 6.0-6.7, release at 6.8
    (7.15, (0.22, 0.22, 1.00)),            # via: back off well above the table edge
    (7.5, L0),
]
RIGHT = [
    (0.0, R0), (3.4, R0),
    (4.0, (0.30, -0.30, 0.90)),
    (4.6, BAG_R), (4.9, BAG_R),
    (5.45, (0.40, -0.20, 1.02)),
    (6.0, DUMP_R), (6.8, DUMP_R),
    (7.15, (0.26, -0.08, 0.98)),           # via: back off left of the bag stand, above the table edge
    (7.5, R0),
]
PHASES = [(0.0, 0), (1.6, 1), (3.3, 0), (4.75, 2), (6.8, 0)]


def min_jerk(s: np.ndarray) -> np.ndarray:
    return 10 * s**3 - 15 * s**4 + 6 * s**5


def through(keys, t: np.ndarray) -> np.ndarray:
    """Minimum-jerk segments between keyframes; via keyframes (not held) get a velocity-
    continuous blend by smoothing the polyline parameterisation (cubic Hermite with
    Catmull-Rom tangents, zero tangents at held keyframes)."""
    times = np.array([k[0] for k in keys])
    pts = np.array([k[1] for k in keys], dtype=float)
    n = len(keys)
    tang = np.zeros_like(pts)
    for i in range(1, n - 1):
        held = np.allclose(pts[i], pts[i - 1]) or np.allclose(pts[i], pts[i + 1])
        if not held:
            tang[i] = (pts[i + 1] - pts[i - 1]) / (times[i + 1] - times[i - 1])
    out = np.empty((len(t), 3))
    for j, tj in enumerate(t):
        i = min(max(np.searchsorted(times, tj, side="right") - 1, 0), n - 2)
        h = times[i + 1] - times[i]
        s = np.clip((tj - times[i]) / h, 0.0, 1.0)
        if not np.any(tang[i]) and not np.any(tang[i + 1]):
            out[j] = pts[i] + (pts[i + 1] - pts[i]) * min_jerk(s)
            continue
        h00, h10 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s
        h01, h11 = -2 * s**3 + 3 * s**2, s**3 - s**2
        out[j] = h00 * pts[i] + h10 * h * tang[i] + h01 * pts[i + 1] + h11 * h * tang[i + 1]
    return out


def main() -> None:
    t = np.round(np.arange(0.0, DURATION + 0.5 / RATE, 1.0 / RATE), 6)
    left, right = through(LEFT, t), through(RIGHT, t)
    # emptying the bag: 2 Hz vertical shake of both hands together, 1.5 cm
    shake = np.where((t > 6.0) & (t < 6.7), 0.015 * np.sin(2 * np.pi * 2.0 * (t - 6.0)) ** 1, 0.0)
    shake *= np.sin(np.pi * np.clip((t - 6.0) / 0.7, 0, 1))
    left[:, 2] += shake
    right[:, 2] += shake
    # human sway: a slow lateral drift of the whole upper body (5 mm)
    sway = 0.005 * np.sin(2 * np.pi * 0.3 * t)
    left[:, 1] += sway
    right[:, 1] += sway
    # into the demonstrator's frame
    left = CENTRE + SCALE * (left - CENTRE) + SHIFT
    right = CENTRE + SCALE * (right - CENTRE) + SHIFT
    phase = np.zeros(len(t), dtype=int)
    for t0, ph in PHASES:
        phase[t >= t0 - 1e-9] = ph
    out = pathlib.Path(__file__).resolve().parents[1] / "scenarios" / "data" / "bin_litter_demo.csv"
    with out.open("w") as f:
        f.write("# bin-the-litter demonstration (scripts/make_bin_litter_demo.py): 200 Hz, demonstrator frame\n")
        f.write("t,lx,ly,lz,rx,ry,rz,phase\n")
        for k in range(len(t)):
            f.write(f"{t[k]:.3f},{left[k,0]:.6f},{left[k,1]:.6f},{left[k,2]:.6f},"
                    f"{right[k,0]:.6f},{right[k,1]:.6f},{right[k,2]:.6f},{phase[k]}\n")
    print(f"wrote {out} ({len(t)} samples at {RATE:g} Hz)")


if __name__ == "__main__":
    main()
