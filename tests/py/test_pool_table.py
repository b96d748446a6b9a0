"""The two pool tables (Rust `pool_table`, pymunk `PoolTableUnit`) through the CLI: the same
system file with one line swapped runs both, records the same variables, and plays a break
and a ball-in-hand shot."""

import csv
import math
import textwrap

import pytest

UNIT_RUST = 'kind = "pool_table"'
UNIT_PYMUNK = 'kind = "python"\nmodule = "mimic_adapters.pool_unit:PoolTableUnit"'

SYSTEM = textwrap.dedent(
    """
    [system]
    name = "pool_table_swap"
    stop = 0.4
    step = 0.1

    [zenoh]
    endpoint = "tcp/127.0.0.1:PORT"

    [[units]]
    name = "table"
    UNIT
    parameters = { layout = "rack" }

    [[recorders]]
    file = "table.csv"
    variables = ["table.*"]

    [[events]]
    time = 0.0
    set = "table.cue_place"
    value = [0.4, 0.5]

    [[events]]
    time = 0.0
    set = "table.place"
    value = 1

    [[events]]
    time = 0.0
    set = "table.impulse"
    value = 0.2

    [[events]]
    time = 0.0
    set = "table.psi"
    value = 1.5707963267948966

    [[events]]
    time = 0.1
    set = "table.shoot"
    value = 1

    [[events]]
    time = 0.2
    set = "table.rerack"
    value = 1

    [[events]]
    time = 0.2
    set = "table.impulse"
    value = 1.5

    [[events]]
    time = 0.2
    set = "table.psi"
    value = 0.0

    [[events]]
    time = 0.3
    set = "table.shoot"
    value = 2
    """
)


def run(tmp_path, run_mimic, unit, port):
    path = tmp_path / f"pool_{port}.toml"
    path.write_text(SYSTEM.replace("UNIT", unit).replace("PORT", str(port)))
    out = tmp_path / f"out_{port}"
    res = run_mimic("run", path, "--out", out, "--no-report", timeout=300)
    assert res.returncode == 0, res.stderr
    with open(out / "table.csv") as f:
        rows = list(csv.reader(f))
    return rows[0], [dict(zip(rows[0], map(str, r))) for r in rows[1:]]


def col(row, name):
    return next(v for k, v in row.items() if k.split(" ")[0] == name)


@pytest.mark.parametrize("unit,port", [(UNIT_RUST, 17700), (UNIT_PYMUNK, 17701)])
def test_pool_table_plays_ball_in_hand_then_a_break(tmp_path, run_mimic, unit, port):
    header, rows = run(tmp_path, run_mimic, unit, port)
    at = lambda t: next(r for r in rows if float(col(r, "time")) >= t - 1e-9)
    # Ball in hand at (0.4, 0.5), shot straight up (+y) with 0.2 N s: nothing in the way.
    hand = at(0.2)
    assert int(col(hand, "table.shots")) == 1
    assert int(col(hand, "table.first_hit")) == -1
    assert abs(float(col(hand, "table.positions[0]")) - 0.4) < 1e-6
    assert abs(float(col(hand, "table.positions[1]")) - 0.5) > 0.05
    assert int(col(hand, "table.cushion_hits")) >= 1  # 1.2 m/s up: off the top cushion
    # Rerack, break from the head string: the apex ball is hit first and the rack opens.
    last = rows[-1]
    assert int(col(last, "table.shots")) == 2
    assert int(col(last, "table.first_hit")) == 1
    assert int(col(last, "table.cushion_hits")) >= 2
    start = rows[0]
    moved = 0
    for i in range(1, 16):
        x0, y0 = float(col(start, f"table.positions[{2 * i}]")), float(col(start, f"table.positions[{2 * i + 1}]"))
        x1, y1 = float(col(last, f"table.positions[{2 * i}]")), float(col(last, f"table.positions[{2 * i + 1}]"))
        moved += math.hypot(x1 - x0, y1 - y0) > 0.05
    assert moved >= 5, moved
    # Pocketed flags, masks and the balls dropped in the last shot agree.
    mask = int(col(last, "table.pocketed_mask"))
    for i in range(16):
        assert float(col(last, f"table.pocketed[{i}]")) == float((mask >> i) & 1)
    assert int(col(last, "table.dropped_mask")) & ~mask == 0


def test_both_tables_record_the_same_variables(tmp_path, run_mimic):
    rust, _ = run(tmp_path, run_mimic, UNIT_RUST, 17702)
    pymunk, _ = run(tmp_path, run_mimic, UNIT_PYMUNK, 17703)
    assert rust == pymunk


BAD = textwrap.dedent(
    """
    [system]
    stop = 0.2
    step = 0.1

    [[units]]
    name = "table"
    kind = "pool_table"

    [[events]]
    time = 0.0
    set = "table.cue_place"
    value = [1.905, 0.635]

    [[events]]
    time = 0.1
    set = "table.place"
    value = 1
    """
)


def test_placing_the_cue_ball_on_another_ball_fails_with_a_clear_error(tmp_path, run_mimic):
    path = tmp_path / "bad.toml"
    path.write_text(BAD)
    res = run_mimic("run", path, "--out", tmp_path / "bad", "--no-report", timeout=120)
    assert res.returncode != 0
    assert "cannot place the cue ball" in res.stderr and "overlap" in res.stderr, res.stderr
