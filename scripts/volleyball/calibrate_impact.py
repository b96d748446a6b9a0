"""Measures the plate-puck hit of scene_airhockey.xml in MuJoCo as the two numbers of the
impact model (thesis App. A, (A.2); experiments/volleyball/src/impact.rs):

    restitution eps:  v'_n - w_n = -eps (v_n - w_n)          (normal, relative to the plate)
    stick kappa:      v'_t - w_t = (1 - kappa) (v_t - w_t)   (tangential)

For a grid of plate speeds w (along the normal) and incoming puck velocities v, the arm is put
at a typical hit configuration and driven at constant joint velocity (the arm outweighs the
20 g puck by ~300x, so the hit barely slows it); the puck starts 1 cm in front of the plate and
its velocity is read 25 ms after the first contact. eps and kappa are the least-squares fits
of the two relations. Prints the fit and the residual spread:

    .venv/bin/python scripts/volleyball/calibrate_impact.py
"""
from __future__ import annotations

import pathlib

import mujoco
import numpy as np

REPO = pathlib.Path(__file__).resolve().parents[2]
Q_HIT = np.array([0.829, 1.192, 1.379])  # plate at (-0.01, 0.51) facing 195 deg


def hit(m, d, w_n: float, u_n: float, u_t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    mujoco.mj_resetData(m, d)
    site = m.site("p3_ee").id
    d.qpos[:3] = Q_HIT
    mujoco.mj_forward(m, d)
    p = d.site_xpos[site][:2].copy()
    n = d.site_xmat[site].reshape(3, 3)[:2, 0].copy()
    t = np.array([-n[1], n[0]])
    jac = np.zeros((3, m.nv))
    mujoco.mj_jacSite(m, d, jac, None, site)
    J = np.vstack([jac[:2, :3], np.ones(3)])
    w = w_n * n
    qd = np.linalg.solve(J, np.r_[w, 0.0])
    u = u_n * n + u_t * t
    start = p + n * (0.032 + 0.01) - u * 0.0
    pq = m.jnt_qposadr[m.joint("puck_free").id]
    pv = m.jnt_dofadr[m.joint("puck_free").id]
    d.qpos[pq:pq + 7] = [start[0], start[1], 0.006, 1, 0, 0, 0]
    d.qvel[pv:pv + 6] = [u[0], u[1], 0, 0, 0, 0]
    plate, puck = m.geom("p3_plate").id, m.geom("puck_geom").id
    first = None
    for k in range(200):
        d.qvel[:3] = qd
        d.ctrl[:3] = d.qpos[:3]
        mujoco.mj_step(m, d)
        touching = any({c.geom1, c.geom2} == {plate, puck} for c in d.contact[:d.ncon])
        if touching and first is None:
            first = k
        if first is not None and k - first >= 25:
            break
    v = d.qvel[pv:pv + 2].copy()
    return v, u, w, n


def main() -> None:
    m = mujoco.MjModel.from_xml_path(str(REPO / "py-sims" / "models" / "scene_airhockey.xml"))
    d = mujoco.MjData(m)
    rows = []
    for w_n in (0.8, 1.2, 1.6):
        for u_n in (-1.2, -0.6, -0.2):
            for u_t in (-0.6, -0.3, 0.3, 0.6):
                v, u, w, n = hit(m, d, w_n, u_n, u_t)
                t = np.array([-n[1], n[0]])
                rows.append(((u - w) @ n, (v - w) @ n, (u - w) @ t, (v - w) @ t))
    a = np.array(rows)
    eps = -float(a[:, 0] @ a[:, 1] / (a[:, 0] @ a[:, 0]))
    keep = float(a[:, 2] @ a[:, 3] / (a[:, 2] @ a[:, 2]))
    res_n = a[:, 1] + eps * a[:, 0]
    res_t = a[:, 3] - keep * a[:, 2]
    print(f"{len(a)} hits: restitution eps = {eps:.3f} (residual sd {res_n.std():.3f} m/s), "
          f"stick kappa = {1 - keep:.3f} (residual sd {res_t.std():.3f} m/s)")


if __name__ == "__main__":
    main()
