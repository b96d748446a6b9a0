"""tunnel_button (thesis Sec. 3.9.2, Table 3.5) on the HRP-4 in MuJoCo: five demonstrations ->
DTW/GMR prototype -> PL field with kappa from the variance; the tunnel and the button moved;
the field, evaluated at the measured left hand and integrated into its position command,
drives the whole humanoid through the prioritized IK with Table 3.5's gains (feet 0.05 > COM
0.3 > hand 1, damping 0.001, arms apart 0.5). The full run is the CI run (6 s simulated).

Every figure is read from the MuJoCo recording by the report (`run_*.csv`: sim.l_hand.pos,
sim.button_depth, sim.button_touch, sim.contacts, sim.pelvis.pos; `state_*.csv`: sim.qpos,
sim.mocap_pos, sim.mocap_quat, from which the arm-tunnel geom distances are computed):

| metric | start a (asserted) | start b (asserted) | planned | thesis |
|---|---|---|---|---|
| arm to tunnel, MuJoCo geom distance | > 2 mm, no contact | > -3 mm (touches the wall after the exit) | 59 mm (hand-site path) | passes without touching |
| button travel (slide joint on a spring) | >= 5 mm | >= 5 mm | end point 8 mm above the cap | pressed |
| time of the press (5 mm) | < 4 s | < 5 s | - | - |
| standing | pelvis > 0.55 m, feet drift < 2 cm | same | - | - |
"""

import json

from conftest import REPO

PORT = 17682


def system_copy(tmp_path, port=PORT):
    """The scenario with absolute paths and its own Zenoh endpoint (parallel runs)."""
    text = (REPO / "scenarios" / "tunnel_button.toml").read_text()
    text = text.replace('"data/', f'"{REPO}/scenarios/data/')
    text = text.replace('"reports/', f'"{REPO}/scenarios/reports/')
    text = text.replace('"../py-sims/', f'"{REPO}/py-sims/')
    text = text.replace('tcp/127.0.0.1:17681', f'tcp/127.0.0.1:{port}')
    path = tmp_path / "tunnel_button.toml"
    path.write_text(text)
    return path


def test_the_hrp4_arm_passes_the_moved_tunnel_and_presses_the_button_from_both_starts(run_mimic, tmp_path):
    out = run_mimic("run", system_copy(tmp_path), "--out", tmp_path / "o", "-q", timeout=300)
    assert out.returncode == 0, out.stderr + out.stdout
    m = {k: v["value"] for k, v in json.loads((tmp_path / "o" / "metrics.json").read_text())["metrics"].items()}
    print(m)
    # start a: the whole left arm clear of the tunnel, no contact
    assert m["a_min_clearance"] > 0.002, f"start a came within {m['a_min_clearance']} m of the tunnel"
    assert m["a_tunnel_contacts"] == 0
    # start b: the forearm touches the wall after the hand left the tunnel (docs/scenarios/tunnel_button.md)
    assert m["b_min_clearance"] > -0.003
    for s in ("a", "b"):
        assert m[f"{s}_button_pressed"] is True, s
        assert m[f"{s}_max_depth"] >= 0.005, s
        assert m[f"{s}_max_touch"] > 0.5, s
        assert m[f"{s}_replans"] == 1
        assert m[f"{s}_fell"] is False
        assert m[f"{s}_feet_drift"] < 0.02
        assert m[f"{s}_planned_clearance"] > 0.04
    assert m["a_press_time"] < 4.0
    assert m["b_press_time"] < 5.0
    # kappa ~ 1/sqrt(det Sigma): near kappa_max (10) in the tunnel, clamped at kappa_min (2.5) at the start
    assert m["kappa_tunnel"] > 6.0
    assert m["kappa_start"] < 2.6
    assert m["prototype_tunnel_sigma"] < 0.2 * m["prototype_start_sigma"]
    for png in ("paths.png", "kappa_clearance_button.png"):
        assert (tmp_path / "o" / png).stat().st_size > 10_000
