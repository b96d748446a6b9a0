"""The pymunk pool table: the thesis' cloth laws on its 2D bodies, contacts, pockets, errors."""

import math

import numpy as np
import pytest

from mimic_sims.pool_pymunk import MASS, N_BALLS, RADIUS, PoolError, PymunkTable, mu_roll, mu_slide, rack


def only(*balls):
    pos = np.zeros((N_BALLS, 2))
    on = np.zeros(N_BALLS, bool)
    for i, p in enumerate(balls):
        pos[i], on[i] = p, True
    return pos, on


def reference_rest_distance(v0, h=1e-5):
    """Centre hit: slide (slip shrinks at 7/2 g mu_s) to 5/7 v0, then roll to rest; RK2 in 1D."""
    g = 9.81
    v, u, s = v0, v0, 0.0
    while u > 0:
        a = g * mu_slide(u)
        dt = min(h, u / (3.5 * a))
        s += v * dt - 0.5 * a * dt * dt
        v -= a * dt
        u -= 3.5 * a * dt
    while v > 0:
        a = g * mu_roll(v)
        dt = min(h, v / a)
        s += v * dt - 0.5 * a * dt * dt
        v -= a * dt
    return s


def test_centre_hit_rolls_to_rest_where_the_thesis_laws_say():
    t = PymunkTable()
    t.set_positions(*only((0.3, 0.635)))
    v0 = 0.5
    r = t.shoot(MASS * v0, 0.0)
    d = r.positions[0, 0] - 0.3
    ref = reference_rest_distance(v0)
    assert abs(d - ref) < 5e-3, (d, ref)
    assert abs(r.positions[0, 1] - 0.635) < 1e-9


def test_head_on_hit_passes_the_speed_per_e_bb():
    t = PymunkTable()
    t.set_positions(*only((0.5, 0.635), (0.5 + 2 * RADIUS + 0.3, 0.635)))
    seen = {}
    orig = t.space.step

    def step(dt):
        orig(dt)
        if "after" not in seen and abs(t.balls[1].velocity[0]) > 0:
            seen["after"] = (t.balls[0].velocity[0], t.balls[1].velocity[0])

    t.space.step = step
    r = t.shoot(MASS * 1.0, 0.0)
    c, o = seen["after"]
    assert abs(o / (c + o) - 0.5 * (1 + 0.95)) < 0.02
    assert r.first_hit == 1 and r.cushion_hits >= 1


def test_break_opens_the_rack_and_pockets_follow_the_mouth_lines():
    t = PymunkTable()
    t.set_positions(rack())
    r = t.shoot(1.6, 0.002)
    assert r.first_hit == 1
    moved = np.hypot(*(r.positions[1:] - rack()[1:]).T) > 0.1
    assert moved.sum() >= 8
    on = ~r.pocketed
    p = r.positions[on]
    assert np.all((p[:, 0] > RADIUS - 1e-3) & (p[:, 0] < 2.54 - RADIUS + 1e-3))
    t.set_positions(*only((1.27, 0.635)))
    r = t.shoot(0.3, -math.pi / 2)
    assert r.dropped == [0] and r.pocketed[0]


def test_bad_input_raises_pool_error_naming_the_culprit():
    t = PymunkTable()
    pos, on = only((1.0, 0.6), (1.0 + RADIUS, 0.6))
    with pytest.raises(PoolError, match="balls 0 and 1 overlap"):
        t.set_positions(pos, on)
    with pytest.raises(PoolError, match="ball 0 .* off the table"):
        t.set_positions(*only((3.0, 0.6)))
    t.set_positions(*only((1.0, 0.6)))
    with pytest.raises(PoolError, match="`psi` is not finite"):
        t.shoot(0.3, float("nan"))
    with pytest.raises(PoolError, match="impulse must be positive"):
        t.shoot(0.0, 0.0)
    with pytest.raises(PoolError, match="outside the ball"):
        t.shoot(0.3, 0.0, alpha=1.6)
    with pytest.raises(PoolError, match="shape"):
        t.set_positions(np.zeros((3, 2)))
    with pytest.raises(PoolError, match="dt"):
        PymunkTable(dt=0.0)
