"""OMPL RRT* vs mimic's RRT* / Laplacian-RRT* on the straight-reference scene of Fig. 2.17.

Scene: start (0, 0), goal (1, 0), disc centre (0.5, -0.03) radius 0.12 + margin 0.005, box
[-0.1, 1.1] x [-0.5, 0.5], range 0.05 (mimic: step 0.05, near radius <= 0.15, goal bias 0.05).
OMPL: `og.RRTstar`, range 0.05, goal bias 0.05, motion validity resolution 0.001 of the space
extent (OMPL checks sampled states along an edge; mimic checks whole segments exactly).
Reported per planner (median over seeds): time to the first solution (mimic only, see below), path length after
10,000 iterations, wall time of 10,000 iterations. mimic's numbers come from
`target-plan/release/examples/rrt_peer` (built by scripts/bench-plan-peers.sh).

Run: scripts/bench-plan-peers.sh
"""

from __future__ import annotations

import csv
import io
import math
import statistics
import subprocess
import sys
import time

from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

CX, CY, R = 0.5, -0.03, 0.12 + 0.005


def valid(state) -> bool:
    return math.hypot(state[0] - CX, state[1] - CY) >= R


def setup():
    space = ob.RealVectorStateSpace(2)
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0, -0.1)
    bounds.setHigh(0, 1.1)
    bounds.setLow(1, -0.5)
    bounds.setHigh(1, 0.5)
    space.setBounds(bounds)
    ss = og.SimpleSetup(space)
    ss.setStateValidityChecker(valid)
    ss.getSpaceInformation().setStateValidityCheckingResolution(0.001)
    start, goal = space.allocState(), space.allocState()
    start[0], start[1] = 0.0, 0.0
    goal[0], goal[1] = 1.0, 0.0
    ss.setStartAndGoalStates(start, goal, 0.05)
    si = ss.getSpaceInformation()
    planner = og.RRTstar(si)
    planner.setRange(0.05)
    planner.setGoalBias(0.05)
    ss.setPlanner(planner)
    ss.getProblemDefinition().setOptimizationObjective(ob.PathLengthOptimizationObjective(si))
    return ss


def ompl_run(seed: int):
    ou.RNG.setSeed(seed + 1)
    # Time to the first solution is not measured for OMPL: RRTstar reports it only through
    # the intermediate-solution callback, whose std::function type the Python bindings of
    # ompl 2.0.1 do not accept from a Python function, and exactSolnPlannerTerminationCondition
    # / IterationTerminationCondition are not bound. A callable termination condition counts
    # iterations instead (RRTstar evaluates it once per iteration).
    first = float("nan")
    ou.RNG.setSeed(seed + 1)
    ss = setup()
    calls = [0]

    def count() -> bool:
        calls[0] += 1
        return calls[0] > 10_000

    t0 = time.perf_counter()
    ss.solve(ob.PlannerTerminationCondition(count))
    total = time.perf_counter() - t0
    ok = ss.haveExactSolutionPath()
    length = ss.getSolutionPath().length() if ok else float("nan")
    return first, length, total


def main() -> None:
    seeds = int(sys.argv[2]) if len(sys.argv) > 2 else 20
    ou.setLogLevel(ou.LOG_NONE)
    mimic = subprocess.run([sys.argv[1], str(seeds)], capture_output=True, text=True, check=True).stdout
    rows = list(csv.DictReader(io.StringIO(mimic)))
    res = {}
    for name in ["mimic_rrt_star", "mimic_laplacian_rrt_star"]:
        sel = [r for r in rows if r["planner"] == name]
        res[name] = (
            statistics.median(float(r["first_solution_s"]) for r in sel),
            statistics.median(float(r["length_10k"]) for r in sel),
            statistics.median(float(r["seconds_10k"]) for r in sel),
        )
    runs = [ompl_run(s) for s in range(seeds)]
    res["ompl_rrt_star"] = tuple(statistics.median(x[i] for x in runs) for i in range(3))
    print(f"straight-reference scene, {seeds} seeds, medians")
    print(f"{'planner':28s} {'first solution':>16s} {'length @10k':>12s} {'10k iterations':>15s}")
    for name, (first, length, total) in res.items():
        print(f"{name:28s} {first * 1e3:13.2f} ms {length:12.4f} {total * 1e3:12.1f} ms")
    o, m = res["ompl_rrt_star"], res["mimic_rrt_star"]
    print(f"ratio OMPL / mimic RRT*: 10k iterations {o[2] / m[2]:.2f}, "
          f"length {o[1] / m[1]:.4f}")


if __name__ == "__main__":
    main()
