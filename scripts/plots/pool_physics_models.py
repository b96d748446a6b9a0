"""Why ThesisPhysics and pooltool end shots in different places: the friction and cushion
laws side by side. Left: straight rolling distance to rest from a rolling start speed
(thesis piecewise rolling coefficient vs pooltool's constant u_r = 0.01). Right: speed kept
by a cushion contact vs impact angle (thesis delta_v plane at 0.5, 1, 2 m/s; the rebound
angle from e_bc). Writes docs/img/pool/physics_models.png."""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

ROOT = Path(__file__).resolve().parents[2]
OUT = ROOT / "docs/img/pool/physics_models.png"
G = 9.81


def mu_roll(v):
    return np.where(v <= 0.0473, 0.0011 + 0.1350 * v, 0.0075 - 0.0004 * v)


def roll_distance(v0, mu, h=1e-3):
    v, s = v0, 0.0
    while v > 0:
        a = G * mu(v)
        dt = min(h, v / a)
        s += v * dt - 0.5 * a * dt * dt
        v -= a * dt
    return s


def main():
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
    v = np.linspace(0.05, 3.0, 40)
    a.plot(v, [roll_distance(x, mu_roll) for x in v], label="thesis: 0.0075 - 0.0004 v (0.0011 + 0.135 v below 4.7 cm/s)")
    a.plot(v, [roll_distance(x, lambda _: 0.01) for x in v], "--", label="pooltool default: u_r = 0.01")
    a.set_xlabel("rolling speed [m/s]")
    a.set_ylabel("distance to rest [m]")
    a.set_title("Rolling: distance to rest")
    a.grid(alpha=0.3)
    a.legend(fontsize=8)
    d = np.linspace(0, 80, 81)
    r = np.radians(d)
    for s in (0.5, 1.0, 2.0):
        dv = np.clip(0.7366 - 0.1094 * min(s, 2.5) + 0.1698 * r, 0, 1)
        b.plot(d, dv, label=f"thesis delta_v, {s} m/s")
    e = 0.9331 - 0.0278 * 1.0 - 0.1051 * r
    out = np.degrees(np.arctan(np.tan(r) / e))
    b2 = b.twinx()
    b2.plot(d, out - d, "k:", label="rebound - impact angle (e_bc, 1 m/s)")
    b2.set_ylabel("rebound angle - impact angle [deg]")
    b.axhline(0.85, color="gray", ls="--", lw=1)
    b.text(2, 0.86, "pooltool e_c = 0.85 (normal restitution only)", fontsize=8, color="gray")
    b.set_xlabel("impact angle from the cushion normal [deg]")
    b.set_ylabel("speed kept |v'| / |v|")
    b.set_title("Cushion: regression planes (App. C)")
    b.grid(alpha=0.3)
    h1, l1 = b.get_legend_handles_labels()
    h2, l2 = b2.get_legend_handles_labels()
    b.legend(h1 + h2, l1 + l2, fontsize=8, loc="lower right")
    fig.tight_layout()
    fig.savefig(OUT, dpi=110)
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
