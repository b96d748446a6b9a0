"""`AirhockeyUnit`: the volleyball table of thesis Sec. 2.10.1 with a MuJoCo-side thrower.

A `MujocoUnit` over `scene_airhockey.xml` (planar 3-DOF arm with a plate, tilted air-hockey
table, net, puck) that also launches the puck: at ``first`` seconds and then every ``period``
seconds it puts the puck at the start of the next seeded throw
(`mimic_sims.airhockey_throws.ThrowGenerator`) with that throw's velocity::

    [[units]]
    name = "table"
    kind = "python"
    module = "mimic_adapters.airhockey_unit:AirhockeyUnit"
    parameters = { q_rest = [-0.14, 1.83, 1.45], seed = 7, period = 2.4, first = 0.2 }

Parameters, besides those of `MujocoUnit` (``model`` defaults to "airhockey", ``sites`` to
["p3_ee", "puck_center"], ``contacts`` to [["puck_geom", "p3_plate"], ["puck_geom", "net"]]):

* ``q_rest`` (3,): the arm's start configuration (also its initial servo targets).
* ``seed``, ``period``, ``first``: the throw sequence and its timing.
* ``flight``, ``start_x``, ``start_y``, ``land_x``, ``net_clearance``: passed to
  `ThrowGenerator` (legal serves over the whole human half, landing anywhere on the robot's
  baseline; nothing aims at the robot).
* ``v_max`` [7 rad/s], ``latency`` [0.08 s]: passed to `ArmReach`, which judges every throw's
  reachability from the arm's model and timing, independently of any planner.

Extra outputs: ``throw`` (6,) = [id, x0, y0, vx0, vy0, reachable] of the latest launch (id 0:
none yet; reachable 1.0 if `ArmReach` finds a point of the flight the plate can meet in
time), ``puck_xy`` (2,) and ``puck_vxy`` (2,): the puck's centre and velocity in the table
plane. The throws are drawn and judged at setup (one per period up to the stop time), so
save/restore only has to keep the index.
"""
from __future__ import annotations

import math
from typing import Any, Sequence

import mujoco
import numpy as np
from mimic_sims.airhockey_throws import ArmReach, ThrowError, ThrowGenerator

import mimic

from .mujoco_unit import MujocoUnit, MujocoUnitError

#: puck centre height on the table (half its 12 mm height)
_PUCK_Z = 0.006


class AirhockeyUnit(MujocoUnit):
    """the volleyball table: MuJoCo arm + puck, with a seeded thrower"""

    def __init__(self, model: str = "airhockey", q_rest: Sequence[float] = (-0.1356, 1.828, 1.449),
                 seed: int = 1, period: float = 2.4, first: float = 0.2,
                 flight: Sequence[float] = (0.3, 1.4), start_x: Sequence[float] | None = None,
                 start_y: Sequence[float] | None = None, land_x: Sequence[float] | None = None,
                 net_clearance: float = 0.01, v_max: float = 7.0, latency: float = 0.08,
                 sites: Sequence[str] = ("p3_ee", "puck_center"),
                 contacts: Sequence[Sequence[str]] = (("puck_geom", "p3_plate"), ("puck_geom", "net")),
                 **kwargs: Any):
        if not (math.isfinite(period) and period > 0.0 and math.isfinite(first) and first >= 0.0):
            raise MujocoUnitError(f"period must be > 0 and first >= 0 seconds, got period={period!r}, first={first!r}")
        self.period, self.first = float(period), float(first)
        self._gen_args = dict(seed=seed, flight=tuple(flight), net_clearance=net_clearance)
        for k, v in (("start_x", start_x), ("start_y", start_y), ("land_x", land_x)):
            if v is not None:
                self._gen_args[k] = tuple(v)
        try:
            ThrowGenerator(**self._gen_args)  # validate now, draw at setup
        except ThrowError as e:
            raise MujocoUnitError(str(e)) from None
        if not (math.isfinite(v_max) and v_max > 0.0 and math.isfinite(latency) and latency >= 0.0):
            raise MujocoUnitError(f"v_max must be > 0 rad/s and latency >= 0 s, got v_max={v_max!r}, latency={latency!r}")
        self._reach_args = dict(v_max=float(v_max), latency=float(latency))
        super().__init__(model=model, sites=sites, contacts=contacts, **kwargs)
        m = self.m
        self._puck_q = int(m.jnt_qposadr[m.joint("puck_free").id])
        self._puck_v = int(m.jnt_dofadr[m.joint("puck_free").id])
        self._arm_q = np.array([m.jnt_qposadr[m.joint(n).id] for n in ("p3_j1", "p3_j2", "p3_j3")])
        q_rest = np.asarray(q_rest, dtype=float)
        if q_rest.shape != (3,) or not np.all(np.isfinite(q_rest)):
            raise MujocoUnitError(f"q_rest must be 3 finite joint angles, got {q_rest!r}")
        self.q_rest = q_rest
        self.d.qpos[self._arm_q] = q_rest
        self.d.ctrl[:3] = q_rest
        self.d.qpos[self._puck_q:self._puck_q + 7] = [-0.8, 0.0, _PUCK_Z, 1, 0, 0, 0]  # parked
        mujoco.mj_forward(m, self.d)
        self.throws: list = []
        self.thrown = 0
        self._throw = np.zeros(6)

    def describe(self) -> list[mimic.Variable]:
        out = super().describe()
        out.append(mimic.output("throw", start=np.zeros(6), shape=(6,), description="latest launch: id, x0, y0, vx0, vy0, reachable"))
        out.append(mimic.output("puck_xy", start=self._puck_xy(), shape=(2,), unit="m", description="puck centre in the table plane"))
        out.append(mimic.output("puck_vxy", start=self._puck_vxy(), shape=(2,), unit="m/s", description="puck velocity in the table plane"))
        return out

    def _puck_xy(self) -> np.ndarray:
        return self.d.qpos[self._puck_q:self._puck_q + 2].copy()

    def _puck_vxy(self) -> np.ndarray:
        return self.d.qvel[self._puck_v:self._puck_v + 2].copy()

    def setup(self, start: float, stop: float | None) -> None:
        super().setup(start, stop)
        gen = ThrowGenerator(**self._gen_args)
        horizon = (stop if stop is not None else start + 100 * self.period) - start
        count = max(0, math.floor((horizon - self.first) / self.period) + 1)
        self.throws = [gen.next() for _ in range(count)]
        reach = ArmReach(q_rest=self.q_rest, model=self.path, **self._reach_args)
        self.reachable = [reach.judge(th)[0] for th in self.throws]
        self._start = float(start)

    def get(self, name: str) -> Any:
        if name == "throw":
            return self._throw.copy()
        if name == "puck_xy":
            return self._puck_xy()
        if name == "puck_vxy":
            return self._puck_vxy()
        return super().get(name)

    def _launch(self, k: int) -> None:
        th = self.throws[k]
        q, v = self._puck_q, self._puck_v
        self.d.qpos[q:q + 7] = [th.x0, th.y0, _PUCK_Z, 1, 0, 0, 0]
        self.d.qvel[v:v + 6] = [th.vx0, th.vy0, 0, 0, 0, 0]
        self._throw[:] = [k + 1, th.x0, th.y0, th.vx0, th.vy0, 1.0 if self.reachable[k] else 0.0]

    def do_step(self, t: float, dt: float) -> None:
        # launch at the first communication point at or after its time (to 1 us)
        while self.thrown < len(self.throws) and t - self._start + 1e-6 >= self.first + self.thrown * self.period:
            self._launch(self.thrown)
            self.thrown += 1
        return super().do_step(t, dt)

    def save_state(self) -> Any:
        return (super().save_state(), self.thrown, self._throw.copy())

    def restore_state(self, state: Any) -> None:
        base, self.thrown, throw = state
        self._throw[:] = throw
        super().restore_state(base)
