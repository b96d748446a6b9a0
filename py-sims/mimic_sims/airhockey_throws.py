"""Throws and their reachability for the volleyball scenario (thesis Sec. 2.10.1) on the
tilted air-hockey table.

Frame: the table frame of `scene_airhockey.xml` (x along the long side, y up the slope, the
robot's base at the origin, the net on x = -0.4). In the table plane the puck flies on the
parabola of thesis eq. (A.1),

    x(t) = x0 + vx0 t,    y(t) = y0 + vy0 t - g t^2 / 2,    g = 9.81 sin(15 deg).

**Throws** (:class:`ThrowGenerator`) play the human's side, not the robot's: the start is
drawn uniformly over the whole human half (every puck position in x in [-1.2, -0.4], y in
[-0.05, 0.75] less a puck radius), the landing point uniformly along the robot's whole
baseline (the puck touching the lower rail, x in [-0.4, 0.4] less a puck radius) and the time
to land uniformly in ``flight``; then

    vx0 = (x_land - x0) / T,   vy0 = (y_land - y0 + g T^2 / 2) / T.

A draw is kept when it is a legal serve: it crosses the net line above the net
(``net_clearance`` above net top + puck radius) and stays below the top rail. Nothing aims at
the robot or its hit circle: whether the robot can get there is judged separately.

**Reachability** (:class:`ArmReach`), independent of the planner: from the arm's model
(`scene_airhockey.xml`: link lengths, the plate and its site, joint ranges, actuator torque
limits, mass matrix) and its timing. A puck position p is *reachable at time t after the
launch* when some configuration q within the joint ranges puts a point of the plate's face
(the site's face, +-``face`` along its width) against the puck (plate site + R n(psi) + u
t(psi) = p, psi = q1 + q2 + q3, R the puck radius), the whole plate inside the robot's half
(x in [-0.4, 0.4], y in [-0.05, 0.75]), and the arm can move there from rest:

    t >= latency + max_i T_i(|q_i - q_rest_i|),
    T_i(d) = sqrt(2 d / a_i)              if d <= v^2 / (2 a_i)   (full acceleration)
           = d / v + v / (2 a_i)          otherwise               (then cruising at v),

(from rest, arriving at any speed: the plate hits through the puck) with the joint speed
limit v = ``v_max`` (thesis: 7 rad/s), the acceleration limit a_i =
tau_max,i / M_ii(q_rest) (each actuator's forcerange over the mass-matrix diagonal at rest:
117, 216, 556 rad/s^2 for planar3) and ``latency`` the tracker's 20 frames at 250 Hz (80 ms:
the thesis' delay before the motion is known). A throw is reachable when its flight, sampled
every ``dt`` from the launch until the puck lands (reaches the lower rail) or leaves the
robot's half, has such a point. This is a bound of the arm, not of a planner: it ignores the
coupling between joints, gravity, the servo's lag, the plate's orientation needed to return
the puck and its speed at the hit; a planner can return at most the reachable throws.
The map (the earliest time for every 1 cm cell of the half) is computed once per arm on a
joint grid of ``grid`` rad.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

#: in-plane gravity of the 15 degree table (scene_airhockey.xml), m/s^2
G_PLANE = 9.81 * math.sin(math.radians(15.0))
#: table of the scene, table frame: x in [X_MIN, X_MAX], y in [Y_MIN, Y_MAX]
X_MIN, X_MAX, Y_MIN, Y_MAX = -1.2, 0.4, -0.05, 0.75
#: the net stands on x = X_NET from the lower edge up to y = NET_TOP
X_NET, NET_TOP = -0.4, 0.20
#: puck radius
PUCK_R = 0.032
#: the puck centre when it touches the lower rail: a throw has landed
Y_FLOOR = Y_MIN + PUCK_R


class ThrowError(ValueError):
    """Bad throw-generator or reachability configuration (names the parameter)."""


@dataclass(frozen=True)
class Throw:
    """One launch: start position and velocity in the table frame."""
    x0: float
    y0: float
    vx0: float
    vy0: float

    def position(self, t):
        """Puck centre after `t` seconds of free flight (A.1); `t` may be an array."""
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

    def landing_time(self, y: float = Y_FLOOR) -> float:
        """When the centre comes down to `y` (the lower rail by default)."""
        a, b, c = -0.5 * G_PLANE, self.vy0, self.y0 - y
        disc = b * b - 4 * a * c
        return float((-b - math.sqrt(max(disc, 0.0))) / (2 * a))


def _interval(name: str, v) -> tuple[float, float]:
    try:
        lo, hi = (float(x) for x in v)
    except (TypeError, ValueError):
        raise ThrowError(f"{name} must be an interval [lo, hi], got {v!r}") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and lo <= hi):
        raise ThrowError(f"{name} must be a finite interval [lo, hi] with lo <= hi, got {(lo, hi)!r}")
    return lo, hi


class ThrowGenerator:
    """Random legal serves over the whole human half from a seed (module doc); the same seed
    gives the same sequence."""

    def __init__(self, seed: int = 1, flight=(0.3, 1.4), start_x=(X_MIN + PUCK_R, X_NET - PUCK_R),
                 start_y=(Y_MIN + PUCK_R, Y_MAX - PUCK_R), land_x=(X_NET + PUCK_R, X_MAX - PUCK_R),
                 net_clearance: float = 0.01, top_clearance: float = 0.0):
        self.flight = _interval("flight", flight)
        self.start_x, self.start_y = _interval("start_x", start_x), _interval("start_y", start_y)
        self.land_x = _interval("land_x", land_x)
        if self.flight[0] <= 0.0:
            raise ThrowError(f"flight times must be > 0 s, got {self.flight!r}")
        if not (X_MIN + PUCK_R - 1e-9 <= self.start_x[0] and self.start_x[1] <= X_NET - PUCK_R + 1e-9):
            raise ThrowError(f"start_x must lie in the human half [{X_MIN + PUCK_R:.3f}, {X_NET - PUCK_R:.3f}], got {self.start_x!r}")
        if not (Y_MIN + PUCK_R - 1e-9 <= self.start_y[0] and self.start_y[1] <= Y_MAX - PUCK_R + 1e-9):
            raise ThrowError(f"start_y must lie on the table [{Y_MIN + PUCK_R:.3f}, {Y_MAX - PUCK_R:.3f}], got {self.start_y!r}")
        if not (X_NET + PUCK_R - 1e-9 <= self.land_x[0] and self.land_x[1] <= X_MAX - PUCK_R + 1e-9):
            raise ThrowError(f"land_x must lie in the robot's half [{X_NET + PUCK_R:.3f}, {X_MAX - PUCK_R:.3f}], got {self.land_x!r}")
        self.rng = np.random.default_rng(int(seed))
        self.net_clearance, self.top_clearance = float(net_clearance), float(top_clearance)
        self.count = 0

    def legal(self, th: Throw) -> bool:
        """Over the net (with the clearance) and under the top rail."""
        y_net = th.height_at(X_NET)
        return (y_net is not None and th.vx0 > 0.0
                and y_net > NET_TOP + PUCK_R + self.net_clearance
                and th.apex() < Y_MAX - PUCK_R - self.top_clearance)

    def next(self) -> Throw:
        """The next throw (rejection sampling, at most 10000 draws)."""
        self.count += 1
        for _ in range(10000):
            x0, y0 = self.rng.uniform(*self.start_x), self.rng.uniform(*self.start_y)
            xl, T = self.rng.uniform(*self.land_x), self.rng.uniform(*self.flight)
            th = Throw(x0, y0, (xl - x0) / T, (Y_FLOOR - y0 + 0.5 * G_PLANE * T * T) / T)
            if self.legal(th):
                return th
        raise ThrowError("no legal throw in 10000 draws: the start, landing and flight intervals cannot "
                         "clear the net below the top rail; widen flight or start_y")


def _min_time(d: np.ndarray, v: float, a: float) -> np.ndarray:
    """Shortest time to move a joint by `d` from rest with |qd| <= v and |qdd| <= a, arriving
    at any speed (the plate hits through the puck): accelerate, then cruise at v."""
    d = np.abs(d)
    return np.where(d <= v * v / (2 * a), np.sqrt(2 * d / a), d / v + v / (2 * a))


class ArmReach:
    """Where and when the planar arm can put its plate against the puck (module doc).

    Args:
        q_rest: the arm's rest configuration (3,).
        v_max: joint speed limit, rad/s (thesis: 7).
        latency: s from the launch until the arm may move (tracker: 20 frames at 250 Hz).
        face: half the usable plate width, m (planar3's plate is 0.16 m wide).
        grid: joint-space sampling step, rad.
        model: the MJCF of the arm on the table (default: mimic_sims' "airhockey").
    """

    def __init__(self, q_rest: Sequence[float] = (-0.1356, 1.828, 1.449), v_max: float = 7.0,
                 latency: float = 0.08, face: float = 0.08, grid: float = 0.04, model=None, cell: float = 0.01):
        import mujoco

        from .models import model_path

        self.q_rest = np.asarray(q_rest, dtype=float)
        if self.q_rest.shape != (3,) or not np.all(np.isfinite(self.q_rest)):
            raise ThrowError(f"q_rest must be 3 finite joint angles, got {q_rest!r}")
        for name, val in (("v_max", v_max), ("grid", grid), ("cell", cell)):
            if not (math.isfinite(val) and val > 0):
                raise ThrowError(f"{name} must be > 0, got {val!r}")
        if not (math.isfinite(latency) and latency >= 0) or not (math.isfinite(face) and face >= 0):
            raise ThrowError(f"latency and face must be >= 0, got latency={latency!r}, face={face!r}")
        m = mujoco.MjModel.from_xml_path(str(model or model_path("airhockey")))
        d = mujoco.MjData(m)
        j = [m.joint(n).id for n in ("p3_j1", "p3_j2", "p3_j3")]
        qa = [int(m.jnt_qposadr[i]) for i in j]
        va = [int(m.jnt_dofadr[i]) for i in j]
        self.range = np.array([m.jnt_range[i] for i in j])
        self.links = (float(m.body("p3_link2").pos[0]), float(m.body("p3_link3").pos[0]), float(m.site("p3_ee").pos[0]))
        self.base = np.array(m.body("p3_base").pos[:2], dtype=float)
        self.plate_half = float(m.geom("p3_plate").size[1])
        self.puck_r = float(m.geom("puck_geom").size[0])
        d.qpos[qa] = self.q_rest
        mujoco.mj_forward(m, d)
        M = np.zeros((m.nv, m.nv))
        mujoco.mj_fullM(m, d, M)
        tau = np.array([m.actuator_forcerange[m.actuator(n).id][1] for n in ("p3_a1", "p3_a2", "p3_a3")])
        self.a_max = tau / np.array([M[i, i] for i in va])
        self.v_max, self.latency, self.face, self.cell = float(v_max), float(latency), float(face), float(cell)
        # rest pose check against MuJoCo's own forward kinematics
        s, _ = self.site(self.q_rest[None, :])
        if np.linalg.norm(s[0] - d.site(m.site("p3_ee").id).xpos[:2]) > 1e-9:
            raise ThrowError("ArmReach: the planar forward kinematics disagree with MuJoCo's site position")
        self._build(float(grid))

    def site(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Plate site (n, 2) and plate normal angle psi (n,) of configurations (n, 3)."""
        l1, l2, l3 = self.links
        a1, a2, a3 = q[:, 0], q[:, 0] + q[:, 1], q[:, 0] + q[:, 1] + q[:, 2]
        x = self.base[0] + l1 * np.cos(a1) + l2 * np.cos(a2) + l3 * np.cos(a3)
        y = self.base[1] + l1 * np.sin(a1) + l2 * np.sin(a2) + l3 * np.sin(a3)
        return np.column_stack([x, y]), a3

    def move_time(self, q: np.ndarray) -> np.ndarray:
        """Earliest time after the launch the arm can be at configurations (n, 3)."""
        t = np.stack([_min_time(q[:, i] - self.q_rest[i], self.v_max, self.a_max[i]) for i in range(3)], axis=1)
        return self.latency + t.max(axis=1)

    def _build(self, grid: float) -> None:
        axes = [np.arange(lo, hi + 1e-12, grid) for lo, hi in self.range]
        q = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
        s, psi = self.site(q)
        n = np.column_stack([np.cos(psi), np.sin(psi)])
        tg = np.column_stack([-np.sin(psi), np.cos(psi)])
        # the whole plate (its four corners: width +-plate_half, thickness behind the site) inside the half
        inside = np.ones(len(q), bool)
        for w in (-self.plate_half, self.plate_half):
            for back in (0.0, -0.02):
                c = s + w * tg + back * n
                inside &= (c[:, 0] >= X_NET) & (c[:, 0] <= X_MAX) & (c[:, 1] >= Y_MIN) & (c[:, 1] <= Y_MAX)
        q, s, n, tg = q[inside], s[inside], n[inside], tg[inside]
        t = self.move_time(q)
        self.x0, self.y0 = X_NET, Y_MIN
        nx, ny = int(math.ceil((X_MAX - X_NET) / self.cell)), int(math.ceil((Y_MAX - Y_MIN) / self.cell))
        best = np.full(nx * ny, np.inf)
        for u in np.linspace(-self.face, self.face, 5) if self.face > 0 else [0.0]:
            p = s + self.puck_r * n + u * tg
            ix = np.floor((p[:, 0] - self.x0) / self.cell).astype(int)
            iy = np.floor((p[:, 1] - self.y0) / self.cell).astype(int)
            ok = (ix >= 0) & (ix < nx) & (iy >= 0) & (iy < ny)
            np.minimum.at(best, ix[ok] * ny + iy[ok], t[ok])
        self.t_map = best.reshape(nx, ny)

    def earliest(self, x, y) -> np.ndarray:
        """Earliest time after the launch at which the plate can touch a puck centred at (x, y)
        (inf where it cannot at all)."""
        x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        ix = np.floor((x - self.x0) / self.cell).astype(int)
        iy = np.floor((y - self.y0) / self.cell).astype(int)
        ok = (ix >= 0) & (ix < self.t_map.shape[0]) & (iy >= 0) & (iy < self.t_map.shape[1])
        out = np.full(np.shape(x), np.inf)
        out[ok] = self.t_map[ix[ok], iy[ok]]
        return out

    def judge(self, th: Throw, dt: float = 0.002) -> tuple[bool, float]:
        """(reachable, earliest time after the launch at which the plate can meet the puck; nan
        if never) over the flight until it lands or leaves the robot's half."""
        t = np.arange(0.0, th.landing_time() + 1e-12, dt)
        x, y = th.position(t)
        live = (x >= X_NET) & (x <= X_MAX - self.puck_r) & (y >= Y_FLOOR)
        ok = live & (self.earliest(x, y) <= t)
        return (True, float(t[np.argmax(ok)])) if ok.any() else (False, float("nan"))
