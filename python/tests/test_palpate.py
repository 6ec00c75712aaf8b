"""The Python package against the library: records, studies with their
journal and resume, traces as arrays, figures, errors, and the GIL released
while trials run. A reduced scenario (fewer particles and planner samples,
two iterations) keeps each trial under a second."""

import json
import threading
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

import palpate

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = ROOT / "scenarios" / "justin_mug.toml"
REDUCED = {
    "max_iterations": 2,
    "belief.particles": 500,
    "planner.global_nodes": 100,
    "planner.global_max_nodes": 400,
    "planner.local_nodes": 30,
}


@pytest.fixture(scope="module")
def scenario():
    return palpate.load_scenario(SCENARIO, overrides=dict(REDUCED, strategies=["single", "regrasp"]))


def test_a_scenario_knows_its_trials_and_strategies(scenario):
    assert scenario.trial_count == 12
    assert scenario.strategies == ["single", "regrasp"]
    assert scenario.with_strategies(["regrasp-tr"]).strategies == ["regrasp-tr"]
    assert len(scenario.fingerprint()) > 8


def test_a_trial_is_the_same_for_the_same_seed_and_reads_as_the_record(scenario):
    first = palpate.run_trial(scenario, 1).without_timings()
    again = palpate.run_trial(scenario, 1).without_timings()
    assert first.to_json() == again.to_json()
    assert first.to_csv() == again.to_csv()
    assert first.index == 1
    assert [s.strategy for s in first.strategies] == ["single", "regrasp"]
    other = palpate.run_trial(scenario, 1, seed=scenario.seed + 1).without_timings()
    assert other.to_json() != first.to_json()


def test_a_record_is_a_dataframe_in_the_csv_long_format(scenario):
    pd = pytest.importorskip("pandas")
    record = palpate.run_trial(scenario, 2)
    frame = record.to_dataframe()
    assert isinstance(frame, pd.DataFrame)
    assert list(frame["strategy"]) == ["single", "regrasp"]
    assert set(frame["trial"]) == {2}
    assert len(record.to_rows()) == 2


def test_a_trace_holds_particles_and_paths_as_arrays(scenario):
    record = palpate.run_trial(scenario, 1, trace=True)
    trace = record.trace
    assert trace.trial == 1
    assert trace.cloud.ndim == 2 and trace.cloud.shape[1] == 3 and len(trace.cloud) > 0
    first = trace.runs["regrasp"][0]
    assert first.particles_before.poses.shape == (200, 7)
    assert first.particles_before.positions.shape == (200, 3)
    # The subsample's weights are the whole belief's: positive, at most 1.
    weights = first.particles_before.weights
    assert np.all(weights > 0) and np.all(weights <= 1)
    assert first.planned is not None
    assert first.planned.configurations.shape[1] == len(trace.joint_names)
    assert len(first.planned.link_positions) == len(trace.links)
    assert first.planned.link_positions[0].shape == (len(first.planned.times), 3)
    # Quaternions are unit.
    assert np.allclose(np.linalg.norm(first.hypotheses[:, 3:], axis=1), 1.0)


def test_plots_are_svg(scenario):
    record = palpate.run_trial(scenario, 1, trace=True)
    for svg in (palpate.plot(record), palpate.plot(record.trace, strategies=["regrasp"])):
        assert ET.fromstring(svg).tag.endswith("svg")
    with pytest.raises(palpate.StudyError, match="trace=True"):
        palpate.plot(palpate.run_trial(scenario, 1))


def test_a_study_writes_journal_json_and_csv_and_resumes_to_the_same_report(scenario, tmp_path):
    out = tmp_path / "study.json"
    calls = []
    report = palpate.run_study(scenario, trials="1-3", out=out, progress=lambda d, t: calls.append((d, t)))
    assert [t.index for t in report.trials] == [1, 2, 3]
    assert calls[0] == (0, 6) and calls[-1] == (6, 6)
    assert json.loads(out.read_text())["trials"] == report.to_dict()["trials"]
    assert out.with_suffix(".csv").read_text() == report.to_csv()
    assert len(out.with_suffix(".jsonl").read_text().splitlines()) == 4  # header and 3 trials
    # A journal cut after its first trial resumes to the same trials.
    journal = out.with_suffix(".jsonl")
    journal.write_text("\n".join(journal.read_text().splitlines()[:2]) + "\n")
    resumed = palpate.run_study(scenario, trials="1-3", out=out, resume=True)
    assert resumed.without_timings().to_json() == report.without_timings().to_json()


def test_shards_cover_the_selection_once(scenario):
    shards = [palpate.run_study(scenario, trials=[1, 2, 3], shard=(i, 2)) for i in range(2)]
    covered = sorted(t.index for s in shards for t in s.trials)
    assert covered == [1, 2, 3]
    again = palpate.run_study(scenario, trials=[1, 2, 3], shard="1/2")
    assert again.without_timings().to_json() == shards[1].without_timings().to_json()


def test_a_report_is_a_dataframe_with_a_row_per_trial_and_strategy(scenario):
    pytest.importorskip("pandas")
    frame = palpate.run_study(scenario, trials=[4]).to_dataframe()
    assert frame.shape[0] == 2
    assert {"trial", "strategy", "success", "iterations"} <= set(frame.columns)


def test_scenario_errors_name_the_file_and_the_field():
    with pytest.raises(palpate.ScenarioError) as bad_value:
        palpate.load_scenario(SCENARIO, overrides={"camera.fx": -1.0})
    assert bad_value.value.field == "camera.fx"
    assert bad_value.value.file.endswith("justin_mug.toml")
    with pytest.raises(palpate.ScenarioError) as unknown:
        palpate.load_scenario(SCENARIO, overrides={"camera.fxx": 1})
    assert unknown.value.field == "camera.fxx"
    with pytest.raises(palpate.ScenarioError) as missing:
        palpate.load_scenario(ROOT / "scenarios" / "no_such.toml")
    assert missing.value.file.endswith("no_such.toml") and missing.value.field is None
    with pytest.raises(palpate.ScenarioError, match="strategies"):
        palpate.load_scenario(SCENARIO, overrides={"strategies": ["no-such-strategy"]})
    with pytest.raises(palpate.StudyError, match="NaN"):
        palpate.load_scenario(SCENARIO, overrides={"camera.fx": float("nan")})
    # A malformed file names its line and field.
    assert isinstance(bad_value.value, ValueError)


def test_study_arguments_are_checked_before_anything_runs(scenario, tmp_path):
    with pytest.raises(palpate.StudyError, match="would overwrite the input"):
        palpate.run_study(scenario, out=SCENARIO)
    with pytest.raises(palpate.StudyError, match="no journal"):
        palpate.run_study(scenario, out=tmp_path / "none.json", resume=True)
    with pytest.raises(palpate.StudyError, match="trial 13 does not exist"):
        palpate.run_study(scenario, trials=[13])
    with pytest.raises(palpate.StudyError, match="shard="):
        palpate.run_study(scenario, shard=(2, 2))
    with pytest.raises(palpate.StudyError, match="trial 0 does not exist"):
        palpate.run_trial(scenario, 0)


def test_an_error_in_the_progress_callback_stops_the_study_and_is_raised(scenario):
    def broken(done, total):
        if done > 0:
            raise RuntimeError("callback broke")

    with pytest.raises(RuntimeError, match="callback broke"):
        palpate.run_study(scenario, trials=[1, 2], progress=broken)


def test_the_gil_is_released_while_a_trial_runs(scenario):
    ticks = 0
    done = threading.Event()

    def trial():
        palpate.run_trial(scenario, 3)
        done.set()

    worker = threading.Thread(target=trial)
    started = time.perf_counter()
    worker.start()
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    worker.join()
    elapsed = time.perf_counter() - started
    # With the GIL held for the whole trial this loop could not run until it
    # ended; released, it ticks about once a millisecond throughout.
    assert elapsed > 0.1
    assert ticks > 0.25 * elapsed / 0.001, (ticks, elapsed)
