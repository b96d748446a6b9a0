"""Seeded throws for the volleyball scenario (thesis Sec. 2.10.1) on the tilted air-hockey table.

Frame: the table frame of `scene_airhockey.xml` (x along the long side, y up the slope, the
robot's base at the origin, the net on x = -0.4). In the table plane the puck flies on the
parabola of thesis eq. (A.1),

    x(t) = x0 + vx0 t,    y(t) = y0 + vy0 t - g t^2 / 2,    g = 9.81 sin(15 deg).

A throw starts in the human's half and is aimed at a point on the robot's hit circle
(radius `rc` around the base) reached after a flight time `T`:

    vx0 = (xt - x0) / T,  vy0 = (yt - y0 + g T^2 / 2) / T.

Every `unreachable_every`-th throw is a "smash": a flat throw that arrives after `smash_time`
seconds, faster than the tracker (80 ms) plus the shortest hitting motion allow, so the
planner must answer "no hit". Pure numpy: no MuJoCo, no co-simulation.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: in-plane gravity of the 15 degree table (scene_airhockey.xml), m/s^2
G_PLANE = 9.81 * math.sin(math.radians(15.0))
#: table of the scene, table frame: x in [X_MIN, X_MAX], y in [Y_MIN, Y_MAX]
X_MIN, X_MAX, Y_MIN, Y_MAX = -1.2, 0.4, -0.05, 0.75
#: the net stands on x = X_NET from the lower edge up to y = NET_TOP
X_NET, NET_TOP = -0.4, 0.20
#: puck radius
PUCK_R = 0.032


class ThrowError(ValueError):
    """Bad throw-generator configuration (names the parameter)."""


@dataclass(frozen=True)
class Throw:
    """One launch: start position and velocity in the table frame, and whether it was meant
    to be reachable."""
    x0: float
    y0: float
    vx0: float
    vy0: float
    reachable: bool

    def position(self, t: float) -> tuple[float, float]:
        """Puck centre after `t` seconds of free flight (A.1)."""
        return self.x0 + self.vx0 * t, self.y0 + self.vy0 * t - 0.5 * G_PLANE * t * t

    def height_at(self, x: float) -> float | None:
        """y when the flight crosses `x`, or None if it never does."""
        if self.vx0 == 0.0:
            return None
        t = (x - self.x0) / self.vx0
        return None if t < 0 else self.position(t)[1]

    def apex(self) -> float:
        """Highest y of the flight."""
        t = max(self.vy0 / G_PLANE, 0.0)
        return self.position(t)[1]


class ThrowGenerator:
    """Random throws from a seed; the same seed gives the same sequence."""

    def __init__(self, seed: int = 1, rc: float = 0.5, angles=(70.0, 120.0), flight=(0.55, 0.8),
                 start_x=(-1.0, -0.7), start_y=(0.0, 0.25), unreachable_every: int = 10,
                 smash_time: float = 0.22, net_clearance: float = 0.05, top_clearance: float = 0.03):
        for name, (lo, hi) in (("angles", angles), ("flight", flight), ("start_x", start_x), ("start_y", start_y)):
            if not (math.isfinite(lo) and math.isfinite(hi) and lo <= hi):
                raise ThrowError(f"{name} must be a finite interval [lo, hi] with lo <= hi, got {(lo, hi)!r}")
        if not (0.0 < rc < 0.8):
            raise ThrowError(f"rc must be in (0, 0.8) m, got {rc!r}")
        if flight[0] <= 0.0 or smash_time <= 0.0:
            raise ThrowError("flight times and smash_time must be > 0")
        if isinstance(unreachable_every, bool) or int(unreachable_every) != unreachable_every or unreachable_every < 0:
            raise ThrowError(f"unreachable_every must be an integer >= 0 (0: never), got {unreachable_every!r}")
        self.rng = np.random.default_rng(int(seed))
        self.rc, self.angles, self.flight = float(rc), tuple(angles), tuple(flight)
        self.start_x, self.start_y = tuple(start_x), tuple(start_y)
        self.unreachable_every = int(unreachable_every)
        self.smash_time = float(smash_time)
        self.net_clearance, self.top_clearance = float(net_clearance), float(top_clearance)
        self.count = 0

    def _valid(self, th: Throw) -> bool:
        y_net = th.height_at(X_NET)
        return (y_net is not None and th.vx0 > 0.0
                and y_net > NET_TOP + PUCK_R + self.net_clearance
                and th.apex() < Y_MAX - PUCK_R - self.top_clearance)

    def next(self) -> Throw:
        """The next throw (rejection sampling, at most 1000 draws)."""
        self.count += 1
        smash = self.unreachable_every > 0 and self.count % self.unreachable_every == 0
        for _ in range(1000):
            x0 = self.rng.uniform(*self.start_x)
            y0 = self.rng.uniform(*self.start_y)
            a = math.radians(self.rng.uniform(*self.angles))
            T = self.smash_time if smash else self.rng.uniform(*self.flight)
            xt, yt = self.rc * math.cos(a), self.rc * math.sin(a)
            th = Throw(x0, y0, (xt - x0) / T, (yt - y0 + 0.5 * G_PLANE * T * T) / T, not smash)
            if self._valid(th):
                return th
        raise ThrowError("no valid throw in 1000 draws: the start/target intervals cannot clear the net "
                         "below the top rail; widen start_y or flight")
