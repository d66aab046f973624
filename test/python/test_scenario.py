"""Scenario.load / from_dict / set: the C++ reader's validation and messages."""
import re

import pytest

import hexsim


def test_load_reads_the_file(short_hover_path):
    s = hexsim.Scenario.load(short_hover_path)
    assert s.name == "short_hover"
    assert s.duration_s == 5.0
    assert s.seed == 3
    assert s.file == short_hover_path


def test_set_changes_a_value_and_keeps_the_override(short_hover_path):
    s = hexsim.Scenario.load(short_hover_path).set("duration_s", 7.5).set("seed", 11)
    assert s.duration_s == 7.5
    assert s.seed == 11
    assert s.overrides == ["duration_s=7.5", "seed=11"]


def test_set_of_a_list_and_an_fsw_key(short_hover_path):
    s = hexsim.Scenario.load(short_hover_path)
    s.set("fsw.control.lqr.q_pos_per_m2", [2.0, 2.0, 3.0])
    assert "q_pos_per_m2: [2, 2, 3]" in s.fsw_yaml.replace(".0", "")


def test_bad_key_in_a_file_names_file_line_and_key(tmp_path, short_hover_path):
    text = open(short_hover_path).read().replace("seed: 3\n", "seed: 3\ndurration_s: 4\n")
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    line = text.splitlines().index("durration_s: 4") + 1
    with pytest.raises(hexsim.ScenarioError) as error:
        hexsim.Scenario.load(path)
    message = str(error.value)
    assert message.startswith("%s:%d:" % (path, line)), message
    assert "durration_s" in message


def test_out_of_range_value_names_the_key(tmp_path, short_hover_path):
    text = open(short_hover_path).read().replace("duration_s: 5", "duration_s: -5")
    path = tmp_path / "negative.yaml"
    path.write_text(text)
    with pytest.raises(hexsim.ScenarioError, match=r"negative\.yaml:\d+: .*duration_s"):
        hexsim.Scenario.load(path)


def test_bad_set_names_the_override_and_leaves_the_scenario(short_hover_path):
    s = hexsim.Scenario.load(short_hover_path).set("duration_s", 6)
    with pytest.raises(hexsim.ScenarioError) as error:
        s.set("imu.gyro_lowpass_hzz", 5)
    assert str(error.value) == "--set imu.gyro_lowpass_hzz=5: key 'imu.gyro_lowpass_hzz': unknown key"
    assert s.overrides == ["duration_s=6"]
    assert s.duration_s == 6.0


def test_scenario_errors_are_input_errors_and_value_errors(short_hover_path):
    with pytest.raises(ValueError):
        hexsim.Scenario.load(short_hover_path).set("duration_s", "not a number")
    assert issubclass(hexsim.ScenarioError, hexsim.InputError)


def test_missing_file_raises(tmp_path):
    with pytest.raises(hexsim.ScenarioError, match="no_such.yaml"):
        hexsim.Scenario.load(tmp_path / "no_such.yaml")


def test_from_dict_equals_the_file(short_hover_path):
    d = {
        "name": "short_hover", "duration_s": 5, "seed": 3,
        "initial": {"position_ned_m": [0.0, 0.0, 0.0], "on_floor": True},
        "rc": {"arm_s": 0.5, "throttle_unit": 220},
        "fsw": {"flight": {"trajectory": [
            {"type": "takeoff", "height_m": 1.0, "max_climb_speed_m_s": 0.5},
            {"type": "hover", "duration_s": 3600.0},
            {"type": "land", "descent_speed_m_s": 0.3, "touchdown_speed_m_s": 0.1, "sink_m": 0.05}]}},
        "metrics": {"start_s": 3},
        "expect": {"counts.camera_fused": {"min": 20}, "estimation.d.std": {"max": 0.05}},
    }
    from_dict = hexsim.Scenario.from_dict(d)
    from_file = hexsim.Scenario.load(short_hover_path)
    # The effective scenarios agree but for the description and the file they name.
    strip = lambda text: [l for l in text.splitlines() if not l.startswith(("description", "  ", "#"))]
    assert strip(from_dict.effective_yaml()) == strip(from_file.effective_yaml())


def test_from_dict_bad_key_names_the_name_line_and_key():
    with pytest.raises(hexsim.ScenarioError) as error:
        hexsim.Scenario.from_dict({"name": "x", "duration_s": 3, "no_such_key": 1}, name="trial.yaml")
    assert re.match(r"trial\.yaml:\d+: .*no_such_key", str(error.value)), str(error.value)


def test_from_dict_rejects_what_yaml_cannot_hold():
    with pytest.raises(hexsim.InputError, match="duration_s"):
        hexsim.Scenario.from_dict({"name": "x", "duration_s": float("nan")})
    with pytest.raises(hexsim.InputError, match="initial"):
        hexsim.Scenario.from_dict({"name": "x", "initial": object()})


def test_dispersions_are_drawn_for_the_seed(short_hover_path):
    s = hexsim.Scenario.load(short_hover_path, overrides={"dispersions": {"vehicle.mass_kg": {"uniform": [1.9, 2.1]}}})
    a = s.dispersed
    b = s.copy().set("seed", 4).dispersed
    assert set(a) == {"vehicle.mass_kg"}
    assert a != b
    assert 1.9 <= float(a["vehicle.mass_kg"]) <= 2.1


def test_a_pickled_scenario_loads_again_with_its_overrides(short_hover_path):
    import pickle
    s = hexsim.Scenario.load(short_hover_path).set("duration_s", 6).set("seed", 9)
    back = pickle.loads(pickle.dumps(s))
    assert back.overrides == s.overrides
    assert back.effective_yaml() == s.effective_yaml()
    d = hexsim.Scenario.from_dict({"name": "from_dict", "duration_s": 2}, name="trial")
    assert pickle.loads(pickle.dumps(d)).effective_yaml() == d.effective_yaml()
