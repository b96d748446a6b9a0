"""Parameter sweeps: run one system over combinations of settings, in parallel processes.

    table = mimic.sweep(system, {"coupled.kc": [50, 100, 200], "mass.c": [0.1, 0.2]},
                        metrics=["mass.x", "coupled.x"], workers=2)
    table.to_pandas()      # one row per combination: the settings, the metrics, "error"

Each combination is applied as ``set=`` (the command line's ``--set``) to the same system
and run to its stop time in a fresh process; one run's failure is recorded in its row
(``error``) and the others go on. Worker processes are *spawned*, so a script that calls
``sweep`` must guard its top level with ``if __name__ == "__main__":``, and a ``metrics``
function must be defined at module level (it is sent to the workers by name).
"""

from __future__ import annotations

import itertools
import multiprocessing
import os
import shutil
import tempfile
from concurrent.futures import ProcessPoolExecutor
from typing import Any, Callable, Iterable, Mapping, Sequence

__all__ = ["sweep", "SweepResult"]


class SweepResult(list):
    """The rows of a sweep, in the order of the combinations: dicts of the settings, the
    metrics and ``error`` (``None`` for a run that finished)."""

    @property
    def errors(self) -> list[dict]:
        """The rows of the runs that failed."""
        return [r for r in self if r.get("error")]

    def to_pandas(self) -> Any:
        """The table as a ``pandas.DataFrame`` (pandas is optional: ``pip install pandas``)."""
        try:
            import pandas
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("SweepResult.to_pandas() needs pandas: pip install pandas") from e
        return pandas.DataFrame(list(self))


def _spec(system: Any) -> dict:
    from . import System

    if isinstance(system, (str, os.PathLike)):
        return {"path": os.fspath(system), "text": None, "base_dir": None}
    if not isinstance(system, System):
        raise TypeError(f"sweep(system, ...): system must be a mimic.System or a path, not {type(system).__name__}")
    if system.path is not None:
        return {"path": system.path, "text": None, "base_dir": None}
    return {"path": None, "text": system.to_toml(), "base_dir": system.base_dir}


def _combinations(grid: Mapping[str, Sequence] | Iterable[Mapping[str, Any]]) -> list[dict]:
    if isinstance(grid, Mapping):
        keys = list(grid)
        for k in keys:
            if isinstance(grid[k], (str, bytes)) or not isinstance(grid[k], Iterable):
                raise TypeError(f"sweep grid '{k}': expected a list of values, got {type(grid[k]).__name__}")
        return [dict(zip(keys, values)) for values in itertools.product(*(list(grid[k]) for k in keys))]
    return [dict(c) for c in grid]


def _final(recordings: dict) -> dict:
    out = {}
    for columns in recordings.values():
        for name, values in columns.items():
            if name != "time" and len(values):
                last = values[-1]
                out[name] = last.item() if hasattr(last, "item") else last
    return out


def _run_one(spec: dict, combo: dict, metrics: Any, out: str) -> dict:
    """One combination, in a worker: load with ``set=combo``, run, measure."""
    from . import System

    try:
        if spec["path"] is not None:
            system = System.load(spec["path"], set=combo)
        else:
            system = System.from_toml(spec["text"], base_dir=spec["base_dir"], set=combo)
        with system.start(out=out) as sim:
            result = sim.run()
            if metrics is None:
                values = _final(result.recordings)
            elif callable(metrics):
                values = dict(metrics(result))
            else:
                values = {name: sim.get(name) for name in metrics}
        return {**values, "error": None}
    except Exception as e:  # one run's failure is its row's, not the sweep's
        return {"error": f"{type(e).__name__}: {e}"}


def sweep(
    system: Any,
    grid: Mapping[str, Sequence] | Iterable[Mapping[str, Any]],
    *,
    metrics: Sequence[str] | Callable[[Any], Mapping[str, Any]] | None = None,
    workers: int | None = None,
    out: str | os.PathLike | None = None,
) -> SweepResult:
    """Runs ``system`` once per combination of ``grid`` and returns one row per run.

    ``grid`` maps settings (``"unit.param"``, ``"system.stop"``) to lists of values (every
    combination is run), or is a list of dicts (each one run). ``metrics``: variable names
    read at the end of each run (``sim.get``), a module-level function ``f(result) -> dict``,
    or ``None`` for the last recorded value of every recorded column. ``workers``: parallel
    processes (default: the CPU count; 1 runs in this process). ``out``: keep each run's
    recordings in ``out/run-NNN`` (default: a temporary directory, removed).
    """
    spec = _spec(system)
    combos = _combinations(grid)
    if metrics is not None and not callable(metrics):
        metrics = [metrics] if isinstance(metrics, str) else list(metrics)
    workers = max(1, workers or os.cpu_count() or 1)
    base = tempfile.mkdtemp(prefix="mimic-sweep-") if out is None else os.fspath(out)
    dirs = [os.path.join(base, f"run-{i:03d}") for i in range(len(combos))]
    try:
        if workers == 1 or len(combos) <= 1:
            results = [_run_one(spec, c, metrics, d) for c, d in zip(combos, dirs)]
        else:
            ctx = multiprocessing.get_context("spawn")
            with ProcessPoolExecutor(max_workers=min(workers, len(combos)), mp_context=ctx) as pool:
                futures = [pool.submit(_run_one, spec, c, metrics, d) for c, d in zip(combos, dirs)]
                results = []
                for f in futures:
                    try:
                        results.append(f.result())
                    except Exception as e:  # a worker that died (a crash in a unit)
                        results.append({"error": f"{type(e).__name__}: {e}"})
    finally:
        if out is None:
            shutil.rmtree(base, ignore_errors=True)
    rows = SweepResult()
    for i, (combo, r) in enumerate(zip(combos, results)):
        row = {**combo, **r}
        if out is not None:
            row["out"] = dirs[i]
        rows.append(row)
    return rows
