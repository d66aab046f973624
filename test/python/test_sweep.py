"""hexsim.sweep from a file and from a dict: runs.csv as a DataFrame, summary.json as a
dict; a resumed sweep keeps its runs."""
import json
import os

import pandas as pd
import pytest

import hexsim


def sweep_dict(short_hover_path):
    return {
        "name": "py_points",
        "scenarios": [short_hover_path],
        "seeds": [1, 2],
        "dispersions": {"vehicle.mass_kg": {"uniform": {"scale": [0.95, 1.05]}}},
        "points": {
            "nominal": {},
            "stiff": {"fsw.control.lqr.q_pos_per_m2": [8, 8, 12]},
        },
        "metrics": ["estimation.d.std", "counts.camera_fused"],
    }


def test_sweep_from_a_dict(tmp_path, short_hover_path):
    out = tmp_path / "sweep"
    frame = hexsim.sweep(sweep_dict(short_hover_path), out, jobs=2)
    assert isinstance(frame, pd.DataFrame)
    assert frame.equals(pd.read_csv(out / "runs.csv"))
    assert len(frame) == 4
    assert list(frame["point"]) == ["nominal", "nominal", "stiff", "stiff"]
    assert list(frame["seed"]) == [1, 2, 1, 2]
    assert "dispersed.vehicle.mass_kg" in frame.columns
    assert frame["pass"].tolist() == [1, 1, 1, 1]
    with open(out / "summary.json") as f:
        assert frame.attrs["summary"] == json.load(f)
    assert frame.attrs["pass"] is True
    # The stiff point flew its override.
    with open(out / "scenarios" / "short_hover.stiff.yaml") as f:
        assert "q_pos_per_m2" in f.read()
    # Again: every run is kept, the results are the same bytes.
    before = (out / "runs.csv").read_bytes()
    again = hexsim.sweep(sweep_dict(short_hover_path), out, jobs=2)
    assert (out / "runs.csv").read_bytes() == before
    assert again.equals(frame)
    assert hexsim.load_sweep(out).equals(frame)


def test_sweep_with_scenario_objects_and_shards(tmp_path, short_hover_path):
    scenario = hexsim.Scenario.load(short_hover_path).set("duration_s", 3).set("expect", {})
    spec = {"name": "py_objects", "scenarios": [scenario], "runs": 2}
    out = tmp_path / "sharded"
    assert hexsim.sweep(spec, out, shard=(0, 2)) is None
    with pytest.raises(hexsim.InputError, match="1 runs have no result yet"):
        hexsim.merge_sweep(out)
    assert hexsim.sweep(spec, out, shard=(1, 2)) is None
    frame = hexsim.merge_sweep(out)
    assert list(frame["seed"]) == [1, 2]
    assert os.path.exists(out / "inputs" / "short_hover.yaml")


def test_sweep_from_a_file(tmp_path, short_hover_path):
    path = tmp_path / "hover.sweep.yaml"
    path.write_text("name: from_file\nscenarios: [%s]\nruns: 1\n" % short_hover_path)
    frame = hexsim.sweep(path, tmp_path / "from_file")
    assert len(frame) == 1 and frame["pass"].tolist() == [1]


def test_a_bad_sweep_key_names_file_line_and_key(tmp_path, short_hover_path):
    spec = sweep_dict(short_hover_path)
    spec["runz"] = 3
    out = tmp_path / "bad"
    with pytest.raises(hexsim.InputError) as error:
        hexsim.sweep(spec, out)
    message = str(error.value)
    assert message.startswith(str(out / "sweep.yaml") + ":"), message
    assert "runz" in message


def test_a_directory_of_another_sweep_is_refused(tmp_path, short_hover_path):
    out = tmp_path / "taken"
    spec = {"name": "first", "scenarios": [short_hover_path], "runs": 1, "points": {"a": {"duration_s": 2}}}
    hexsim.sweep(spec, out)
    spec["points"] = {"a": {"duration_s": 3}}
    with pytest.raises(hexsim.InputError):
        hexsim.sweep(spec, out)
