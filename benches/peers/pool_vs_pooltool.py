"""Side by side: mimic's ThesisPhysics (Rust, event-based, thesis App. C) against pooltool
(`pooltool-billiards` 0.6.0) in three configurations, on the same set of shots.

Each shot is first struck in pooltool (its instantaneous-point cue model, level cue, no side
spin); the cue ball's velocity and spin right after the strike are converted into the thesis
stroke (impulse = m |v|, psi, sin(beta) = omega_t r_B / (5/2 |v|)), so both simulators start
from the same ball states. Both then run to rest on the same 9-ft table (2.54 x 1.27 m, WPA
mouths). Reported: final-position differences per shot kind, pocket agreement, time per
shot and per collision event (median of repeats, after warm-up; same machine, same run, every
configuration and the Rust simulator timed back to back shot by shot) and the time ratios.

pooltool configurations (issue #21):
  default   pooltool's defaults: FrictionalInelastic ball-ball (Alciatore friction),
            StrongeCompliant cushions (linear and circular), its ball parameters.
  fastest   its fastest physical resolver configuration: the cushions by Han 2005 (linear and
            circular), the rest default. Measured among 8 resolver sets (ball-ball
            FrictionalInelastic / average friction / FrictionlessElastic / Mathavan x cushions
            StrongeCompliant / ImpulseFrictionalInelastic / Han 2005 / Unrealistic): Han 2005
            and Unrealistic (perfect reflection, not physical) were fastest, ~30 % under the
            default per event; a ball-ball model other than the default did not help.
  matched   pooltool set to the thesis' values where it has the parameter: m = 0.17 kg,
            sliding u_s = 0.25 and rolling u_r = 0.0071 (the thesis' speed-dependent laws at
            1 m/s), ball-ball e_b = 0.95 and a constant u_b = 0.05 (AverageBallBallFriction),
            ImpulseFrictionalInelastic cushions with e_c = 0.9 (the thesis' normal restitution
            e_bc at 1 m/s head-on, 0.905), f_c = 0.2. Not matchable: the thesis' friction laws
            are linear in speed (pooltool's are constant); its cushion is a regression plane
            in (v, angle) for the kept speed delta_v (0.63 head-on at 1 m/s) and the ball rolls
            right after it, while pooltool's ball keeps its spin, so its topspin brakes it
            after a head-on rebound (final speed (5 e_c - 2)/7 of the incoming one: no e_c <= 1
            gives 0.63); its pockets are mouth lines (pooltool: circles behind jaws); its spin
            decay uses rho = 2.7 mm (chosen to equal pooltool's default).

ThesisPhysics runs twice per shot: with the thesis' calibration (rows pool_shot_<config>,
pool_event_<config>: different physics, agreement reported only) and with pooltool's physics,
`ThesisPhysics::pooltool_matched()` (`--params pooltool` of the example; rows
pool_shot_<config>_pooltool_physics, pool_event_<config>_pooltool_physics for the default and
fastest configurations): constant u_s = 0.2 and u_r = 0.01, pooltool's spin decay, e_b = 0.95
with its FrictionalInelastic ball-ball law and Alciatore friction, Han 2005 cushions with
e_c = 0.85, f_c = 0.2 (engine/pool/src/params.rs cites each source). For these the positions
are compared along the whole trajectory: every SAMPLE_DT, pooltool's positions evolved from its
event history by its own motion laws against ThesisPhysics' sampled ones, per phase (sliding
and rolling before the first ball-ball contact, by pooltool's cue-ball state; ball-ball up to
the first cushion contact of either; cushion, the CUSHION_WINDOW after it), and checked: the
largest difference up to the first cushion contact over the single, cut and cushion shots
<= TOL_POSITION (1 cm) and the same pocketed balls on >= TOL_CUT_POCKETS (95 %) of the cut
shots, against both configurations (the cushion model matters only after the first cushion:
Han 2005 is the fastest's, the default's is StrongeCompliant, which ThesisPhysics lacks).
Breaks and the cushion phase are reported, not checked.

Per event: time per shot / number of collision events (ball-ball, ball-cushion incl. jaws,
pocket) of that simulator, over the shots with at least one in both; transitions (sliding to
rolling, stopping) are not counted on either side (pooltool resolves them as events,
ThesisPhysics inside its closed-form segments).

pooltool's frame has x along the short side; ours has x along the long side. The map
(x, y)_ours = (y, x)_pooltool is a reflection, so angular velocities map as
omega_ours = -(omega_y, omega_x, omega_z)_pooltool.

Run through `scripts/bench-pool-peers.sh` (sets up .venv-pool-peers and builds the Rust
example). Writes every number to --out (default configuration in its `summary`/`rows`, as
scripts/plots/pool_physics_peers.py reads it; all three under `configs`) and the harness rows
(benches/harness.py) to --json; --quick runs the 50 single, cut and cushion shots and one break
once each (about 8 s) and asserts the same: every shot ran in both simulators with finite final
positions on the table, and the matched-physics agreement thresholds (never a time).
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

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # benches/
import harness  # noqa: E402

L, W, R, M = 2.54, 1.27, 0.028575, 0.17
CONFIGS = ["default", "fastest", "matched"]
MATCHED_BALL = {"m": 0.17, "u_s": 0.25, "u_r": 0.0071, "e_b": 0.95, "u_b": 0.05, "e_c": 0.9, "f_c": 0.2}
RACK_GAP = 1e-4
ROWS = [[1], [9, 2], [10, 8, 3], [11, 4, 12, 5], [6, 13, 14, 7, 15]]
POCKETS = [(0, 0), (L / 2, 0), (L, 0), (L, W), (L / 2, W), (0, W)]
# Trajectory comparison of ThesisPhysics with pooltool's physics (`--params pooltool`):
SAMPLE_DT = 0.01  # s between the compared positions
CUSHION_WINDOW = 1.0  # s after the first cushion contact compared as the "cushion" phase
PHASES = ["sliding", "rolling", "ball-ball", "cushion"]
TRAJ_CONFIGS = ["default", "fastest"]  # the pooltool configurations the matched physics follows
TOL_POSITION = 0.01  # m, up to the first cushion contact (issue #19)
TOL_CUT_POCKETS = 0.95  # share of cut shots with the same pocketed balls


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


def pooltool_engines(pt):
    """{config: (PhysicsEngine, ball params)}: see the module doc."""
    import attrs
    from pooltool.physics.resolve.ball_ball.friction import AverageBallBallFriction
    from pooltool.physics.resolve.ball_ball.frictional_inelastic import FrictionalInelastic
    from pooltool.physics.resolve.ball_cushion.han_2005.model import Han2005Circular, Han2005Linear
    from pooltool.physics.resolve.ball_cushion.impulse_frictional_inelastic.model import (
        ImpulseFrictionalInelasticCircular,
        ImpulseFrictionalInelasticLinear,
    )
    from pooltool.physics.resolve.resolver import default_resolver

    d = default_resolver()
    fastest = attrs.evolve(d, ball_linear_cushion=Han2005Linear(), ball_circular_cushion=Han2005Circular())
    matched = attrs.evolve(
        d,
        ball_ball=FrictionalInelastic(friction=AverageBallBallFriction()),
        ball_linear_cushion=ImpulseFrictionalInelasticLinear(),
        ball_circular_cushion=ImpulseFrictionalInelasticCircular(),
    )
    eng = pt.physics.PhysicsEngine
    return {"default": (eng(resolver=d), {}), "fastest": (eng(resolver=fastest), {}), "matched": (eng(resolver=matched), MATCHED_BALL)}


def pooltool_system(pt, table, balls, v0, psi, b, params=None):
    ids = ["cue"] + [str(i) for i in range(1, 16)]
    pb = {ids[i]: pt.Ball.create(ids[i], xy=(xy[1], xy[0]), **(params or {})) for i, xy in enumerate(balls) if xy is not None}
    cue = pt.Cue(cue_ball_id="cue")
    cue.set_state(V0=v0, phi=math.degrees(math.pi / 2 - psi) % 360.0, theta=0.0, a=0.0, b=b)
    return pt.System(cue=cue, table=table, balls=pb), ids


def collisions(system):
    from pooltool.events.datatypes import EventType

    kinds = {EventType.BALL_BALL, EventType.BALL_LINEAR_CUSHION, EventType.BALL_CIRCULAR_CUSHION, EventType.BALL_POCKET}
    return sum(1 for e in system.events if e.event_type in kinds)


class Pooltool:
    def __init__(self):
        import pooltool as pt
        from pooltool.objects import PocketTableSpecs

        self.pt = pt
        self.table = pt.Table.from_table_specs(PocketTableSpecs(l=L, w=W, corner_pocket_width=0.116, side_pocket_width=0.129))
        self.engines = pooltool_engines(pt)
        # numba compiles on first use: a break and a single-ball shot per configuration, untimed
        for engine, params in self.engines.values():
            for balls, v0 in ((rack([0.5, 0.6]), 5.0), ([[0.5, 0.6]] + [None] * 15, 1.0)):
                system, _ = pooltool_system(pt, self.table, balls, v0, 0.0, 0.0, params)
                pt.simulate(system, engine=engine, inplace=True)

    def run(self, shot, config, repeat, sample=False):
        """Strikes and simulates `shot` `repeat` times (timed); with `sample`, also the
        positions every SAMPLE_DT up to CUSHION_WINDOW after pooltool's first cushion contact
        (or rest), under "samples" / "cue_state" (numpy, not for JSON)."""
        res = self._run(shot, config, repeat)
        if sample:
            until = first(res["event_list"], "cushion")
            until = (until + CUSHION_WINDOW) if math.isfinite(until) else self.last[0].t
            res["sample_until"] = until
            res["samples"], res["cue_state"] = self.sample([k * SAMPLE_DT for k in range(int(until / SAMPLE_DT) + 1)])
        return res

    def _run(self, shot, config, repeat):
        pt = self.pt
        engine, params = self.engines[config]
        kind, balls, v0, psi, b = shot
        times = []
        for _ in range(repeat):
            system, ids = pooltool_system(pt, self.table, balls, v0, psi, b, params)
            t = time.perf_counter()
            pt.simulate(system, engine=engine, inplace=True)
            times.append(time.perf_counter() - t)
        self.last = (system, ids, balls)
        cb = system.balls["cue"].history.states[1]
        v = cb.rvw[1]
        w = cb.rvw[2]
        final = []
        for i, xy in enumerate(balls):
            if xy is None:
                final.append(None)
                continue
            st = system.balls[ids[i]].state
            final.append(None if st.s == 4 else [float(st.rvw[0][1]), float(st.rvw[0][0])])
        return {
            "event_list": pt_events(system, ids),
            "v0_ball": [float(v[1]), float(v[0])],
            "w0_ball": (-np.array([w[1], w[0], w[2]])).tolist(),
            "final": final,
            "events": len(system.events),
            "collisions": collisions(system),
            "time_us": float(np.median(times) * 1e6),
        }


    def sample(self, times):
        """Positions (ours: x along the long side) of every ball at `times`, from the last
        run's event history evolved by pooltool's own motion laws (NaN: off the table or
        pocketed), and the cue ball's motion state (pooltool's codes) at each time."""
        from pooltool.physics.evolve import evolve_ball_motion

        system, ids, balls = self.last
        pos = np.full((len(times), 16, 2), np.nan)
        cue_state = np.zeros(len(times), dtype=int)
        for i, xy in enumerate(balls):
            if xy is None:
                continue
            b = system.balls[ids[i]]
            hist = b.history.states
            ts = np.array([st.t for st in hist])
            p = b.params
            for k, t in enumerate(times):
                st = hist[max(0, int(np.searchsorted(ts, t, side="right")) - 1)]
                if st.s == 4:
                    continue
                rvw, s = evolve_ball_motion(st.s, st.rvw, p.R, p.m, p.u_s, p.u_sp, p.u_r, p.g, t - st.t)
                pos[k, i] = rvw[0][1], rvw[0][0]
                if i == 0:
                    cue_state[k] = s
        return pos, cue_state


def pt_events(system, ids):
    """pooltool's collision events as (t, kind, ball, other) with our ball numbers."""
    from pooltool.events.datatypes import EventType

    kinds = {EventType.BALL_BALL: "ball", EventType.BALL_LINEAR_CUSHION: "cushion",
             EventType.BALL_CIRCULAR_CUSHION: "cushion", EventType.BALL_POCKET: "pocket"}
    num = {b: i for i, b in enumerate(ids)}
    out = []
    for e in system.events:
        if e.event_type in kinds:
            # ids: (ball, ball) or (ball, cushion / pocket id)
            other = num[e.ids[1]] if e.event_type == EventType.BALL_BALL else -1
            out.append([float(e.time), kinds[e.event_type], num[e.ids[0]], other])
    return out


def thesis_stroke(v, w):
    speed = float(np.hypot(*v))
    psi = math.atan2(v[1], v[0])
    # omega in the stroke frame (x along v): the y component carries top/back spin.
    c, s = math.cos(psi), math.sin(psi)
    wy_local = -s * w[0] + c * w[1]
    sin_beta = max(-0.95, min(0.95, wy_local * R / (2.5 * speed)))
    return {"impulse": M * speed, "psi": psi, "alpha": 0.0, "beta": math.asin(sin_beta), "gamma": math.pi / 2}


def nominal_stroke(shot):
    """The stroke without pooltool (peer unavailable): pooltool's instantaneous-point cue gives
    the ball 1.538 x the cue speed V0 (measured, level cue) and sin(beta) = b."""
    kind, balls, v0, psi, b = shot
    return {"impulse": M * 1.538 * v0, "psi": psi, "alpha": 0.0, "beta": math.asin(max(-0.95, min(0.95, b))), "gamma": math.pi / 2}


def run_thesis(binary, shot, pt_result, repeat, params="thesis", sample_until=None):
    kind, balls, *_ = shot
    stroke = thesis_stroke(pt_result["v0_ball"], pt_result["w0_ball"]) if pt_result else nominal_stroke(shot)
    payload = {"balls": balls, "stroke": stroke}
    if sample_until is not None:
        payload = dict(payload, sample_dt=SAMPLE_DT, sample_until=sample_until)
    cmd = [binary, "--repeat", str(repeat), "--params", params]
    out = subprocess.run(cmd, input=json.dumps([payload]), capture_output=True, text=True, check=True)
    return json.loads(out.stdout)[0], {"balls": balls, "stroke": stroke}


def first(events, kind):
    return min((e[0] for e in events if e[1] == kind), default=math.inf)


def trajectory_errors(pt_events_, pt_pos, pt_cue_state, th):
    """Per phase, the largest distance between the two simulators' positions of a ball (on the
    table in both) at the common sample times: `sliding` / `rolling` (pooltool's cue-ball state)
    before the first ball-ball contact, `ball-ball` from it to the first cushion contact (either
    simulator's, jaws included), `cushion` the CUSHION_WINDOW s after that. None: no sample."""
    t_c = min(first(pt_events_, "cushion"), first(th["event_list"], "cushion"))
    t_b = min(first(pt_events_, "ball"), first(th["event_list"], "ball"))
    out = {k: None for k in PHASES}
    for k, (t, ours) in enumerate(th["samples"]):
        if k >= len(pt_pos):
            break
        if t < t_c:
            phase = "ball-ball" if t >= t_b else ("sliding" if int(pt_cue_state[k]) == 2 else "rolling")
        elif t <= t_c + CUSHION_WINDOW:
            phase = "cushion"
        else:
            break
        errs = [math.dist(o, pt_pos[k][i]) for i, o in enumerate(ours) if o is not None and not np.isnan(pt_pos[k][i][0])]
        if phase in out and errs:
            out[phase] = max(out[phase] or 0.0, max(errs))
    return out, t_c


def pocketed_set(final, balls):
    return {i for i, (f, xy) in enumerate(zip(final, balls)) if xy is not None and f is None}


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
        row_traj = {}
        if "samples" in t and "samples" in p:
            row_traj["phase_err"], row_traj["t_first_cushion"] = trajectory_errors(p["event_list"], p["samples"], p["cue_state"], t)
        rows.append(
            {
                "kind": kind,
                "diffs": diffs,
                "pocket_agree": agree / n,
                "same_pockets": pocketed_set(p["final"], balls) == pocketed_set(t["final"], balls),
                **row_traj,
                "t_pooltool_us": p["time_us"],
                "t_thesis_us": t["time_us"],
                "events_pooltool": p["events"],
                "collisions_pooltool": p["collisions"],
                "events_thesis": t["events"],
            }
        )
    return rows


def summarize(rows):
    ok = [r for r in rows if "error" not in r]
    summary = {}
    for kind in ["single", "cut", "cushion", "break", "all"]:
        rs = [r for r in ok if kind == "all" or r["kind"] == kind]
        if not rs:
            continue
        d = np.concatenate([r["diffs"] for r in rs] + [np.zeros(0)])
        tp = float(np.median([r["t_pooltool_us"] for r in rs]))
        tt = float(np.median([r["t_thesis_us"] for r in rs]))
        ev = [r for r in rs if r["collisions_pooltool"] > 0 and r["events_thesis"] > 0]
        ep = float(np.median([r["t_pooltool_us"] / r["collisions_pooltool"] for r in ev])) if ev else float("nan")
        et = float(np.median([r["t_thesis_us"] / r["events_thesis"] for r in ev])) if ev else float("nan")
        summary[kind] = {
            "n": len(rs),
            "balls_compared": int(d.size),
            "diff_median_m": float(np.median(d)) if d.size else float("nan"),
            "diff_p90_m": float(np.percentile(d, 90)) if d.size else float("nan"),
            "pocket_agree": float(np.mean([r["pocket_agree"] for r in rs])),
            "t_pooltool_us": tp,
            "t_thesis_us": tt,
            "ratio": tp / tt,
            "t_event_pooltool_us": ep,
            "t_event_thesis_us": et,
            "ratio_event": ep / et,
            "collisions_pooltool_median": float(np.median([r["collisions_pooltool"] for r in rs])),
            "events_thesis_median": float(np.median([r["events_thesis"] for r in rs])),
            "same_pockets": float(np.mean([r["same_pockets"] for r in rs])),
        }
        if all("phase_err" in r for r in rs):
            phases = {}
            for ph in PHASES + ["to_first_cushion"]:
                if ph == "to_first_cushion":
                    e = [max(v for k, v in r["phase_err"].items() if k != "cushion" and v is not None) for r in rs
                         if any(v is not None for k, v in r["phase_err"].items() if k != "cushion")]
                else:
                    e = [r["phase_err"][ph] for r in rs if r["phase_err"].get(ph) is not None]
                phases[ph] = {"shots": len(e), "median_m": float(np.median(e)) if e else None, "max_m": float(np.max(e)) if e else None,
                              "within_tol": float(np.mean([x <= TOL_POSITION for x in e])) if e else None}
            summary[kind]["phases"] = phases
    ratios = [r["t_pooltool_us"] / r["t_thesis_us"] for r in ok]
    summary["ratio_per_shot_median"] = float(np.median(ratios))
    summary["ratio_per_shot_min"] = float(np.min(ratios))
    ev = [r for r in ok if r["collisions_pooltool"] > 0 and r["events_thesis"] > 0]
    er = [(r["t_pooltool_us"] / r["collisions_pooltool"]) / (r["t_thesis_us"] / r["events_thesis"]) for r in ev]
    summary["ratio_per_event_median"] = float(np.median(er))
    summary["ratio_per_event_min"] = float(np.min(er))
    return summary


def finite(x):
    """x with NaN/inf floats as None (strict JSON), through dicts and lists."""
    if isinstance(x, float):
        return x if math.isfinite(x) else None
    if isinstance(x, dict):
        return {k: finite(v) for k, v in x.items()}
    if isinstance(x, list):
        return [finite(v) for v in x]
    return x


def extra_args(ap):
    ap.add_argument("--binary", required=True, help="the Rust example `shots`")
    ap.add_argument("--out", default=None, help="full JSON (default docs/img/pool/physics_pooltool.json; none with --quick)")
    ap.add_argument("--seed", type=int, default=8)
    ap.add_argument("--repeat-pooltool", type=int, default=3)
    ap.add_argument("--repeat-thesis", type=int, default=21)


def main():
    args = harness.parse_args(__doc__, extra=extra_args)
    shots = make_shots(np.random.default_rng(args.seed))
    if args.quick:  # every single, cut and cushion shot (the agreement is asserted on them), one break; one run each
        shots = [s for s in shots if s[0] != "break"] + [s for s in shots if s[0] == "break"][:1]
        args.repeat_pooltool, args.repeat_thesis = 1, 3
    out = args.out or (None if args.quick else "docs/img/pool/physics_pooltool.json")
    try:
        import pooltool
    except ImportError as e:
        return mimic_only(args, shots, f"pooltool not importable ({e})")

    with harness.Run(args) as run:
        ptool = Pooltool()
        # Shot by shot: the three pooltool configurations, then the Rust binary with the thesis'
        # parameters and with pooltool's physics, so that every timing of a shot sees the same
        # machine load.
        pt_res = {c: [] for c in CONFIGS}
        th_res, mp_res, payload = [], [], []
        for k, shot in enumerate(shots):
            for c in CONFIGS:
                pt_res[c].append(ptool.run(shot, c, args.repeat_pooltool, sample=c in TRAJ_CONFIGS))
            strike = pt_res["default"][-1]
            t, pl = run_thesis(args.binary, shot, strike, args.repeat_thesis)
            until = max(pt_res[c][-1]["sample_until"] for c in TRAJ_CONFIGS)
            mp, _ = run_thesis(args.binary, shot, strike, args.repeat_thesis, params="pooltool", sample_until=until)
            th_res.append(t)
            mp_res.append(mp)
            payload.append(pl)
            print(f"\rshot {k + 1}/{len(shots)}", end="", file=sys.stderr, flush=True)
        print(file=sys.stderr)
        errors = [t for t in th_res + mp_res if "error" in t]
        finite_on_table = all(
            f is None or (math.isfinite(f[0]) and math.isfinite(f[1]) and -R <= f[0] <= L + R and -R <= f[1] <= W + R)
            for t in th_res + mp_res if "error" not in t for f in t["final"]
        )
        print(f"{len(shots)} shots, {len(errors)} rejected by the thesis simulator; pooltool {pooltool.__version__}; "
              f"load {harness.load()}", file=sys.stderr)
        configs, matched_physics = {}, {}
        for c in CONFIGS:
            rows = compare(shots, pt_res[c], th_res)
            configs[c] = {"summary": summarize(rows), "rows": rows}
            if c in TRAJ_CONFIGS:
                rows = compare(shots, pt_res[c], mp_res)
                matched_physics[c] = {"summary": summarize(rows), "rows": rows}
        print_tables(configs, matched_physics)
        for c in CONFIGS:
            emit_rows(run, c, "", configs[c], shots, pooltool.__version__, errors, finite_on_table)
            if c in matched_physics:
                emit_rows(run, c, "_pooltool_physics", matched_physics[c], shots, pooltool.__version__, errors, finite_on_table)
        if out:
            d = configs["default"]
            Path(out).parent.mkdir(parents=True, exist_ok=True)
            doc = {"summary": d["summary"], "rows": d["rows"], "configs": configs, "pooltool_physics": matched_physics, "shots": payload,
                   "load_after": harness.load()}
            Path(out).write_text(json.dumps(finite(doc), indent=1))
            print(f"wrote {out}", file=sys.stderr)
        for e in errors:
            print("rejected:", e, file=sys.stderr)


def agreement(summary):
    """The matched-physics checks: (largest position difference up to the first cushion contact
    over the single, cut and cushion shots [m], share of cut shots with the same pocketed balls)."""
    worst = [summary[k]["phases"]["to_first_cushion"]["max_m"] for k in ("single", "cut", "cushion") if k in summary]
    worst = [w for w in worst if w is not None]
    cut = summary.get("cut", {}).get("same_pockets")
    return (max(worst) if worst else None), cut


def print_tables(configs, matched_physics):
    hdr = (f"{'config':8} {'kind':8} {'n':>3} {'med diff m':>10} {'p90 diff m':>10} {'pockets':>7} {'same set':>8} "
           f"{'pt us/shot':>11} {'mimic us':>9} {'ratio':>6} {'pt us/ev':>9} {'mimic us/ev':>11} {'ratio ev':>8}")
    for title, table in (("ThesisPhysics (thesis parameters) vs pooltool", configs),
                         ("ThesisPhysics with pooltool's physics (pooltool_matched) vs pooltool", matched_physics)):
        print(title, file=sys.stderr)
        print(hdr, file=sys.stderr)
        for c, d in table.items():
            summary = d["summary"]
            for kind in ["single", "cut", "cushion", "break", "all"]:
                s = summary.get(kind)
                if s:
                    print(f"{c:8} {kind:8} {s['n']:3d} {s['diff_median_m']:10.3g} {s['diff_p90_m']:10.3g} {s['pocket_agree']:7.2f} "
                          f"{s['same_pockets']:8.2f} {s['t_pooltool_us']:11.0f} {s['t_thesis_us']:9.1f} {s['ratio']:6.0f} "
                          f"{s['t_event_pooltool_us']:9.1f} {s['t_event_thesis_us']:11.2f} {s['ratio_event']:8.0f}", file=sys.stderr)
            print(f"{c:8} per-shot ratio median {summary['ratio_per_shot_median']:.0f}x (min {summary['ratio_per_shot_min']:.0f}x), "
                  f"per-event ratio median {summary['ratio_per_event_median']:.0f}x (min {summary['ratio_per_event_min']:.0f}x)", file=sys.stderr)
    print("position difference per phase, ThesisPhysics with pooltool's physics vs pooltool: median / max over shots [m] "
          "(shots within 1 cm)", file=sys.stderr)
    print(f"{'config':8} {'kind':8} " + " ".join(f"{ph:>26}" for ph in PHASES + ["to_first_cushion"]), file=sys.stderr)
    for c, d in matched_physics.items():
        for kind in ["single", "cut", "cushion", "break", "all"]:
            ph = d["summary"].get(kind, {}).get("phases")
            if not ph:
                continue
            cells = []
            for name in PHASES + ["to_first_cushion"]:
                x = ph[name]
                cells.append(f"{'-':>26}" if x["median_m"] is None else f"{x['median_m']:.1e} / {x['max_m']:.1e} ({x['within_tol'] * 100:3.0f}%)".rjust(26))
            print(f"{c:8} {kind:8} " + " ".join(cells), file=sys.stderr)
        worst, cut = agreement(d["summary"])
        print(f"{c:8} up to the first cushion: largest difference {worst:.2e} m (tolerance {TOL_POSITION} m); "
              f"cut shots with the same pocketed balls {cut * 100:.0f} % (needed {TOL_CUT_POCKETS * 100:.0f} %)", file=sys.stderr)


def emit_rows(run, c, suffix, d, shots, version, errors, finite_on_table):
    """The harness rows pool_shot_<c><suffix> and pool_event_<c><suffix>."""
    rows, summary = d["rows"], d["summary"]
    ok = [r for r in rows if "error" not in r]
    ev = [r for r in ok if r["collisions_pooltool"] > 0 and r["events_thesis"] > 0]
    a = summary["all"]
    ran = not errors and finite_on_table
    if suffix:  # ThesisPhysics with pooltool's physics: the agreement is checked
        worst, cut = agreement(summary)
        passed = ran and worst is not None and worst <= TOL_POSITION and cut is not None and cut >= TOL_CUT_POCKETS
        acc = harness.accuracy(
            f"same physics: max |p_pooltool - p_mimic| to the first cushion, single/cut/cushion shots [m]; "
            f"cut shots pocketing the same balls {cut * 100:.0f} % (>= {TOL_CUT_POCKETS * 100:.0f} %); final positions median {a['diff_median_m']:.3g} m",
            passed=passed, mimic_error=worst, tolerance=TOL_POSITION,
            reference=f"pooltool ({c}), sampled every {SAMPLE_DT} s from its event history with its motion laws",
        )
        who = "mimic ThesisPhysics with pooltool's physics (Rust, pooltool_matched)"
    else:
        acc = harness.accuracy(
            "final ball positions: median |p_pooltool - p_mimic| over moved balls [m]",
            passed=ran, peer_error=finite(a["diff_median_m"]),
            reference=f"pooltool ({c}); agreement reported, not checked (the physics differ); "
                      f"checked: every shot ran in both, mimic's final positions finite and on the table",
        )
        who = "mimic ThesisPhysics (Rust)"
    common = finite(dict(diff_p90_m=a["diff_p90_m"], pocket_agree=a["pocket_agree"], same_pockets=a["same_pockets"], shots=len(shots),
                         by_kind={k: summary[k] for k in ("single", "cut", "cushion", "break") if k in summary}))
    run.add(harness.row(
        f"pool_shot_{c}{suffix}", f"pool shot, {who} vs pooltool {c} configuration",
        unit="us", mimic=[r["t_thesis_us"] for r in ok],
        peer=harness.peer("pooltool", version, [r["t_pooltool_us"] for r in ok], config=c),
        accuracy=acc, notes="samples: one per shot (median of its repeats); ratio of the medians over shots",
        ratio_per_shot_median=summary["ratio_per_shot_median"], ratio_per_shot_min=summary["ratio_per_shot_min"], **common,
    ))
    run.add(harness.row(
        f"pool_event_{c}{suffix}", f"pool collision event, {who} vs pooltool {c} configuration",
        unit="us", mimic=[r["t_thesis_us"] / r["events_thesis"] for r in ev],
        peer=harness.peer("pooltool", version, [r["t_pooltool_us"] / r["collisions_pooltool"] for r in ev], config=c),
        accuracy=acc, notes="samples: per shot, time / collision events (ball-ball, cushion, pocket) of each simulator",
        ratio_per_event_median=summary["ratio_per_event_median"], ratio_per_event_min=summary["ratio_per_event_min"], **common,
    ))


def mimic_only(args, shots, reason):
    """pooltool unavailable: mimic's side alone (nominal strokes), the rows say why."""
    with harness.Run(args) as run:
        for params, suffix, configs, who in (("thesis", "", CONFIGS, "mimic ThesisPhysics (Rust)"),
                                             ("pooltool", "_pooltool_physics", TRAJ_CONFIGS, "mimic ThesisPhysics with pooltool's physics (Rust)")):
            th = [run_thesis(args.binary, shot, None, args.repeat_thesis, params=params)[0] for shot in shots]
            ok = [t for t in th if "error" not in t]
            for c in configs:
                for what, samples in (("shot", [t["time_us"] for t in ok]),
                                      ("event", [t["time_us"] / t["events"] for t in ok if t["events"] > 0])):
                    run.add(harness.row(
                        f"pool_{what}_{c}{suffix}", f"pool {what}, {who} vs pooltool {c} configuration",
                        unit="us", mimic=samples, peer=harness.peer_unavailable("pooltool", reason),
                        accuracy=harness.accuracy("every shot ran, final positions finite (agreement not checked: no pooltool)",
                                                  passed=len(ok) == len(th)),
                        notes="nominal strokes (pooltool's strike not available)",
                    ))
        print(f"pooltool unavailable: {reason}; mimic alone on {len(th)} shots", file=sys.stderr)


if __name__ == "__main__":
    main()
