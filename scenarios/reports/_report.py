"""Shared helpers for scenario report scripts (`[report] script = "reports/NAME.py"`).

`mimic run FILE --out DIR` runs a report script as `python SCRIPT --out DIR --system FILE`
after a successful run. A script reads the recordings in DIR, then writes `DIR/report.md`,
`DIR/metrics.json` and its figures, and prints the headline metrics::

    from _report import Report, load_csv, parse_args

    args = parse_args()
    rec = load_csv(args.out / "arm.csv")
    rep = Report(args.out, "Volleyball")
    rep.metric("return_rate", 0.93, thesis=0.9, note="over 100 throws")
    rep.figure(fig, "ee_velocity.png", "End-effector velocity (Fig. 2.21)")
    rep.write()

`metrics.json` holds `{"scenario": title, "metrics": {key: {"value", "unit", "thesis",
"note"}}}`; tests assert on it. Matplotlib runs headless (Agg).
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import os
import sys
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402


def parse_args(argv: list[str] | None = None) -> argparse.Namespace:
    """`--out DIR --system FILE`, plus any extra flags the caller's parser adds later."""
    p = argparse.ArgumentParser(description=(sys.modules["__main__"].__doc__ or "").strip().splitlines()[0:1])
    p.add_argument("--out", type=Path, required=True, help="the run's output directory")
    p.add_argument("--system", type=Path, required=True, help="the system file that ran")
    args, _ = p.parse_known_args(argv)
    return args


def load_csv(path: str | os.PathLike[str]) -> dict[str, np.ndarray]:
    """A recorder CSV as columns: `{"time": array, "unit.var": array, "unit.arr[3]": ...}`.

    Recorder headers carry units (`mass.x [m]`); the keys here are the bare names. Values are
    float64 (booleans and integers included).
    """
    path = Path(path)
    with path.open(newline="") as f:
        reader = csv.reader(f)
        try:
            header = next(reader)
        except StopIteration:
            raise ValueError(f"{path}: empty recording (no header)") from None
        rows = [r for r in reader if r]
    if not rows:
        raise ValueError(f"{path}: no rows recorded")
    data = np.array(rows, dtype=float)
    if data.ndim == 1:
        data = data.reshape(-1, len(header))
    return {name.split(" [")[0].strip(): data[:, i] for i, name in enumerate(header)}


def system_toml(path: str | os.PathLike[str]) -> dict[str, Any]:
    """The system file as a dictionary (to read parameters the run used)."""
    import tomllib

    with Path(path).open("rb") as f:
        return tomllib.load(f)


def unit_parameters(system: dict[str, Any], unit: str) -> dict[str, Any]:
    """Parameters of the unit named `unit` in a parsed system file."""
    for u in system.get("units", []):
        if u.get("name") == unit:
            return dict(u.get("parameters", {}))
    raise KeyError(f"no unit named {unit!r} in the system file")


def _plain(value: Any) -> Any:
    if isinstance(value, (np.floating, np.integer)):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, np.ndarray):
        return [_plain(v) for v in value.tolist()]
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value


class Report:
    """Collects metrics, figures and text; `write()` produces report.md and metrics.json."""

    def __init__(self, out: str | os.PathLike[str], title: str) -> None:
        self.out = Path(out)
        self.out.mkdir(parents=True, exist_ok=True)
        self.title = title
        self.metrics: dict[str, dict[str, Any]] = {}
        self._parts: list[str] = []

    def metric(self, key: str, value: Any, unit: str = "", thesis: Any = None, note: str = "") -> None:
        """Records one metric (NaN/inf are written as null and flagged in the table)."""
        self.metrics[key] = {"value": _plain(value), "unit": unit, "thesis": _plain(thesis), "note": note}

    def section(self, title: str, markdown: str) -> None:
        self._parts.append(f"## {title}\n\n{markdown.strip()}\n")

    def figure(self, fig: Any, name: str, caption: str) -> Path:
        """Saves a matplotlib figure as `DIR/name` and links it from the report."""
        import matplotlib.pyplot as plt

        path = self.out / name
        fig.savefig(path, dpi=110, bbox_inches="tight")
        plt.close(fig)
        self._parts.append(f"![{caption}]({name})\n\n*{caption}*\n")
        return path

    def image(self, name: str, caption: str) -> None:
        """Links an image file already written as `DIR/name` (e.g. a contact sheet)."""
        self._parts.append(f"![{caption}]({name})\n\n*{caption}*\n")

    def _table(self) -> str:
        lines = ["| metric | value | unit | thesis | note |", "|---|---|---|---|---|"]
        for k, m in self.metrics.items():
            v = m["value"]
            shown = "n/a" if v is None else (f"{v:.4g}" if isinstance(v, float) else str(v))
            t = m["thesis"]
            lines.append(f"| {k} | {shown} | {m['unit']} | {'' if t is None else t} | {m['note']} |")
        return "\n".join(lines)

    def write(self, headline: list[str] | None = None) -> None:
        """Writes both files and prints where they are plus the headline metrics."""
        md = [f"# {self.title}\n", "## Metrics\n", self._table() + "\n", *self._parts]
        (self.out / "report.md").write_text("\n".join(md))
        (self.out / "metrics.json").write_text(
            json.dumps({"scenario": self.title, "metrics": self.metrics}, indent=2) + "\n"
        )
        keys = headline if headline is not None else list(self.metrics)[:6]
        print(f"report: {self.out / 'report.md'}")
        for k in keys:
            m = self.metrics[k]
            v = m["value"]
            shown = "n/a" if v is None else (f"{v:.4g}" if isinstance(v, float) else str(v))
            print(f"  {k}: {shown} {m['unit']}".rstrip())
