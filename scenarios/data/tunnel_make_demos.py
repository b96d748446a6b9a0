"""Writes `tunnel_demos.csv`: five scripted demonstrations of the tunnel/button task of thesis
Sec. 3.9.2 in the scene's original layout (`py-sims/models/scene_button.xml`: tunnel body at
(0.47, 0.20, 0.72), button cap top at (0.62, 0.20, 0.76)).

Each demonstration starts somewhere else in front of the robot, approaches the tunnel mouth
with its own curve, passes the tunnel along its axis, and presses the button from above; each
has its own speed profile (time warp) and duration. Noise: smooth (low-pass filtered) with a
standard deviation of 2.5 cm in free space, tapering to 1.5 mm inside the tunnel and on the
button, as a human demonstrator would be loose in free space and careful in the tunnel.
Rows: `demo, t, x, y, z` (m, s), 100 Hz. Deterministic (seed 3).

    .venv/bin/python scenarios/data/tunnel_make_demos.py
"""
from __future__ import annotations

import pathlib

import numpy as np

TUNNEL_IN = np.array([0.36, 0.20, 0.80])   # 3 cm before the tunnel's mouth (x = 0.39)
TUNNEL_OUT = np.array([0.58, 0.20, 0.80])  # 3 cm after its exit (x = 0.55)
ABOVE = np.array([0.62, 0.20, 0.795])      # over the cap
PRESS = np.array([0.62, 0.20, 0.768])      # hand centre 1.2 cm below first contact (cap top 0.76 + r 0.02)
STARTS = np.array([
    [0.16, -0.08, 0.98],
    [0.24, 0.36, 0.94],
    [0.20, 0.08, 1.04],
    [0.14, 0.30, 0.86],
    [0.25, -0.02, 0.88],
])
HZ = 100.0


def hermite(p0, p1, m0, m1, s):
    s = s[:, None]
    h00, h10, h01, h11 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2, s**3 - s**2
    return h00 * p0 + h10 * m0 + h01 * p1 + h11 * m1


def path(start: np.ndarray, u: np.ndarray) -> np.ndarray:
    """The geometric path at progress u in [0, 1]: approach 0-0.45, tunnel 0.45-0.8, press 0.8-1."""
    out = np.empty((len(u), 3))
    a, b = u < 0.45, (u >= 0.45) & (u < 0.8)
    c = u >= 0.8
    approach_tangent = np.array([0.35, 0.0, 0.0])
    out[a] = hermite(start, TUNNEL_IN, (TUNNEL_IN - start) * 1.0, approach_tangent, u[a] / 0.45)
    s = (u[b] - 0.45) / 0.35
    out[b] = TUNNEL_IN + s[:, None] * (TUNNEL_OUT - TUNNEL_IN)
    s = (u[c] - 0.8) / 0.2
    mid = hermite(TUNNEL_OUT, ABOVE, np.array([0.06, 0, 0]), np.array([0.02, 0, -0.03]), np.minimum(s / 0.6, 1.0))
    down = ABOVE + np.clip((s - 0.6) / 0.4, 0, 1)[:, None] * (PRESS - ABOVE)
    out[c] = np.where((s < 0.6)[:, None], mid, down)
    return out


def smooth_noise(rng, n: int, width: int) -> np.ndarray:
    raw = rng.standard_normal((n + 4 * width, 3))
    kernel = np.exp(-0.5 * (np.arange(-2 * width, 2 * width + 1) / width) ** 2)
    kernel /= np.sqrt((kernel**2).sum())
    return np.stack([np.convolve(raw[:, d], kernel, mode="valid")[:n] for d in range(3)], axis=1)


def main() -> None:
    rng = np.random.default_rng(3)
    rows = []
    for k, start in enumerate(STARTS):
        duration = 3.2 + 0.35 * k
        t = np.arange(0.0, duration + 1e-9, 1.0 / HZ)
        tau = t / duration
        warp = 0.6 + 0.25 * k / 4
        u = tau**warp * (1 - 0.15 * np.sin(np.pi * tau)) + 0.15 * np.sin(np.pi * tau) * tau
        u = np.maximum.accumulate(np.clip(u, 0, 1))
        p = path(start, u)
        # noise amplitude: 2.5 cm in free space, 1.5 mm from the tunnel mouth on; none at the start
        amp = np.where(u < 0.40, 0.025 * np.sin(np.pi * np.clip(u / 0.40, 0, 1)), 0.0015)
        p = p + amp[:, None] * smooth_noise(rng, len(t), 25)
        for ti, pi in zip(t, p):
            rows.append(f"{k},{ti:.3f},{pi[0]:.6f},{pi[1]:.6f},{pi[2]:.6f}")
    out = pathlib.Path(__file__).with_name("tunnel_demos.csv")
    out.write_text("demo,t,x,y,z\n" + "\n".join(rows) + "\n")
    print(f"wrote {out} ({len(rows)} rows, {len(STARTS)} demonstrations)")


if __name__ == "__main__":
    main()
