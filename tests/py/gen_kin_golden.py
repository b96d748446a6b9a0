"""Write golden kinematics data from MuJoCo for the mimic-kin integration test.

For each model, random configurations q are drawn (hinge/slide uniform in their range, or in
[-pi, pi] / [-0.5, 0.5] m when unlimited; ball and free quaternions random and deliberately
not normalized, since MuJoCo and mimic-kin both normalize), and MuJoCo's results are stored:
body positions (xpos, for some models), site positions and rotations (site_xpos, site_xmat), site Jacobians
(mj_jacSite, jacp and jacr, each (3, nv) row-major), the centre of mass of the whole model and
of a robot root body (subtree_com) with their Jacobians (mj_jacSubtreeCom), and distances
between selected geom pairs (mj_geomDistance).

It also writes `models_summary.json`: every file in py-sims/models at qpos0 (sizes, masses,
body and site positions), so the Rust loader is checked on the scene files too.

    python tests/py/gen_kin_golden.py                   # committed files (sizes below)
    python tests/py/gen_kin_golden.py --out DIR --count 1000   # 1000 configs of every model

Numbers are written with 12 significant digits (abs. error < 1e-11 for values below 10).
"""
from __future__ import annotations

import argparse
import copy
import json
import pathlib

import mujoco
import numpy as np

REPO = pathlib.Path(__file__).resolve().parents[2]
DEFAULT_OUT = REPO / "engine" / "kin" / "tests" / "data"

# name -> (model path relative to the repo, committed count, sites with Jacobians,
#          subtree root for the second COM, geom pairs for distances)
MODELS = {
    "planar3": ("py-sims/models/planar3.xml", 1000, ["p3_ee"], "p3_link1",
                [("p3_plate", "p3_base_geom")]),
    "iiwa7": ("py-sims/models/iiwa7.xml", 1000, ["iiwa_tcp"], "iiwa_link3",
              [("iiwa_link7_geom", "iiwa_link1_geom"), ("iiwa_link6_geom", "iiwa_link0_geom")]),
    # The humanoid's rows are big (two (3, 40) Jacobians): 120 are committed, the pytest
    # test_kin_golden.py regenerates 1000 and compares them freshly.
    "hrp4": ("py-sims/models/hrp4.xml", 120, ["l_hand", "r_hand"], "torso",
             [("l_hand_geom", "l_thigh_geom"), ("r_hand_geom", "torso_geom"),
              ("l_hand_geom", "r_hand_geom"), ("l_forearm_geom", "pelvis_geom"),
              ("l_shank_geom", "r_shank_geom"), ("head_geom", "l_upper_arm_geom")]),
    "scene_airhockey": ("py-sims/models/scene_airhockey.xml", 200, ["p3_ee", "puck_center"],
                        "puck", [("p3_plate", "puck_geom")]),
    "mjcf_forms": ("engine/kin/tests/data/mjcf_forms.xml", 150, ["c_tip", "a_tip", "flap_tip"],
                   "a", [("flap_geom", "ghost_geom")]),
}

# Body positions too (the iiwa file would pass 2 MB with them; its sites cover its chain).
WITH_BODY_POS = {"planar3", "hrp4", "scene_airhockey", "mjcf_forms"}


def random_q(m: mujoco.MjModel, rng: np.random.Generator) -> np.ndarray:
    q = m.qpos0.copy()
    for j in range(m.njnt):
        a = m.jnt_qposadr[j]
        t = int(m.jnt_type[j])
        if t == mujoco.mjtJoint.mjJNT_FREE:
            q[a:a + 3] = rng.uniform(-1.0, 1.0, 3)
            q[a + 3:a + 7] = rng.normal(size=4) * rng.uniform(0.5, 2.0)
        elif t == mujoco.mjtJoint.mjJNT_BALL:
            q[a:a + 4] = rng.normal(size=4) * rng.uniform(0.5, 2.0)
        elif m.jnt_limited[j]:
            q[a] = rng.uniform(*m.jnt_range[j])
        elif t == mujoco.mjtJoint.mjJNT_SLIDE:
            q[a] = rng.uniform(-0.5, 0.5)
        else:
            q[a] = rng.uniform(-np.pi, np.pi)
    return q


def r12(x) -> list:
    return [float(f"{v:.12g}") for v in np.asarray(x).ravel()]


def golden(name: str, count: int, seed: int) -> dict:
    path, _, jac_sites, root, pairs = MODELS[name]
    m = mujoco.MjModel.from_xml_path(str(REPO / path))
    # Tighten MuJoCo's iterative convex narrow phase (default tolerance 1e-6) for the
    # distance references; this changes nothing kinematic.
    m.opt.ccd_tolerance = 1e-12
    m.opt.ccd_iterations = 1000
    d = mujoco.MjData(m)
    rng = np.random.default_rng(seed)
    site_names = [m.site(i).name for i in range(m.nsite)]
    body_names = [m.body(i).name for i in range(m.nbody)]
    root_id = m.body(root).id
    jacp = np.zeros((3, m.nv))
    jacr = np.zeros((3, m.nv))
    fromto = np.zeros(6)
    configs = []
    for _ in range(count):
        q = random_q(m, rng)
        d.qpos[:] = q
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        row = {
            "q": r12(q),
            "site_pos": r12(d.site_xpos),
            "site_mat": r12(d.site_xmat),
            "com": r12(d.subtree_com[0]),
            "root_com": r12(d.subtree_com[root_id]),
        }
        for s in jac_sites:
            mujoco.mj_jacSite(m, d, jacp, jacr, m.site(s).id)
            row[f"jacp:{s}"] = r12(jacp)
            row[f"jacr:{s}"] = r12(jacr)
        mujoco.mj_jacSubtreeCom(m, d, jacp, 0)
        row["jac_com"] = r12(jacp)
        mujoco.mj_jacSubtreeCom(m, d, jacp, root_id)
        row["jac_root_com"] = r12(jacp)
        mujoco.mj_fwdPosition(m, d)  # geom frames for the distance queries
        row["dist"] = [
            float(f"{mujoco.mj_geomDistance(m, d, m.geom(a).id, m.geom(b).id, 10.0, fromto):.12g}")
            for a, b in pairs
        ]
        if name in WITH_BODY_POS:
            row["body_pos"] = r12(d.xpos)
        configs.append(row)
    limited = [
        {"name": m.joint(j).name, "lo": float(m.jnt_range[j][0]), "hi": float(m.jnt_range[j][1])}
        for j in range(m.njnt)
        if m.jnt_limited[j] and int(m.jnt_type[j]) in (int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE))
    ]
    return {
        "model": path,
        "mujoco": mujoco.__version__,
        "seed": seed,
        "count": count,
        "nq": int(m.nq),
        "nv": int(m.nv),
        "total_mass": float(m.body_subtreemass[0]),
        "body_names": body_names,
        "site_names": site_names,
        "jac_sites": jac_sites,
        "root": root,
        "geom_pairs": [list(p) for p in pairs],
        "limited_joints": limited,
        "configs": configs,
    }


def models_summary() -> dict:
    """Every MJCF file in py-sims/models at qpos0: sizes, masses, body and site positions."""
    out = {}
    for path in sorted((REPO / "py-sims" / "models").glob("*.xml")):
        m = mujoco.MjModel.from_xml_path(str(path))
        d = mujoco.MjData(m)
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        out[path.name] = {
            "model": str(path.relative_to(REPO)),
            "nq": int(m.nq), "nv": int(m.nv), "nbody": int(m.nbody), "njnt": int(m.njnt),
            "nsite": int(m.nsite), "ngeom": int(m.ngeom),
            "total_mass": float(m.body_subtreemass[0]),
            "body_mass": r12(m.body_mass),
            "qpos0": r12(m.qpos0),
            "body_pos": r12(d.xpos),
            "site_pos": r12(d.site_xpos),
            "com": r12(d.subtree_com[0]),
            "geom_names": [m.geom(i).name for i in range(m.ngeom)],
            "collision_pairs": collision_pairs(m),
        }
    return out


def collision_pairs(m: mujoco.MjModel) -> list[list[int]]:
    """The geom pairs MuJoCo's collision filter lets through, observed rather than re-derived:
    with a 100 m margin on every geom, each such pair yields contacts at qpos0. The mid-phase
    is switched off: its bounding boxes ignore margins and would prune far pairs between
    multi-geom bodies (the world and everything welded to it). Every non-plane geom is turned
    into a small sphere, since some narrow-phase functions (box-box) honour only small margins;
    the filter itself does not look at shapes. Explicit `<pair>`s get the same margin."""
    m = copy.deepcopy(m)
    m.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_MIDPHASE
    plane = m.geom_type == mujoco.mjtGeom.mjGEOM_PLANE
    m.geom_type[~plane] = mujoco.mjtGeom.mjGEOM_SPHERE
    m.geom_size[~plane, 0] = 0.01
    m.geom_rbound[~plane] = 0.01
    m.geom_margin[:] = 100.0
    m.geom_gap[:] = 0.0
    # explicit <contact><pair> entries carry their own margin
    m.pair_margin[:] = 100.0
    m.pair_gap[:] = 0.0
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    pairs = {tuple(sorted((int(c.geom1), int(c.geom2)))) for c in d.contact[: d.ncon]}
    return [list(p) for p in sorted(pairs)]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=pathlib.Path, default=DEFAULT_OUT)
    ap.add_argument("--count", type=int, default=None, help="configs per model (default: committed sizes)")
    ap.add_argument("--seed", type=int, default=20261213)
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    for i, (name, (_, committed, *_)) in enumerate(MODELS.items()):
        data = golden(name, args.count or committed, args.seed + i)
        target = args.out / f"golden_{name}.json"
        target.write_text(json.dumps(data, separators=(",", ":")))
        print(f"{target}: {data['count']} configs, {target.stat().st_size / 1e6:.2f} MB")
    target = args.out / "models_summary.json"
    target.write_text(json.dumps(models_summary(), indent=1))
    print(f"{target}: every file in py-sims/models at qpos0")


if __name__ == "__main__":
    main()
