"""hexsim.run and Run: a short flight's arrays, metrics and events equal its files."""
import csv
import json
import math
import os

import numpy as np
import pytest

import hexsim


def read_csv_with_python(path):
    """The CSV file by Python's own csv module: {column: list of float or str}."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    columns = {}
    for c, name in enumerate(header):
        cells = [row[c] for row in body]
        try:
            columns[name] = [float(x) for x in cells]
        except ValueError:
            columns[name] = cells
    return header, columns


@pytest.mark.parametrize("table", hexsim.TABLES)
def test_arrays_equal_the_csv_files(short_run, table):
    array = getattr(short_run, table)
    header, columns = read_csv_with_python(os.path.join(short_run.dir, table + ".csv"))
    assert list(array.dtype.names) == header
    assert len(array) == len(columns[header[0]]) > 10
    for name in header:
        if isinstance(columns[name][0], float):
            assert array.dtype[name] == np.float64
            np.testing.assert_array_equal(array[name], np.array(columns[name]), err_msg=name)
        else:
            assert list(array[name]) == columns[name], name


def test_the_flight_passed_and_its_metrics_are_metrics_json(short_run):
    assert short_run.exit_code == 0
    assert short_run.passed
    with open(os.path.join(short_run.dir, "metrics.json")) as f:
        assert short_run.metrics == json.load(f)
    assert short_run.metrics["counts"]["camera_fused"] >= 20
    assert short_run.metric("counts.camera_fused") == short_run.metrics["counts"]["camera_fused"]
    assert short_run.metric("estimation.d.std") == short_run.metrics["estimation"]["d"]["std"]
    assert math.isnan(short_run.metric("no.such.metric"))
    assert short_run.seed == 3
    assert short_run.is_simulated
    assert short_run.sim_time_s == pytest.approx(5.0)
    assert 0 < short_run.wall_time_s < 600


def test_to_pandas_holds_the_same_values(short_run):
    frames = short_run.to_pandas()
    assert set(frames) == set(hexsim.TABLES)
    estimate = short_run.to_pandas("estimate")
    assert list(estimate.columns) == list(short_run.estimate.dtype.names)
    np.testing.assert_array_equal(estimate["n_m"].to_numpy(), short_run.estimate["n_m"])
    assert set(frames["control"]["mode"]) <= {"wait", "takeoff", "hover", "track", "land", "idle", "failsafe"}


def test_events_merge_both_logs_in_time_order(short_run):
    events = short_run.events
    assert [e.t_s for e in events] == sorted(e.t_s for e in events)
    logs = {e.log for e in events}
    assert logs == {"fsw", "sim"}
    assert any(e.log == "sim" and "hexfsw ended: exit code 0" in e.message for e in events)
    assert any(e.log == "fsw" and e.source == "config" for e in events)
    with open(os.path.join(short_run.dir, "events.log")) as f:
        fsw_lines = [l for l in f.read().splitlines() if l]
    assert len([e for e in events if e.log == "fsw"]) == len(fsw_lines)


def test_seed_override_draws_a_different_flight(tmp_path, short_hover_path):
    run = hexsim.run(short_hover_path, tmp_path / "seed7", seed=7)
    assert run.seed == 7
    assert run.metrics["seed"] == 7
    with open(os.path.join(run.dir, "scenario.yaml")) as f:
        assert "seed: 7" in f.read()


def test_a_failed_expect_bound_is_a_run_that_did_not_pass(tmp_path, short_hover_path):
    s = hexsim.Scenario.load(short_hover_path).set("expect", {"counts.camera_fused": {"min": 1e9}})
    run = hexsim.run(s, tmp_path / "failed_bound")
    assert run.exit_code == 1
    assert not run.passed
    assert any("counts.camera_fused" in f for f in run.metrics["failed"])


def test_load_run_of_the_run_directory_equals_the_run(short_run):
    loaded = hexsim.load_run(short_run.dir)
    assert loaded.metrics == short_run.metrics
    assert loaded.passed
    for table in hexsim.TABLES:
        np.testing.assert_array_equal(getattr(loaded, table), getattr(short_run, table))


def test_load_run_of_a_folder_that_is_no_run_raises(tmp_path):
    with pytest.raises(hexsim.InputError, match="not a run directory"):
        hexsim.load_run(tmp_path)
    with pytest.raises(hexsim.InputError, match="no such run directory"):
        hexsim.load_run(tmp_path / "absent")


def test_a_malformed_csv_names_file_and_line(tmp_path):
    path = tmp_path / "estimate.csv"
    path.write_text("t_s,n_m\n0.1,0.2\n0.2\n0.3,0.4\n")
    with pytest.raises(hexsim.InputError, match=r"estimate\.csv:3"):
        hexsim.read_csv(path)


def test_a_missing_fsw_raises_input_error(tmp_path, short_hover_path):
    with pytest.raises(hexsim.InputError, match="no_hexfsw"):
        hexsim.run(short_hover_path, tmp_path / "nofsw", fsw=tmp_path / "no_hexfsw")


def test_a_run_file_that_cannot_be_written_raises_output_error_naming_it(tmp_path, short_hover_path):
    out = tmp_path / "full"
    out.mkdir()
    os.symlink("/dev/full", out / "scenario.yaml")
    with pytest.raises(hexsim.OutputError, match=r"cannot write .*full/scenario\.yaml: No space left on device"):
        hexsim.run(short_hover_path, out)
