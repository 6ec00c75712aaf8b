"""Records, reports and traces as Python objects.

They are the library's JSON (docs/records.md, docs/trace.md) read into
attribute-access objects, field for field: ``record.strategies[0].iterations``
is what the CLI's JSON calls ``strategies[0].iterations``. ``to_dataframe()``
gives the rows of the report's CSV (one per trial and strategy), which is
pandas' long format; pandas is only needed for that.
"""

from __future__ import annotations

import csv
import io
import json
from typing import Any, Dict, List, Optional

import numpy as np


class Fields:
    """A JSON object whose keys are attributes (and items)."""

    def __init__(self, data: Dict[str, Any]):
        self._data = data

    def __getattr__(self, name: str) -> Any:
        if name.startswith("_"):
            raise AttributeError(name)
        try:
            return _wrap(self._data[name])
        except KeyError:
            raise AttributeError(
                "%s has no field %r (fields: %s)"
                % (type(self).__name__, name, ", ".join(sorted(self._data)))
            ) from None

    def __getitem__(self, name: str) -> Any:
        return _wrap(self._data[name])

    def __dir__(self):
        return sorted(set(self._data) | set(super().__dir__()))

    def to_dict(self) -> Dict[str, Any]:
        """The JSON object, as plain dicts and lists."""
        return self._data

    def __repr__(self) -> str:
        return "%s(%s)" % (type(self).__name__, ", ".join(sorted(self._data)))


def _wrap(value: Any) -> Any:
    if isinstance(value, dict):
        return Fields(value)
    if isinstance(value, list):
        return [_wrap(v) for v in value]
    return value


def _rows(csv_text: str) -> List[Dict[str, str]]:
    return list(csv.DictReader(io.StringIO(csv_text)))


def _dataframe(csv_text: str):
    try:
        import pandas as pd
    except ImportError as e:  # pragma: no cover - depends on the install
        raise ImportError(
            "to_dataframe() needs pandas: pip install pandas "
            "(or use to_rows(), which needs nothing)"
        ) from e
    return pd.read_csv(io.StringIO(csv_text))


class _Rows(Fields):
    """A JSON record or report with its rows of the report's CSV (one per
    trial and strategy: pandas' long format)."""

    def __init__(self, json_text: str, csv_text: str):
        super().__init__(json.loads(json_text))
        self._json = json_text
        self._csv = csv_text

    def to_rows(self) -> List[Dict[str, str]]:
        """The CSV rows, as dicts of strings (no pandas needed)."""
        return _rows(self._csv)

    def to_dataframe(self):
        """The CSV rows as a pandas DataFrame."""
        return _dataframe(self._csv)

    def to_csv(self) -> str:
        """The CSV the CLI writes, with the header."""
        return self._csv

    def to_json(self) -> str:
        """The JSON the CLI writes."""
        return self._json


class TrialRecord(_Rows):
    """One trial's record: its setup and each strategy's iterations.

    ``trace`` is the trial's :class:`Trace` when it was run with
    ``trace=True``, else None.
    """

    def __init__(self, record_json: str, csv_text: str, trace: Optional["Trace"] = None):
        super().__init__(record_json, csv_text)
        self.trace = trace

    def without_timings(self) -> "TrialRecord":
        """The record with its wall-clock figures at zero: what two runs of
        the same seed agree on, bit for bit."""
        from . import _native

        return TrialRecord(*_native.record_without_timings(self._json), trace=self.trace)


class Report(_Rows):
    """A study's report: its header, summary (with the paired tests),
    timing and trials (as :class:`Fields`)."""

    def __init__(self, report_json: str, csv_text: str, write_error: Optional[str] = None):
        super().__init__(report_json, csv_text)
        #: The first output file that could not be written, if any (the
        #: journal keeps the records).
        self.write_error = write_error

    def without_timings(self) -> "Report":
        """The report with every wall-clock figure at zero: what two runs of
        the same seed, or shards merged and one run, agree on bit for bit."""
        from . import _native

        return Report(*_native.report_without_timings(self._json), write_error=self.write_error)


def _poses(poses: List[Dict[str, Any]]) -> np.ndarray:
    """An (n, 7) array of poses: translation x, y, z then quaternion x, y, z, w."""
    if not poses:
        return np.zeros((0, 7))
    return np.array([p["t"] + p["q"] for p in poses], dtype=float)


class Particles:
    """A subsample of the belief: ``poses`` (n, 7) as translation and
    quaternion ``[x, y, z, w]``, ``weights`` (n,) in the whole belief,
    ``count`` particles in all, and its effective sample size ``ess``."""

    def __init__(self, sample: Dict[str, Any]):
        self.count = sample["count"]
        self.ess = sample["ess"]
        self.indices = np.asarray(sample["indices"], dtype=np.int64)
        self.poses = _poses(sample["poses"])
        self.weights = np.asarray(sample["weights"], dtype=float)

    @property
    def positions(self) -> np.ndarray:
        """The (n, 3) positions of the object frames."""
        return self.poses[:, :3]

    def __repr__(self) -> str:
        return "Particles(%d of %d, ess %.1f)" % (len(self.weights), self.count, self.ess)


class Path:
    """A timed path: ``times`` (n,), ``configurations`` (n, joints) and, for
    each traced link (the trace's ``links``), ``link_positions[k]`` (n, 3)."""

    def __init__(self, path: Dict[str, Any]):
        self.times = np.asarray(path["times_secs"], dtype=float)
        self.configurations = np.asarray(path["configurations"], dtype=float)
        self.link_positions = [np.asarray(p, dtype=float).reshape(-1, 3) for p in path["link_positions"]]

    def __repr__(self) -> str:
        return "Path(%d configurations)" % len(self.times)


class Iteration(Fields):
    """One iteration of a strategy's run in a trace: the hypotheses (k, 7),
    the particles before and after the update, the planned and executed
    paths (None when nothing was planned), and the contacts."""

    def __init__(self, data: Dict[str, Any]):
        super().__init__(data)
        self.hypotheses = _poses(data["hypotheses"])
        self.particles_before = Particles(data["particles_before"])
        after = data.get("particles_after")
        self.particles_after = Particles(after) if after is not None else None
        self.planned = Path(data["planned"]) if data.get("planned") is not None else None
        self.executed = Path(data["executed"]) if data.get("executed") is not None else None


class Trace(Fields):
    """A trial's trace (docs/trace.md), with numpy arrays: ``cloud`` (n, 3),
    and per strategy (``runs[name]``) its :class:`Iteration` list."""

    def __init__(self, trace_json: str):
        super().__init__(json.loads(trace_json))
        self._json = trace_json
        self.cloud = np.asarray(self._data["cloud"], dtype=float).reshape(-1, 3)
        self.runs = {
            s["strategy"]: [Iteration(i) for i in s["iterations"]] for s in self._data["strategies"]
        }

    def to_json(self) -> str:
        """The trace as the CLI writes it (``--trace``)."""
        return self._json
