"""load_run on the log folder of a real flight: hexfsw's own files, no truth.csv."""
import os
import shutil

import numpy as np
import pytest

import hexsim

# What hexfsw writes into its --log folder (docs/run_outputs.md: written by hexfsw).
FSW_FILES = ("fsw.yaml", "estimate.csv", "control.csv", "camera.csv", "events.log")


@pytest.fixture(scope="module")
def flight_logs(short_run, tmp_path_factory):
    """hexfsw's log folder of the short flight, without anything hexsim wrote."""
    logs = tmp_path_factory.mktemp("flight") / "logs"
    logs.mkdir()
    for name in FSW_FILES:
        shutil.copy(os.path.join(short_run.dir, name), logs / name)
    return str(logs)


def test_arrays_of_a_flight_log_folder(flight_logs, short_run):
    run = hexsim.load_run(flight_logs)
    assert not run.is_simulated
    assert run.truth is None
    for table in ("estimate", "control", "camera"):
        np.testing.assert_array_equal(getattr(run, table), getattr(short_run, table))
    assert set(run.to_pandas()) == {"estimate", "control", "camera"}
    with pytest.raises(hexsim.InputError, match="no truth.csv"):
        run.to_pandas("truth")


def test_metrics_of_a_flight_log_folder_come_from_hexfsws_logs(flight_logs, short_run):
    run = hexsim.load_run(flight_logs)
    counts = run.metrics["counts"]
    for key in ("camera_fused", "camera_gated", "camera_stale", "camera_duplicate"):
        assert counts[key] == short_run.metrics["counts"][key], key
    assert "tracking" not in run.metrics and "estimation" not in run.metrics
    # Seconds per mode from control.csv, as the simulated run's metrics count them.
    modes = run.metrics["modes"]
    assert set(modes) <= set(short_run.metrics["modes"])
    for mode, seconds in modes.items():
        assert seconds == pytest.approx(short_run.metrics["modes"][mode], abs=0.05), mode
    assert run.passed is False
    assert run.exit_code is None


def test_events_of_a_flight_log_folder(flight_logs):
    events = hexsim.load_run(flight_logs).events
    assert events and {e.log for e in events} == {"fsw"}


def test_a_cut_short_last_line_is_dropped(flight_logs, tmp_path):
    logs = tmp_path / "cut"
    shutil.copytree(flight_logs, logs)
    text = (logs / "estimate.csv").read_text()
    full_rows = len(text.splitlines()) - 1
    (logs / "estimate.csv").write_text(text[:-20])  # a kill mid-row
    assert len(hexsim.load_run(logs).estimate) == full_rows - 1
