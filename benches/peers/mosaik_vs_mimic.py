"""Per-step wall time of the same two-unit trivial system under mosaik 3 and mimic,
measured in one run of this script.

    scripts/bench-mosaik.sh            (makes .venv-mosaik with Python 3.12 and mosaik 3.7.1)

The mosaik side: two in-process time-based simulators, A.y -> B.u, each step adds one.
The mimic side: `mimic run benches/peers/two_units.toml --json` (two `delay` units, the
same chain), wall time from the run summary, so process start-up is excluded.
"""

import json
import subprocess
import sys
import time
from pathlib import Path

import mosaik
import mosaik_api_v3

REPO = Path(__file__).resolve().parents[2]
STEPS_MOSAIK = 20_000

META = {
    "type": "time-based",
    "models": {"Trivial": {"public": True, "params": [], "attrs": ["u", "y"]}},
}


class Trivial(mosaik_api_v3.Simulator):
    def __init__(self):
        super().__init__(META)
        self.u = 0.0
        self.y = 0.0

    def init(self, sid, time_resolution=1.0):
        return self.meta

    def create(self, num, model):
        return [{"eid": "m0", "type": model}]

    def step(self, time, inputs, max_advance):
        for attrs in inputs.values():
            for values in attrs.get("u", {}).values():
                self.u = values
        self.y = self.u + 1.0
        return time + 1

    def get_data(self, outputs):
        return {eid: {a: getattr(self, a) for a in attrs} for eid, attrs in outputs.items()}


def mosaik_per_step(steps: int) -> float:
    config = {"A": {"python": "__main__:Trivial"}, "B": {"python": "__main__:Trivial"}}
    world = mosaik.World(config, debug=False)
    a = world.start("A").Trivial()
    b = world.start("B").Trivial()
    world.connect(a, b, ("y", "u"))
    t0 = time.perf_counter()
    world.run(until=steps, print_progress=False)
    return (time.perf_counter() - t0) / steps


def mimic_per_step() -> float:
    binary = REPO / "target" / "release" / "mimic"
    out = subprocess.run(
        [binary, "run", REPO / "benches/peers/two_units.toml", "--json", "--quiet", "--out", "/tmp/mimic-two-units"],
        capture_output=True, text=True, check=True,
    )
    s = json.loads(out.stdout)
    return s["wall_seconds"] / s["steps"]


def main():
    m = mosaik_per_step(STEPS_MOSAIK)
    runs = [mimic_per_step() for _ in range(5)]
    r = sorted(runs)[len(runs) // 2]
    print(f"mosaik {mosaik.__version__} (Python {sys.version.split()[0]}), 2 units in-process: {m * 1e6:.1f} us per step")
    print(f"mimic (release), 2 units in-process: {r * 1e9:.0f} ns per step (median of 5 runs of 100000 steps)")
    print(f"ratio mosaik / mimic: {m / r:.0f}x")


if __name__ == "__main__":
    main()
