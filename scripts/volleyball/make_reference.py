"""Precomputes the reference hitting motion of the volleyball scenario (thesis Sec. 2.10.1).

The thesis computes a minimum-torque reference offline with DirCol; we use the smooth
alternative the issue allows: a minimum-jerk (quintic) motion in the task space of the planar
arm, (x, y, psi) of the plate site `p3_ee` (psi = q1 + q2 + q3, the plate normal), from rest
to a typical hit state and back:

    rest (v = a = 0)  --350 ms-->  hit (p_h, v_h, a = 0)  --450 ms-->  rest (v = a = 0)

(the thesis: ~350 ms to the hit, ~450 ms back). Each piece is the quintic with the given
position, velocity and acceleration at both ends (the minimiser of the integrated squared jerk).
The rest pose is the forward kinematics (MuJoCo) of the arm's rest configuration `Q_REST`,
which the system file also gives the table unit. Writes scenarios/data/volleyball_reference.csv
(t, x, y, psi at 1 kHz) and prints the joint-space check: IK within the joint limits and the
peak joint torques from MuJoCo inverse dynamics.

    .venv/bin/python scripts/volleyball/make_reference.py
"""
from __future__ import annotations

import math
import pathlib

import mujoco
import numpy as np

REPO = pathlib.Path(__file__).resolve().parents[2]
OUT = REPO / "scenarios" / "data" / "volleyball_reference.csv"
Q_REST = np.array([-0.1356, 1.828, 1.449])
#: the typical hit: puck centre at 95 deg on the 0.5 m circle, plate facing 195 deg, 1.2 m/s
HIT_POS = np.array([0.5 * math.cos(math.radians(95.0)), 0.5 * math.sin(math.radians(95.0))])
HIT_PSI = math.radians(195.0)
HIT_SPEED = 1.2
PUCK_R = 0.032
T_REACH, T_RETURN, DT = 0.35, 0.45, 0.001
A1, A2, A3 = 0.35, 0.30, 0.11


def quintic(p0, v0, p1, v1, T, t):
    """Minimum-jerk piece with zero end accelerations: p(t), t in [0, T]."""
    s = t / T
    h00 = 1 - 10 * s**3 + 15 * s**4 - 6 * s**5
    h10 = (s - 6 * s**3 + 8 * s**4 - 3 * s**5) * T
    h01 = 10 * s**3 - 15 * s**4 + 6 * s**5
    h11 = (-4 * s**3 + 7 * s**4 - 3 * s**5) * T
    return np.outer(h00, p0) + np.outer(h10, v0) + np.outer(h01, p1) + np.outer(h11, v1)


def ik(p):
    """Elbow-up (q2 > 0) inverse kinematics of the plate site pose (x, y, psi)."""
    x, y, psi = p
    wx, wy = x - A3 * math.cos(psi), y - A3 * math.sin(psi)
    c2 = (wx * wx + wy * wy - A1 * A1 - A2 * A2) / (2 * A1 * A2)
    q2 = math.acos(max(-1.0, min(1.0, c2)))
    q1 = math.atan2(wy, wx) - math.atan2(A2 * math.sin(q2), A1 + A2 * math.cos(q2))
    return np.array([q1, q2, psi - q1 - q2]), abs(c2) <= 1.0


def main() -> None:
    m = mujoco.MjModel.from_xml_path(str(REPO / "py-sims" / "models" / "scene_airhockey.xml"))
    d = mujoco.MjData(m)
    d.qpos[:3] = Q_REST
    mujoco.mj_forward(m, d)
    site = m.site("p3_ee").id
    rest = np.array([*d.site_xpos[site][:2], Q_REST.sum()])
    normal = np.array([math.cos(HIT_PSI), math.sin(HIT_PSI)])
    hit = np.array([*(HIT_POS - PUCK_R * normal), HIT_PSI])  # the plate face touches the puck
    v_hit = np.array([*(HIT_SPEED * normal), 0.0])
    zero = np.zeros(3)
    t1 = np.arange(0, round(T_REACH / DT)) * DT
    t2 = np.arange(0, round(T_RETURN / DT) + 1) * DT
    P = np.vstack([quintic(rest, zero, hit, v_hit, T_REACH, t1), quintic(hit, v_hit, rest, zero, T_RETURN, t2)])
    t = np.arange(len(P)) * DT
    Q = np.array([ik(p)[0] for p in P])
    ok = all(ik(p)[1] for p in P)
    lo, hi = m.jnt_range[:3, 0], m.jnt_range[:3, 1]
    inside = bool(np.all(Q >= lo) and np.all(Q <= hi))
    # joint torques by inverse dynamics (puck and gravity included: the arm moves in the table plane)
    qd, qdd = np.gradient(Q, DT, axis=0), np.gradient(np.gradient(Q, DT, axis=0), DT, axis=0)
    tau = []
    for k in range(len(Q)):
        d.qpos[:3], d.qvel[:3], d.qacc[:3] = Q[k], qd[k], qdd[k]
        d.qvel[3:], d.qacc[3:] = 0, 0
        mujoco.mj_inverse(m, d)
        tau.append(d.qfrc_inverse[:3].copy())
    tau = np.array(tau)
    OUT.parent.mkdir(parents=True, exist_ok=True)
    with OUT.open("w") as f:
        f.write("t,x,y,psi\n")
        for tk, p in zip(t, P):
            f.write(f"{tk:.3f},{p[0]:.9f},{p[1]:.9f},{p[2]:.9f}\n")
    print(f"wrote {OUT.relative_to(REPO)}: {len(P)} samples, rest {np.round(rest, 4)}, hit {np.round(hit, 4)}")
    print(f"IK reachable: {ok}, within joint limits: {inside}; peak |qd| {np.round(np.abs(qd).max(0), 2)} rad/s, "
          f"peak |tau| {np.round(np.abs(tau).max(0), 2)} N m")


if __name__ == "__main__":
    main()
