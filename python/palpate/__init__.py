"""palpate from Python: a robot hand that finds and grasps an object whose
pose it only roughly knows, by touching it (Zito et al.'s tactile
information-gain re-planning).

    import palpate
    scenario = palpate.load_scenario("scenarios/justin_mug.toml",
                                     overrides={"belief.particles": 2000})
    record = palpate.run_trial(scenario, 1, trace=True)
    report = palpate.run_study(scenario, trials=[1, 2, 3], out="results/s.json")
    df = report.to_dataframe()          # one row per trial and strategy
    svg = palpate.plot(record.trace)    # or palpate.plot(report)

Everything runs in the Rust library, with the GIL released; the records,
reports and traces are the CLI's JSON (docs/records.md, docs/trace.md).
"""

from __future__ import annotations

import json
import os
from typing import Any, Callable, Iterable, Mapping, Optional, Sequence, Tuple, Union

from . import _native
from .errors import Interrupted, PalpateError, ScenarioError, StudyError
from .records import Fields, Iteration, Particles, Path, Report, Trace, TrialRecord

__all__ = [
    "Fields",
    "Interrupted",
    "Iteration",
    "PalpateError",
    "Particles",
    "Path",
    "Report",
    "Scenario",
    "ScenarioError",
    "StudyError",
    "Trace",
    "TrialRecord",
    "load_scenario",
    "plot",
    "print_progress",
    "run_study",
    "run_trial",
]

__version__ = _native.__version__

#: A loaded scenario (see :func:`load_scenario`).
Scenario = _native.Scenario

PathLike = Union[str, "os.PathLike[str]"]


def _toml_value(key: str, value: Any) -> str:
    """The TOML text of an override's value (what ``--set key=`` takes)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        if isinstance(value, float) and value != value:
            raise StudyError("overrides[%r]: NaN is not a value a scenario takes" % key)
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(key, v) for v in value) + "]"
    raise StudyError(
        "overrides[%r]: %s is not a TOML value (give a bool, number, string or list)"
        % (key, type(value).__name__)
    )


def load_scenario(
    path: PathLike,
    overrides: Optional[Mapping[str, Any]] = None,
    package_path: Sequence[PathLike] = (),
) -> "Scenario":
    """Loads and checks a scenario file, as ``palpate trials`` does.

    ``overrides`` maps dotted keys to values, as ``--set key=value``
    (``{"study.count": 50, "belief.particles": 5000}``); ``package_path``
    lists the directories searched for ``package://`` meshes before
    ``ROS_PACKAGE_PATH``. Raises :class:`ScenarioError` naming the file and
    the field.
    """
    texts = ["%s=%s" % (k, _toml_value(k, v)) for k, v in (overrides or {}).items()]
    return _native.load_scenario(os.fspath(path), texts, [os.fspath(p) for p in package_path])


def _with_strategies(scenario: "Scenario", strategies: Optional[Sequence[str]]) -> "Scenario":
    if strategies is None:
        return scenario
    if isinstance(strategies, str):
        strategies = [strategies]
    return scenario.with_strategies(list(strategies))


def run_trial(
    scenario: "Scenario",
    number: int,
    trace: bool = False,
    seed: Optional[int] = None,
    strategies: Optional[Sequence[str]] = None,
) -> TrialRecord:
    """Runs trial ``number`` (1-based, as in Table I and the records) with
    each of the scenario's strategies (or ``strategies``), as ``palpate
    trial N``; with ``trace=True`` the record's ``trace`` is the trial's
    :class:`Trace`. ``seed`` is the master seed (the scenario's by default):
    the same seed gives the same record, bit for bit."""
    record, csv_text, trace_json = _native.run_trial(
        _with_strategies(scenario, strategies), int(number), seed, bool(trace)
    )
    return TrialRecord(record, csv_text, Trace(trace_json) if trace_json is not None else None)


def _trial_list(trials: Union[None, str, Iterable[int]]) -> Optional[str]:
    """A 1-based selection as the CLI's list text (``"1,3,5-8"``); the
    library checks it."""
    if trials is None or isinstance(trials, str):
        return trials
    return ",".join(str(int(n)) for n in trials)


def _shard_text(shard: Union[None, str, Tuple[int, int]]) -> Optional[str]:
    """A shard as the CLI's ``"I/N"`` text; the library checks it."""
    if shard is None or isinstance(shard, str):
        return shard
    index, count = shard
    return "%d/%d" % (int(index), int(count))


def run_study(
    scenario: "Scenario",
    strategies: Optional[Sequence[str]] = None,
    shard: Union[None, str, Tuple[int, int]] = None,
    out: Optional[PathLike] = None,
    trials: Union[None, str, Iterable[int]] = None,
    seed: Optional[int] = None,
    resume: bool = False,
    trace_dir: Optional[PathLike] = None,
    progress: Optional[Callable[[int, int], Any]] = None,
) -> Report:
    """Runs a study as ``palpate trials`` does, and returns its report.

    - ``strategies``: the names to run (the scenario's by default);
    - ``trials``: 1-based numbers or ``"1,3,5-8"`` (all by default);
    - ``shard``: ``(i, n)`` or ``"i/n"``, the share of the trials this run
      covers, for a cluster (``palpate merge`` joins the shards' reports);
    - ``out``: the JSON report, with the CSV and the journal beside it;
      ``resume=True`` finishes the run whose journal is there;
    - ``trace_dir``: each trial's trace as ``trial-N.trace.json``;
    - ``progress``: called as ``progress(done, total)`` in strategy runs
      (:func:`print_progress` prints a line).

    Ctrl-C lets the trials in flight finish, keeps them in the journal and
    raises :class:`Interrupted` (its ``report`` holds them). A failed write
    of an output file is in ``report.write_error``.
    """
    scenario = _with_strategies(scenario, strategies)
    report_json, csv_text, interrupted, write_error = _native.run_study(
        scenario,
        _trial_list(trials),
        seed,
        _shard_text(shard),
        os.fspath(out) if out is not None else None,
        bool(resume),
        os.fspath(trace_dir) if trace_dir is not None else None,
        progress,
    )
    report = Report(report_json, csv_text, write_error)
    if interrupted:
        raise Interrupted(report)
    if write_error is not None:
        import warnings

        warnings.warn("palpate: %s (the journal keeps the records)" % write_error, RuntimeWarning)
    return report


def print_progress(done: int, total: int) -> None:
    """A ``progress`` for :func:`run_study`: a line on standard error at
    every tenth of the run."""
    import sys

    step = max(1, total // 10)
    if done == total or done % step == 0:
        print("palpate: %d/%d strategy runs" % (done, total), file=sys.stderr, flush=True)


def plot(item: Union[Trace, TrialRecord, Report], strategies: Optional[Sequence[str]] = None) -> str:
    """The SVG text of ``palpate plot``: of a trial's trace (a
    :class:`Trace`, or a :class:`TrialRecord` run with ``trace=True``;
    ``strategies`` picks the panels) or of a study's :class:`Report`."""
    if isinstance(item, TrialRecord):
        if item.trace is None:
            raise StudyError("plot: the record has no trace; run the trial with trace=True")
        item = item.trace
    if isinstance(item, Trace):
        return _native.plot_trace(item.to_json(), list(strategies or []))
    if isinstance(item, Report):
        return _native.plot_report(item.to_json())
    raise TypeError("plot() takes a Trace, a TrialRecord with a trace, or a Report, not %s" % type(item).__name__)
