"""`PoolTableUnit`: the pymunk pool table (`mimic_sims.pool_pymunk`) as a co-simulation unit
with exactly the variables of the Rust unit `pool_table` (engine/units/src/pool_table), so a
system file swaps the two simulators by changing one line::

    [[units]]
    name = "table"
    kind = "python"
    module = "mimic_adapters.pool_unit:PoolTableUnit"   # or: kind = "pool_table"
    parameters = { layout = "rack" }

A stroke is played whenever the input counter ``shoot`` changes; the shot is simulated to
rest inside that one step (fixed pymunk steps of ``dt``), and the outputs after the step show
the table at rest and the shot's events. ``place`` changes put the cue ball at ``cue_place``
(ball in hand), ``rerack`` changes rack the table again; in one step: rerack, place, shoot.
The variable list is in docs/pool-physics.md.

Parameters: ``layout`` ("rack" or "cue_only"), ``max_events`` (as the Rust unit), and the
pymunk-only ``dt`` (s, default 1e-3) and ``max_time`` (s, default 60).
"""
from __future__ import annotations

import math

import numpy as np
from mimic_sims.pool_pymunk import LENGTH, N_BALLS, WIDTH, PoolError, PymunkTable, rack

import mimic


def _layout(name: str) -> tuple[np.ndarray, np.ndarray]:
    if name == "rack":
        return rack(), np.ones(N_BALLS, bool)
    if name == "cue_only":
        pos = np.zeros((N_BALLS, 2))
        pos[0] = (0.25 * LENGTH, 0.5 * WIDTH)
        on = np.zeros(N_BALLS, bool)
        on[0] = True
        return pos, on
    raise PoolError(f"layout must be 'rack' or 'cue_only', got {name!r}")


def _mask(flags) -> int:
    return int(sum(1 << i for i, f in enumerate(flags) if f))


class PoolTableUnit(mimic.Unit):
    """pool table (pymunk): plays a stroke when `shoot` changes, outputs ball positions, pocketed flags and the shot's events"""

    can_get_and_set_state = False

    def __init__(self, layout: str = "rack", max_events: int = 20000, dt: float = 1e-3, max_time: float = 60.0):
        self.start_pos, self.start_on = _layout(layout)
        if isinstance(max_events, bool) or int(max_events) != max_events or max_events < 1:
            raise PoolError(f"max_events must be a positive integer, got {max_events!r}")
        self.max_events = int(max_events)
        self.table = PymunkTable(dt=dt, max_time=max_time)
        self.table.set_positions(self.start_pos, self.start_on)
        # inputs
        self.impulse, self.psi, self.alpha, self.beta, self.gamma = 0.5, 0.0, 0.0, 0.0, math.pi / 2
        self.shoot = self.place = self.rerack = 0
        self.cue_place = self.start_pos[0].copy()
        # locals
        self.seen_shoot = self.seen_place = self.seen_rerack = 0
        # outputs
        self.shots, self.first_hit, self.cushion_hits, self.dropped_mask, self.shot_events = 0, -1, 0, 0, 0
        self.rail_after_contact, self.shot_duration = False, 0.0
        self._publish()

    def describe(self) -> list[mimic.Variable]:
        f = dict(type="float")
        i = dict(type="int")
        return [
            mimic.input("impulse", 0.5, unit="N.s", description="stroke impulse |p|", **f),
            mimic.input("psi", 0.0, unit="rad", description="stroke direction on the table (0 = +x, counter-clockwise)", **f),
            mimic.input("alpha", 0.0, unit="rad", description="contact angle for side spin", **f),
            mimic.input("beta", 0.0, unit="rad", description="contact angle for top (+) / back (-) spin", **f),
            mimic.input("gamma", math.pi / 2, unit="rad", description="cue angle from the z axis (pi/2 = level)", **f),
            mimic.input("shoot", 0, description="a change plays the stroke", **i),
            mimic.input("cue_place", self.start_pos[0].copy(), shape=(2,), unit="m", description="cue-ball position for ball in hand", **f),
            mimic.input("place", 0, description="a change puts the cue ball at cue_place", **i),
            mimic.input("rerack", 0, description="a change racks the table again", **i),
            mimic.output("positions", self.positions.copy(), shape=(2 * N_BALLS,), unit="m", description="ball centres x0, y0, x1, y1, ... (pocketed: where they dropped)", **f),
            mimic.output("pocketed", self.pocketed.copy(), shape=(N_BALLS,), description="1.0 for a ball off the table", **f),
            mimic.output("motion", self.motion.copy(), shape=(N_BALLS,), description="0 stationary, 1 spinning, 2 sliding, 3 rolling, 4 pocketed", **f),
            mimic.output("pocketed_mask", self.pocketed_mask, description="bit i: ball i off the table", **i),
            mimic.output("shots", 0, description="strokes played", **i),
            mimic.output("first_hit", -1, description="first ball the cue ball touched in the last shot (-1: none)", **i),
            mimic.output("cushion_hits", 0, description="cushion contacts of all balls in the last shot", **i),
            mimic.output("dropped_mask", 0, description="bit i: ball i pocketed during the last shot", **i),
            mimic.output("rail_after_contact", False, type="bool", description="a ball touched a cushion after the first ball-ball contact"),
            mimic.output("shot_duration", 0.0, unit="s", description="time until the last shot rested", **f),
            mimic.output("shot_events", 0, description="events (contacts, pockets) of the last shot", **i),
            mimic.local("seen_shoot", 0, description="last counter value acted on", **i),
            mimic.local("seen_place", 0, description="last counter value acted on", **i),
            mimic.local("seen_rerack", 0, description="last counter value acted on", **i),
        ]

    def _publish(self) -> None:
        t = self.table
        self.positions = t.pos.reshape(-1).astype(float).copy()
        self.pocketed = (~t.on_table).astype(float)
        self.motion = np.where(t.on_table, 0.0, 4.0)
        self.pocketed_mask = _mask(~t.on_table)

    def do_step(self, t: float, dt: float) -> None:
        table = self.table
        if int(self.rerack) != self.seen_rerack:
            self.seen_rerack = int(self.rerack)
            table.set_positions(self.start_pos, self.start_on)
        if int(self.place) != self.seen_place:
            self.seen_place = int(self.place)
            pos, on = table.pos.copy(), table.on_table.copy()
            pos[0], on[0] = np.asarray(self.cue_place, dtype=float), True
            try:
                table.set_positions(pos, on)
            except PoolError as e:
                raise PoolError(f"pool table: cannot place the cue ball: {e}") from e
        if int(self.shoot) != self.seen_shoot:
            self.seen_shoot = int(self.shoot)
            r = table.shoot(float(self.impulse), float(self.psi), float(self.alpha), float(self.beta),
                            float(self.gamma), max_events=self.max_events)
            self.shots += 1
            self.first_hit, self.cushion_hits = int(r.first_hit), int(r.cushion_hits)
            self.dropped_mask = _mask(i in r.dropped for i in range(N_BALLS))
            self.rail_after_contact, self.shot_duration, self.shot_events = bool(r.rail_after_contact), float(r.duration), int(r.events)
        self._publish()
