"""Report of the pool duel (thesis Sec. 4.7): the robot's strategist against the modelled human.

Reads `game.csv` (referee and players) and `table.csv` of a `mimic run scenarios/pool_duel.toml`
(or `pool_duel_pymunk.toml`) and writes report.md, metrics.json and two figures.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from _report import Report, load_csv, parse_args, system_toml

FOULS = {0: "none", 1: "scratch", 2: "no hit", 3: "wrong ball first", 4: "no rail", 5: "unreachable"}


def main() -> None:
    args = parse_args()
    g = load_csv(args.out / "game.csv")
    sysname = system_toml(args.system)["system"]["name"]
    shots = g["referee.shots"].astype(int)
    winner = int(g["referee.winner"][-1])
    # One row per completed shot: where the shot counter grows.
    idx = np.flatnonzero(np.diff(shots) > 0) + 1
    shooter = g["referee.last_shooter"][idx].astype(int)
    fouls = g["referee.last_foul"][idx].astype(int)
    pots = np.stack([g["referee.pots_0"], g["referee.pots_1"]], axis=1)[idx]
    strokes = [int((shooter == k).sum()) for k in (0, 1)]
    foul_counts = [int(g[f"referee.fouls_{k}"][-1]) for k in (0, 1)]
    rep = Report(args.out, f"Pool duel ({sysname}): strategist vs modelled human")
    rep.metric("game_finished", float(winner in (0, 1)), note="the game ended with a legal winner (8 ball) within the run")
    rep.metric("winner", winner, note="0 = robot, 1 = human, -1 = unfinished")
    rep.metric("shots", int(shots[-1]), note="shots including the break and fouls without a stroke")
    rep.metric("robot_strokes", strokes[0])
    rep.metric("human_strokes", strokes[1])
    rep.metric("robot_fouls", foul_counts[0])
    rep.metric("human_fouls", foul_counts[1])
    rep.metric("robot_pots", int(g["referee.pots_0"][-1]), note="own balls pocketed")
    rep.metric("human_pots", int(g["referee.pots_1"][-1]), note="own balls pocketed")
    rep.metric("robot_plan_simulations", int(g["robot.plan_shots"].max()), note="largest number of simulated strokes in one decision")

    fig, ax = plt.subplots(figsize=(6, 3))
    n = np.arange(1, len(idx) + 1)
    ax.step(n, pots[:, 0], where="post", label="robot (strategist)")
    ax.step(n, pots[:, 1], where="post", label="human model")
    for k, m in ((0, "v"), (1, "^")):
        f = (shooter == k) & (fouls > 0)
        ax.plot(n[f], pots[f, k], m, ms=4, ls="none", label=f"{'robot' if k == 0 else 'human'} foul")
    ax.set_xlabel("shot")
    ax.set_ylabel("own balls pocketed")
    ax.legend(fontsize=7)
    ax.set_title(f"winner: {'robot' if winner == 0 else 'human' if winner == 1 else 'none'}", fontsize=9)
    fig.tight_layout()
    rep.figure(fig, "pots.png", "Own balls pocketed per shot; markers: fouls")

    t = load_csv(args.out / "table.csv")
    xy = np.array([[t[f"table.positions[{2 * i}]"][-1], t[f"table.positions[{2 * i + 1}]"][-1]] for i in range(16)])
    on = (int(g["referee.on_table"][-1]) >> np.arange(16)) & 1
    fig, ax = plt.subplots(figsize=(6, 3.2))
    ax.add_patch(plt.Rectangle((0, 0), 2.54, 1.27, fc="#2e7d32", ec="k"))
    for i in range(16):
        if on[i]:
            c = "white" if i == 0 else "black" if i == 8 else ("gold" if i < 8 else "tab:red")
            ax.add_patch(plt.Circle(xy[i], 0.028575, fc=c, ec="k", lw=0.5))
            ax.text(*xy[i], str(i), fontsize=5, ha="center", va="center", color="w" if i == 8 else "k")
    ax.set_xlim(-0.05, 2.59)
    ax.set_ylim(-0.05, 1.32)
    ax.set_aspect("equal")
    ax.set_title("final table", fontsize=9)
    rep.figure(fig, "final_table.png", "Balls left on the table at the end")

    lines = ["| shot | player | foul |", "|---:|---|---|"]
    for k, (s, f) in enumerate(zip(shooter, fouls)):
        lines.append(f"| {k + 1} | {'robot' if s == 0 else 'human'} | {FOULS.get(int(f), f)} |")
    rep.section("Shots", "\n".join(lines))
    rep.write()


if __name__ == "__main__":
    main()
