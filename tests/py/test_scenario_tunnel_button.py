"""tunnel_button (thesis Sec. 3.9.2): five demonstrations -> DTW/GMR prototype -> PL field
with kappa from the variance; the tunnel and the button moved; from both start positions the
hand passes the tunnel without touching it and presses the button. The full run is the CI
run (6 s of simulated time)."""

import json

from conftest import REPO

PORT = 17682


def system_copy(tmp_path, port=PORT):
    """The scenario with absolute paths and its own Zenoh endpoint (parallel runs)."""
    text = (REPO / "scenarios" / "tunnel_button.toml").read_text()
    text = text.replace('"data/', f'"{REPO}/scenarios/data/')
    text = text.replace('"reports/', f'"{REPO}/scenarios/reports/')
    text = text.replace('tcp/127.0.0.1:17681', f'tcp/127.0.0.1:{port}')
    path = tmp_path / "tunnel_button.toml"
    path.write_text(text)
    return path


def test_hand_passes_the_moved_tunnel_and_presses_the_button_from_both_starts(run_mimic, tmp_path):
    out = run_mimic("run", system_copy(tmp_path), "--out", tmp_path / "o", "-q", timeout=300)
    assert out.returncode == 0, out.stderr + out.stdout
    m = {k: v["value"] for k, v in json.loads((tmp_path / "o" / "metrics.json").read_text())["metrics"].items()}
    print(m)
    for s in ("a", "b"):
        assert m[f"{s}_min_clearance"] > 0.005, f"start {s} came within {m[f'{s}_min_clearance']} m of the tunnel"
        assert m[f"{s}_tunnel_contacts"] == 0
        assert m[f"{s}_button_pressed"] is True
        assert m[f"{s}_replans"] == 1
    # kappa ~ 1/sqrt(det Sigma): near kappa_max (10) in the tunnel, clamped at kappa_min (2.5) at the start
    assert m["kappa_tunnel"] > 6.0
    assert m["kappa_start"] < 2.6
    assert m["prototype_tunnel_sigma"] < 0.2 * m["prototype_start_sigma"]
    for png in ("paths.png", "kappa_clearance_button.png"):
        assert (tmp_path / "o" / png).stat().st_size > 10_000
