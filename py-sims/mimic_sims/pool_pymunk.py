"""A pool table in pymunk (2D rigid bodies), the second simulator beside the Rust
`ThesisPhysics` (engine/pool): same table, same coordinates, same stroke parameters.

    from mimic_sims.pool_pymunk import PymunkTable, rack
    table = PymunkTable()
    table.set_positions(rack())
    result = table.shoot(impulse=1.5, psi=0.0)
    result.positions, result.pocketed, result.first_hit

Geometry (as engine/pool/src/rails.rs): cushion noses on the rectangle [0, 2.54] x [0, 1.27],
static segments with gaps at the six pockets (corner gaps corner_mouth / sqrt 2 along both
rails, side gaps side_mouth), a ball drops when its centre crosses a mouth line.

What pymunk can and cannot do here: it knows circles moving in a plane, so there is no spin.
We keep one extra 2D vector per ball, the *rolling velocity* ``w = r_B (omega_y, -omega_x)``
the spin would give, and apply the thesis' cloth friction ourselves every step: while the
contact point slips (``u = v - w != 0``) the sliding friction ``g (lambda_sa + lambda_sr |u|)``
acts against ``u`` on the centre and, through the torque, ``5/2`` as much on ``w`` (so a
centre hit ends rolling at 5/7 of its speed); once rolling (``u = 0``), the rolling
friction ``g (lambda_ra + lambda_rr |v|)`` slows ``v = w``. pymunk resolves the contacts:
ball-ball with restitution e_bb = 0.95 and no friction (no throw, no spin transfer),
ball-cushion with a constant restitution (0.80: the mean of the thesis' e_bc plane times
its delta_v over the usual range is lower; pymunk has one number per contact pair), after
which the ball rolls (the thesis' cushion assumption). Side spin (alpha) and the spin decay
(C.1) have no effect: there is nothing for them to act on. The stroke gives
``v = |p|/m sin(gamma)`` and the rolling velocity ``w = 5/2 v sin(beta)`` of the thesis'
stroke equations. Fixed step (default 1 ms), simulated until every ball is below 2 mm/s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pymunk

from .errors import SimError

LENGTH, WIDTH = 2.54, 1.27
RADIUS, MASS = 0.028575, 0.17
CORNER_MOUTH, SIDE_MOUTH = 0.116, 0.129
G = 9.81
N_BALLS = 16
RACK_GAP = 1e-4
ROWS = [[1], [9, 2], [10, 8, 3], [11, 4, 12, 5], [6, 13, 14, 7, 15]]
# Mouth lines n . x = c, n towards the table (as engine/pool/src/rails.rs).
_H = math.sqrt(0.5)
_D = CORNER_MOUTH * _H
_S = 0.5 * SIDE_MOUTH
MOUTHS = [
    ((_H, _H), _H * _D, None),
    ((0.0, 1.0), 0.0, (0.5 * LENGTH - _S, 0.5 * LENGTH + _S)),
    ((-_H, _H), _H * (_D - LENGTH), None),
    ((-_H, -_H), _H * (_D - LENGTH - WIDTH), None),
    ((0.0, -1.0), -WIDTH, (0.5 * LENGTH - _S, 0.5 * LENGTH + _S)),
    ((_H, -_H), _H * (_D - WIDTH), None),
]
_BALL, _CUSHION = 1, 2


class PoolError(SimError, ValueError):
    """Bad table state or stroke (the pymunk twin of the Rust `PoolError`)."""


def rack(cue=(0.2 * LENGTH, 0.5 * WIDTH)) -> np.ndarray:
    """The standard 8-ball rack of `TableState::rack` as a (16, 2) array."""
    pos = np.zeros((N_BALLS, 2))
    pos[0] = cue
    d = 2 * RADIUS + RACK_GAP
    dx = d * math.sqrt(3) / 2
    for row, ids in enumerate(ROWS):
        for k, i in enumerate(ids):
            pos[i] = (0.75 * LENGTH + row * dx, 0.5 * WIDTH + (k - 0.5 * row) * d)
    return pos


def mu_roll(v: float) -> float:
    """Thesis rolling coefficient (App. C): 0.0011 + 0.1350 v below 0.0473 m/s, else 0.0075 - 0.0004 v."""
    return 0.0011 + 0.1350 * v if v <= 0.0473 else 0.0075 - 0.0004 * v


def mu_slide(u: float) -> float:
    """Thesis sliding coefficient: 0.2014 + 0.4763 u below 0.0672 m/s, else 0.2322 + 0.0180 u."""
    return 0.2014 + 0.4763 * u if u <= 0.0672 else 0.2322 + 0.0180 * u


@dataclass
class ShotResult:
    """The table at rest after a shot and what happened."""

    positions: np.ndarray  # (16, 2)
    pocketed: np.ndarray  # (16,) bool
    first_hit: int  # -1: none
    cushion_hits: int
    dropped: list[int] = field(default_factory=list)
    rail_after_contact: bool = False
    duration: float = 0.0
    events: int = 0


class PymunkTable:
    """16 balls on a 9-ft table in a pymunk space."""

    def __init__(self, dt: float = 1e-3, max_time: float = 60.0, e_cushion: float = 0.80, e_ball: float = 0.95):
        if not (math.isfinite(dt) and 0 < dt <= 0.01):
            raise PoolError(f"dt must be in (0, 0.01] s, got {dt!r}")
        if not (math.isfinite(max_time) and max_time > 0):
            raise PoolError(f"max_time must be > 0 s, got {max_time!r}")
        self.dt, self.max_time = float(dt), float(max_time)
        self.space = pymunk.Space()
        self.space.gravity = (0.0, 0.0)
        self.balls: list[pymunk.Body] = []
        for i in range(N_BALLS):
            body = pymunk.Body(MASS, pymunk.moment_for_circle(MASS, 0, RADIUS))
            shape = pymunk.Circle(body, RADIUS)
            shape.elasticity, shape.friction, shape.collision_type = math.sqrt(e_ball), 0.0, _BALL
            shape.ball_id = i
            self.balls.append(body)
        static = self.space.static_body
        for a, b in self._cushion_segments():
            seg = pymunk.Segment(static, a, b, 0.0)
            seg.elasticity, seg.friction, seg.collision_type = e_cushion / math.sqrt(e_ball), 0.0, _CUSHION
            self.space.add(seg)
        self.on_table = np.zeros(N_BALLS, bool)
        self.pos = np.zeros((N_BALLS, 2))
        self.w = np.zeros((N_BALLS, 2))  # rolling velocity r_B (omega_y, -omega_x)
        self._events: list[tuple[str, int, int]] = []
        self.space.on_collision(_BALL, _BALL, begin=self._ball_ball)
        self.space.on_collision(_BALL, _CUSHION, begin=self._ball_cushion, separate=self._cushion_off)

    @staticmethod
    def _cushion_segments():
        """Cushion noses with the pocket gaps (segment ends act as the jaws)."""
        l, w, d, s = LENGTH, WIDTH, _D, _S
        segs = [
            ((d, 0), (0.5 * l - s, 0)), ((0.5 * l + s, 0), (l - d, 0)),
            ((d, w), (0.5 * l - s, w)), ((0.5 * l + s, w), (l - d, w)),
            ((0, d), (0, w - d)), ((l, d), (l, w - d)),
        ]
        return segs

    # -- contact bookkeeping -------------------------------------------------------------
    def _ball_ball(self, arbiter, space, data):
        a, b = (s.ball_id for s in arbiter.shapes)
        self._events.append(("ball", min(a, b), max(a, b)))

    def _ball_cushion(self, arbiter, space, data):
        self._events.append(("cushion", arbiter.shapes[0].ball_id, -1))

    def _cushion_off(self, arbiter, space, data):
        i = arbiter.shapes[0].ball_id
        self.w[i] = self.balls[i].velocity  # the thesis' cushion model: rolling afterwards

    # -- state ---------------------------------------------------------------------------
    def set_positions(self, positions, on_table=None) -> None:
        """Puts the balls at rest at ``positions`` (16, 2); ``on_table`` (16,) bools (default all)."""
        p = np.asarray(positions, dtype=float)
        if p.shape != (N_BALLS, 2):
            raise PoolError(f"positions must have shape (16, 2), got {p.shape}")
        on = np.ones(N_BALLS, bool) if on_table is None else np.asarray(on_table, bool)
        if on.shape != (N_BALLS,):
            raise PoolError(f"on_table must have shape (16,), got {on.shape}")
        if not on[0]:
            raise PoolError("the cue ball is not on the table")
        for i in np.flatnonzero(on):
            x, y = p[i]
            if not (math.isfinite(x) and math.isfinite(y)):
                raise PoolError(f"ball {i} has a non-finite position ({x}, {y})")
            tol = 1e-9
            if not (RADIUS - tol <= x <= LENGTH - RADIUS + tol and RADIUS - tol <= y <= WIDTH - RADIUS + tol):
                raise PoolError(f"ball {i} at ({x:.4f}, {y:.4f}) m is off the table")
        idx = np.flatnonzero(on)
        for k, i in enumerate(idx):
            for j in idx[k + 1:]:
                depth = 2 * RADIUS - float(np.hypot(*(p[i] - p[j])))
                if depth > 1e-9:
                    raise PoolError(f"balls {i} and {j} overlap by {depth:.3e} m")
        for i, body in enumerate(self.balls):
            if body in self.space.bodies:
                self.space.remove(body, *body.shapes)
            body.position, body.velocity = tuple(p[i]), (0.0, 0.0)
            if on[i]:
                self.space.add(body, *body.shapes)
        self.pos, self.on_table, self.w = p.copy(), on.copy(), np.zeros((N_BALLS, 2))

    # -- one shot ------------------------------------------------------------------------
    def shoot(self, impulse: float, psi: float, alpha: float = 0.0, beta: float = 0.0,
              gamma: float = math.pi / 2, max_events: int = 20000) -> ShotResult:
        """Strikes the cue ball and simulates until every ball rests."""
        for name, v in (("impulse", impulse), ("psi", psi), ("alpha", alpha), ("beta", beta), ("gamma", gamma)):
            if not math.isfinite(v):
                raise PoolError(f"stroke parameter `{name}` is not finite ({v})")
        if impulse <= 0:
            raise PoolError(f"stroke impulse must be positive, got {impulse} N s")
        if abs(alpha) >= math.pi / 2 or abs(beta) >= math.pi / 2:
            raise PoolError(f"cue offset ({alpha}, {beta}) lies outside the ball")
        if not (0 < gamma <= math.pi / 2):
            raise PoolError(f"stroke parameter `gamma` = {gamma} is outside [0, {math.pi / 2}]")
        if not self.on_table[0]:
            raise PoolError("the cue ball is not on the table")
        v0 = impulse / MASS * math.sin(gamma)
        if v0 > 12.0:
            raise PoolError(f"stroke parameter `impulse` = {impulse} gives {v0:.1f} m/s, above 12 m/s")
        d = np.array([math.cos(psi), math.sin(psi)])
        cue = self.balls[0]
        cue.velocity = tuple(v0 * d)
        self.w[0] = 2.5 * v0 * math.sin(beta) * d
        self._events = []
        t, dropped = 0.0, []
        while True:
            self._friction()
            self.space.step(self.dt)
            t += self.dt
            dropped += self._pockets(t)
            if len(self._events) > max_events:
                raise PoolError(f"shot did not settle within {max_events} events")
            if self._at_rest() or t > self.max_time:
                break
        for i, body in enumerate(self.balls):
            body.velocity = (0.0, 0.0)
            if self.on_table[i]:
                self.pos[i] = body.position
        self.w[:] = 0.0
        first = next((b if a == 0 else a for kind, a, b in self._events if kind == "ball" and 0 in (a, b)), -1)
        contact = False
        rail = False
        for kind, _, _ in self._events:
            contact |= kind == "ball"
            if kind == "cushion" and contact:
                rail = True
                break
        return ShotResult(
            positions=self.pos.copy(),
            pocketed=~self.on_table,
            first_hit=first,
            cushion_hits=sum(1 for e in self._events if e[0] == "cushion"),
            dropped=dropped,
            rail_after_contact=rail,
            duration=t,
            events=len(self._events) + len(dropped),
        )

    def _friction(self) -> None:
        """Cloth friction over one step (thesis App. C laws on v and the rolling velocity w)."""
        h = self.dt
        w = self.w
        for i in range(N_BALLS):
            if not self.on_table[i]:
                continue
            body = self.balls[i]
            vx, vy = body.velocity
            ux, uy = vx - w[i, 0], vy - w[i, 1]
            us = math.hypot(ux, uy)
            if us > 1e-6:
                a = G * mu_slide(us)
                # The slip shrinks at 7/2 a: do not overshoot zero within the step.
                k = a * h * min(1.0, us / (3.5 * a * h)) / us
                dvx, dvy = -k * ux, -k * uy
                vx, vy = vx + dvx, vy + dvy
                w[i, 0] -= 2.5 * dvx
                w[i, 1] -= 2.5 * dvy
            else:
                s = math.hypot(vx, vy)
                if s > 0.0:
                    f = max(0.0, s - G * mu_roll(s) * h) / s
                    vx, vy = vx * f, vy * f
                w[i, 0], w[i, 1] = vx, vy
            body.velocity = (vx, vy)

    def _pockets(self, t: float) -> list[int]:
        out = []
        for i in np.flatnonzero(self.on_table):
            x, y = self.balls[i].position
            for (nx, ny), c, gap in MOUTHS:
                if nx * x + ny * y - c < 0 and (gap is None or gap[0] <= x <= gap[1]):
                    self.on_table[i] = False
                    self.pos[i] = (x, y)
                    body = self.balls[i]
                    self.space.remove(body, *body.shapes)
                    out.append(int(i))
                    break
        return out

    def _at_rest(self) -> bool:
        return all(
            abs(b.velocity[0]) + abs(b.velocity[1]) < 2e-3 for i, b in enumerate(self.balls) if self.on_table[i]
        )
