"""What a run produced: :class:`Result` (summary, recordings as numpy, output directory)."""

from __future__ import annotations

from typing import Any


class Result(dict):
    """The result of a run, or of a simulation so far.

    A dict with three keys, kept for scripts that index it::

        result["summary"]      # steps, end_time, wall_seconds, real_time_factor, ...
        result["recordings"]   # {file: {"time": ndarray, "unit.var": ndarray, ...}}
        result["out"]          # the directory the recorders wrote into

    and the same as attributes, plus :meth:`to_pandas`.
    """

    def __init__(self, summary: dict, recordings: dict, out: str) -> None:
        super().__init__(summary=summary, recordings=recordings, out=out)

    @property
    def summary(self) -> dict:
        return self["summary"]

    @property
    def recordings(self) -> dict:
        return self["recordings"]

    @property
    def out(self) -> str:
        return self["out"]

    def to_pandas(self, file: str | None = None) -> Any:
        """One recording as a ``pandas.DataFrame`` indexed by time (seconds).

        ``file`` names the recorder file; it may be left out when the run has one.
        pandas is an optional dependency: ``pip install pandas``.
        """
        try:
            import pandas
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("Result.to_pandas() needs pandas: pip install pandas") from e
        recs = self.recordings
        if file is None:
            if len(recs) != 1:
                raise ValueError(f"this run has {len(recs)} recordings; name one: to_pandas(file) with file in {sorted(recs)}")
            file = next(iter(recs))
        if file not in recs:
            raise KeyError(f"no recording '{file}'; recordings: {sorted(recs)}")
        columns = dict(recs[file])
        time = columns.pop("time")
        return pandas.DataFrame(columns, index=pandas.Index(time, name="time"))

    def __repr__(self) -> str:
        s = self.summary
        files = ", ".join(f"{f} ({len(c.get('time', ()))} rows)" for f, c in self.recordings.items())
        return f"Result(steps={s.get('steps')}, end_time={s.get('end_time')}, recordings=[{files}], out='{self.out}')"
