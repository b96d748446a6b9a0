"""Writes scenarios/data/cup_demo.csv: the right hand's demonstration of lift_the_cup
(thesis Sec. 2.10.3, Fig. 2.27), a cubic Bezier in the HRP-4's world frame (metres): from the
cup's grip under the table top (z in [0.95, 0.99], front edge x = 0.26) back out past the front
edge (to x = 0.13 m, so that the hand, which reaches 7 cm ahead of its site, clears the edge),
up and onto the table, ending 10 cm to the right of its start (the forearm trailing the hand
then clears the books), 80 samples over 4 s (the shape of engine/plan/tests/common's
cup_scene, moved into the standing humanoid's reach: every point lies within 0.57 m of the
right shoulder at (0, -0.17, 1.253)). Demonstrated without the books, so it runs through them.

    .venv/bin/python scenarios/data/cup_make_demo.py
"""

from pathlib import Path

import numpy as np

CONTROL = np.array([
    [0.31, -0.22, 0.86],
    [0.02, -0.22, 0.87],
    [0.10, -0.22, 1.22],
    [0.47, -0.22, 1.05],
])
N, T = 80, 4.0


# the last 15 % of the motion also moves the hand 10 cm to the right (-y), so that the goal lies
# beside the books' line: there the forearm, which trails the hand, clears them
SIDE_SHIFT, SIDE_FROM = -0.14, 0.85


def demo() -> np.ndarray:
    s = np.linspace(0.0, 1.0, N)[:, None]
    w = np.hstack([(1 - s) ** 3, 3 * s * (1 - s) ** 2, 3 * s * s * (1 - s), s ** 3])
    pts = w @ CONTROL
    u = np.clip((s[:, 0] - SIDE_FROM) / (1.0 - SIDE_FROM), 0.0, 1.0)
    pts[:, 1] += SIDE_SHIFT * u * u * (3.0 - 2.0 * u)
    return pts


if __name__ == "__main__":
    pts = demo()
    t = np.linspace(0.0, T, N)
    out = Path(__file__).with_name("cup_demo.csv")
    with out.open("w") as f:
        f.write("t,x,y,z\n")
        for ti, p in zip(t, pts):
            f.write(f"{ti:.6f},{p[0]:.6f},{p[1]:.6f},{p[2]:.6f}\n")
    sh = np.array([0.0, -0.17, 1.253])
    print(f"wrote {out}; max distance from the shoulder {np.linalg.norm(pts - sh, axis=1).max():.3f} m")
