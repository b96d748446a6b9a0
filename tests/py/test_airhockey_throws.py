"""The volleyball throws (issue 20): legal serves over the whole human half, not aimed at the
robot, and `ArmReach`, the arm's reachability judged from its model and timing, independent
of the planner."""

import math

import numpy as np
import pytest
from mimic_sims.airhockey_throws import (G_PLANE, NET_TOP, PUCK_R, X_MAX, X_MIN, X_NET, Y_FLOOR, Y_MAX, Y_MIN,
                                         ArmReach, Throw, ThrowError, ThrowGenerator)

REST = (-0.1356, 1.828, 1.449)


@pytest.fixture(scope="module")
def reach():
    return ArmReach(q_rest=REST)


def test_throws_cover_the_human_half_and_land_in_the_robots_half():
    g = ThrowGenerator(seed=3)
    ths = [g.next() for _ in range(400)]
    x0, y0 = np.array([t.x0 for t in ths]), np.array([t.y0 for t in ths])
    assert x0.min() >= X_MIN + PUCK_R and x0.max() <= X_NET - PUCK_R
    # spread over the whole half: every quarter of its length and height has starts
    for lo, hi in zip(np.linspace(X_MIN + PUCK_R, X_NET - PUCK_R, 5)[:-1], np.linspace(X_MIN + PUCK_R, X_NET - PUCK_R, 5)[1:]):
        assert ((x0 >= lo) & (x0 < hi)).sum() > 30
    for lo, hi in zip(np.linspace(Y_MIN + PUCK_R, Y_MAX - PUCK_R, 5)[:-1], np.linspace(Y_MIN + PUCK_R, Y_MAX - PUCK_R, 5)[1:]):
        assert ((y0 >= lo) & (y0 < hi)).sum() > 20
    land = []
    for t in ths:
        assert t.height_at(X_NET) > NET_TOP + PUCK_R, "over the net"
        assert t.apex() < Y_MAX - PUCK_R, "below the top rail"
        tl = t.landing_time()
        x, y = t.position(tl)
        assert abs(y - Y_FLOOR) < 1e-9 and X_NET + PUCK_R - 1e-9 <= x <= X_MAX - PUCK_R + 1e-9
        assert 0.3 - 1e-9 <= tl <= 1.4 + 1e-9
        land.append(x)
    # not aimed at the hit circle: the puck meets the 0.5 m circle at angles far outside the
    # planner's 40-150 deg arc too, or never inside the robot's half
    angles = []
    for t in ths:
        s = np.arange(0, t.landing_time(), 0.002)
        x, y = t.position(s)
        r = np.hypot(x, y)
        k = np.flatnonzero((r[:-1] > 0.5) & (r[1:] <= 0.5))
        if k.size:
            angles.append(math.degrees(math.atan2(y[k[0]], x[k[0]])))
    assert np.ptp(land) > 0.6
    assert min(angles) < 100 and max(angles) > 140


def test_same_seed_same_throws_and_bad_intervals_are_named():
    a, b = ThrowGenerator(seed=9), ThrowGenerator(seed=9)
    assert [a.next() for _ in range(5)] == [b.next() for _ in range(5)]
    with pytest.raises(ThrowError, match="start_x"):
        ThrowGenerator(start_x=(-1.0, -0.2))
    with pytest.raises(ThrowError, match="land_x"):
        ThrowGenerator(land_x=(-0.6, 0.0))
    with pytest.raises(ThrowError, match="flight"):
        ThrowGenerator(flight=(0.0, 1.0))
    with pytest.raises(ThrowError, match="q_rest"):
        ArmReach(q_rest=(0.0, 1.0))


def test_reach_map_comes_from_the_model(reach):
    # the planar forward kinematics match MuJoCo's (checked in the constructor) and the
    # acceleration limits are the actuators' forcerange over the mass-matrix diagonal at rest
    assert reach.links == (0.35, 0.30, 0.11)
    np.testing.assert_allclose(reach.a_max, [116.7, 215.9, 555.6], rtol=2e-3)
    # the rest pose: the plate touches a puck one radius in front of its site at the latency
    s, psi = reach.site(np.array([REST]))
    p = s[0] + PUCK_R * np.array([math.cos(psi[0]), math.sin(psi[0])])
    assert reach.earliest(p[0], p[1]) <= reach.latency + 0.04, "the joint grid (0.04 rad) is off the rest pose by <= 0.02 rad"
    # beyond the arm's reach (0.76 m + the puck) nothing is reachable; far points take longer
    assert np.isinf(reach.earliest(-0.39, 0.74))
    near, far = reach.earliest(0.2, 0.3), reach.earliest(-0.3, 0.55)
    assert reach.latency < near < far < 0.6


def test_min_time_obeys_velocity_and_acceleration_limits(reach):
    q = np.array([REST, [REST[0] + 0.01, REST[1], REST[2]], [REST[0] + 2.0, REST[1], REST[2]]])
    t = reach.move_time(q) - reach.latency
    a, v = reach.a_max[0], reach.v_max
    assert t[0] == 0.0
    assert t[1] == pytest.approx(math.sqrt(2 * 0.01 / a))
    assert t[2] == pytest.approx(2.0 / v + v / (2 * a))


def test_judge_reachable_and_unreachable_throws(reach):
    # a slow lob coming down near the rest plate: reachable, not before the latency
    lob = Throw(-0.9, 0.4, (0.2 - -0.9) / 1.2, (Y_FLOOR - 0.4 + 0.5 * G_PLANE * 1.44) / 1.2)
    ok, t = reach.judge(lob)
    assert ok and reach.latency <= t <= lob.landing_time()
    # a smash from the far end landing at the right corner 0.25 s later passes the arm's rest
    # region: reachable with the tracker's 80 ms latency, not if the arm could only start 0.2 s
    # after the launch; a point beyond every plate position never is
    T = 0.25
    smash = Throw(-1.15, 0.6, (0.36 - -1.15) / T, (Y_FLOOR - 0.6 + 0.5 * G_PLANE * T * T) / T)
    assert smash.height_at(X_NET) > NET_TOP + PUCK_R
    ok, t = reach.judge(smash)
    assert ok and 0.08 < t < T
    late = ArmReach(q_rest=REST, latency=0.2, grid=0.06)
    ok, t = late.judge(smash)
    assert not ok and math.isnan(t)
    # slower arms reach fewer throws of the same sequence
    g = ThrowGenerator(seed=7)
    ths = [g.next() for _ in range(60)]
    slow = ArmReach(q_rest=REST, v_max=1.0, grid=0.06)
    assert sum(slow.judge(th)[0] for th in ths) < sum(reach.judge(th)[0] for th in ths)
