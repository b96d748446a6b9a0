"""Side by side: mimic's ThesisPhysics (Rust, event-based, thesis App. C) against pooltool
(`pooltool-billiards`, its default physics), on the same set of shots.

Each shot is first struck in pooltool (its instantaneous-point cue model, level cue, no side
spin); the cue ball's velocity and spin right after the strike are converted into the thesis
stroke (impulse = m |v|, psi, sin(beta) = omega_t r_B / (5/2 |v|)), so both simulators start
from the same ball states. Both then run to rest on the same 9-ft table (2.54 x 1.27 m, WPA
mouths). Reported: final-position differences per shot kind, pocket agreement, time per
shot (median of repeats, after warm-up; same machine, same run, the two simulators timed
back to back shot by shot) and the time ratio.

pooltool's frame has x along the short side; ours has x along the long side. The map
(x, y)_ours = (y, x)_pooltool is a reflection, so angular velocities map as
omega_ours = -(omega_y, omega_x, omega_z)_pooltool.

Run through `scripts/bench-pool-peers.sh` (sets up .venv-pool-peers and builds the Rust
example). Writes JSON with every number to --out.
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

L, W, R, M = 2.54, 1.27, 0.028575, 0.17
RACK_GAP = 1e-4
ROWS = [[1], [9, 2], [10, 8, 3], [11, 4, 12, 5], [6, 13, 14, 7, 15]]
POCKETS = [(0, 0), (L / 2, 0), (L, 0), (L, W), (L / 2, W), (0, W)]


def rack(cue_xy):
    """Same layout as `TableState::rack` (engine/pool/src/table.rs)."""
    balls = [None] * 16
    balls[0] = list(cue_xy)
    d = 2 * R + RACK_GAP
    dx = d * math.sqrt(3) / 2
    x0, y0 = 0.75 * L, 0.5 * W
    for row, ids in enumerate(ROWS):
        for k, i in enumerate(ids):
            balls[i] = [x0 + row * dx, y0 + (k - 0.5 * row) * d]
    return balls


def make_shots(rng: np.random.Generator):
    """(kind, balls, V0 [pooltool cue speed], psi [ours, rad], b [top/back offset])."""
    shots = []
    for _ in range(15):  # single ball, random direction, some top/back spin
        xy = [rng.uniform(0.3, L - 0.3), rng.uniform(0.2, W - 0.2)]
        balls = [xy] + [None] * 15
        shots.append(("single", balls, rng.uniform(0.4, 2.0), rng.uniform(-math.pi, math.pi), rng.uniform(-0.3, 0.3)))
    for _ in range(20):  # cut shots at a pocket
        p = POCKETS[rng.integers(6)]
        to_centre = np.array([L / 2, W / 2]) - np.array(p)
        base = math.atan2(to_centre[1], to_centre[0])
        spread = 0.5 if p[0] in (0, L) else 0.9
        ang = base + rng.uniform(-spread, spread)
        d2 = rng.uniform(0.25, 0.8)
        obj = np.array(p) + d2 * np.array([math.cos(ang), math.sin(ang)])
        obj = np.clip(obj, [0.15, 0.15], [L - 0.15, W - 0.15])
        to_pocket = np.array(p) - obj
        to_pocket /= np.linalg.norm(to_pocket)
        ghost = obj - 2 * R * to_pocket
        cut = rng.uniform(-0.7, 0.7)
        back = -to_pocket
        c, s = math.cos(cut), math.sin(cut)
        dirc = np.array([c * back[0] - s * back[1], s * back[0] + c * back[1]])
        cue = ghost + rng.uniform(0.3, 0.9) * dirc
        if not (R < cue[0] < L - R and R < cue[1] < W - R):
            cue = ghost + 0.3 * dirc
        cue = np.clip(cue, [2 * R, 2 * R], [L - 2 * R, W - 2 * R])
        psi = math.atan2(ghost[1] - cue[1], ghost[0] - cue[0])
        balls = [list(cue), list(obj)] + [None] * 14
        shots.append(("cut", balls, rng.uniform(0.8, 2.0), psi, 0.0))
    for _ in range(15):  # cushion shots: one or two object balls, aimed at a rail
        xy = [rng.uniform(0.4, L - 0.4), rng.uniform(0.3, W - 0.3)]
        balls = [xy] + [None] * 15
        for k in (1, 2):
            while True:
                o = [rng.uniform(0.2, L - 0.2), rng.uniform(0.2, W - 0.2)]
                if all(b is None or math.dist(o, b) > 3 * R for b in balls):
                    balls[k] = o
                    break
        rail_pt = [rng.uniform(0.3, L - 0.3), 0.0] if rng.random() < 0.5 else [0.0, rng.uniform(0.3, W - 0.3)]
        psi = math.atan2(rail_pt[1] - xy[1], rail_pt[0] - xy[0])
        shots.append(("cushion", balls, rng.uniform(1.0, 2.5), psi, rng.uniform(-0.2, 0.2)))
    for _ in range(5):  # 8-ball breaks from behind the head string
        cue = [rng.uniform(0.45, 0.6), rng.uniform(0.4, 0.85)]
        apex = [0.75 * L, 0.5 * W]
        psi = math.atan2(apex[1] - cue[1], apex[0] - cue[0])
        shots.append(("break", rack(cue), rng.uniform(4.5, 5.5), psi, 0.0))
    return shots


def pooltool_system(pt, table, balls, v0, psi, b):
    ids = ["cue"] + [str(i) for i in range(1, 16)]
    pb = {ids[i]: pt.Ball.create(ids[i], xy=(xy[1], xy[0])) for i, xy in enumerate(balls) if xy is not None}
    cue = pt.Cue(cue_ball_id="cue")
    cue.set_state(V0=v0, phi=math.degrees(math.pi / 2 - psi) % 360.0, theta=0.0, a=0.0, b=b)
    return pt.System(cue=cue, table=table, balls=pb), ids


def run_pooltool(shots, repeat, warm=False):
    import pooltool as pt
    from pooltool.objects import PocketTableSpecs

    table = pt.Table.from_table_specs(
        PocketTableSpecs(l=L, w=W, corner_pocket_width=0.116, side_pocket_width=0.129)
    )
    if warm:  # numba compiles on first use: a break and a single-ball shot, untimed
        for balls, v0 in ((rack([0.5, 0.6]), 5.0), ([[0.5, 0.6]] + [None] * 15, 1.0)):
            system, _ = pooltool_system(pt, table, balls, v0, 0.0, 0.0)
            pt.simulate(system, inplace=True)
    results = []
    for kind, balls, v0, psi, b in shots:
        times = []
        for _ in range(repeat):
            system, ids = pooltool_system(pt, table, balls, v0, psi, b)
            t = time.perf_counter()
            pt.simulate(system, inplace=True)
            times.append(time.perf_counter() - t)
        cb = system.balls["cue"].history.states[1]
        v = cb.rvw[1]
        w = cb.rvw[2]
        v_ours = np.array([v[1], v[0]])
        w_ours = -np.array([w[1], w[0], w[2]])
        final = []
        for i, xy in enumerate(balls):
            if xy is None:
                final.append(None)
                continue
            st = system.balls[ids[i]].state
            final.append(None if st.s == 4 else [float(st.rvw[0][1]), float(st.rvw[0][0])])
        results.append(
            {
                "v0_ball": v_ours.tolist(),
                "w0_ball": w_ours.tolist(),
                "final": final,
                "events": len(system.events),
                "time_us": float(np.median(times) * 1e6),
            }
        )
    return results


def thesis_stroke(v, w):
    speed = float(np.hypot(*v))
    psi = math.atan2(v[1], v[0])
    # omega in the stroke frame (x along v): the y component carries top/back spin.
    c, s = math.cos(psi), math.sin(psi)
    wy_local = -s * w[0] + c * w[1]
    sin_beta = max(-0.95, min(0.95, wy_local * R / (2.5 * speed)))
    return {"impulse": M * speed, "psi": psi, "alpha": 0.0, "beta": math.asin(sin_beta), "gamma": math.pi / 2}


def run_thesis(binary, shots, pt_results, repeat):
    payload = [
        {"balls": balls, "stroke": thesis_stroke(r["v0_ball"], r["w0_ball"])}
        for (kind, balls, *_), r in zip(shots, pt_results)
    ]
    out = subprocess.run(
        [binary, "--repeat", str(repeat)], input=json.dumps(payload), capture_output=True, text=True, check=True
    )
    return json.loads(out.stdout), payload


def compare(shots, pt_res, th_res):
    rows = []
    for (kind, balls, *_), p, t in zip(shots, pt_res, th_res):
        if "error" in t:
            rows.append({"kind": kind, "error": t["error"]})
            continue
        diffs, agree, n = [], 0, 0
        for i, xy in enumerate(balls):
            if xy is None:
                continue
            n += 1
            a, b = p["final"][i], t["final"][i]
            if (a is None) == (b is None):
                agree += 1
            # Balls that neither simulator moved (untouched object balls) say nothing.
            moved = any(f is None or math.dist(f, xy) > 1e-3 for f in (a, b))
            if a is not None and b is not None and moved:
                diffs.append(math.dist(a, b))
        rows.append(
            {
                "kind": kind,
                "diffs": diffs,
                "pocket_agree": agree / n,
                "t_pooltool_us": p["time_us"],
                "t_thesis_us": t["time_us"],
                "events_pooltool": p["events"],
                "events_thesis": t["events"],
            }
        )
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--binary", required=True, help="the Rust example `shots`")
    ap.add_argument("--out", default="docs/img/pool/physics_pooltool.json")
    ap.add_argument("--seed", type=int, default=8)
    ap.add_argument("--repeat-pooltool", type=int, default=3)
    ap.add_argument("--repeat-thesis", type=int, default=21)
    args = ap.parse_args()
    shots = make_shots(np.random.default_rng(args.seed))
    # Shot by shot, pooltool then the Rust binary, so both timings of a shot see the same
    # machine load (the shared machine's load varies by minutes).
    pt_res, th_res, payload = [], [], []
    for shot in shots:
        p = run_pooltool([shot], args.repeat_pooltool, warm=not pt_res)
        t, pl = run_thesis(args.binary, [shot], p, args.repeat_thesis)
        pt_res += p
        th_res += t
        payload += pl
    rows = compare(shots, pt_res, th_res)
    errors = [r for r in rows if "error" in r]
    ok = [r for r in rows if "error" not in r]
    print(f"{len(shots)} shots, {len(errors)} rejected by the thesis simulator")
    summary = {}
    print(f"{'kind':8} {'n':>3} {'median diff m':>14} {'p90 diff m':>11} {'pocket agree':>13} "
          f"{'pooltool us':>12} {'thesis us':>10} {'ratio':>7}")
    for kind in ["single", "cut", "cushion", "break", "all"]:
        rs = [r for r in ok if kind == "all" or r["kind"] == kind]
        d = np.concatenate([r["diffs"] for r in rs]) if rs else np.zeros(0)
        tp = float(np.median([r["t_pooltool_us"] for r in rs]))
        tt = float(np.median([r["t_thesis_us"] for r in rs]))
        summary[kind] = {
            "n": len(rs),
            "diff_median_m": float(np.median(d)),
            "diff_p90_m": float(np.percentile(d, 90)),
            "pocket_agree": float(np.mean([r["pocket_agree"] for r in rs])),
            "t_pooltool_us": tp,
            "t_thesis_us": tt,
            "ratio": tp / tt,
        }
        s = summary[kind]
        print(f"{kind:8} {len(rs):3d} {s['diff_median_m']:14.3f} {s['diff_p90_m']:11.3f} {s['pocket_agree']:13.2f} "
              f"{tp:12.0f} {tt:10.1f} {s['ratio']:7.0f}")
    ratios = [r["t_pooltool_us"] / r["t_thesis_us"] for r in ok]
    summary["ratio_per_shot_median"] = float(np.median(ratios))
    summary["ratio_per_shot_min"] = float(np.min(ratios))
    print(f"per-shot time ratio pooltool/thesis: median {np.median(ratios):.0f}x, min {np.min(ratios):.0f}x")
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(json.dumps({"summary": summary, "rows": rows, "shots": payload}, indent=1))
    print(f"wrote {args.out}")
    if errors:
        for e in errors:
            print("rejected:", e, file=sys.stderr)


if __name__ == "__main__":
    main()
