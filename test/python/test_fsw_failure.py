"""A hexfsw that exits or is killed during a run raises FlightSoftwareError with its exit
and the tail of its stderr; the logs stay."""
import os
import signal
import threading
import time

import pytest

import hexsim


def children_mentioning(needle):
    """Our child processes whose command line mentions `needle`."""
    found = []
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            with open("/proc/%s/stat" % pid) as f:
                ppid = int(f.read().rsplit(")", 1)[1].split()[1])
            with open("/proc/%s/cmdline" % pid, "rb") as f:
                cmdline = f.read().replace(b"\0", b" ").decode(errors="replace")
        except (OSError, IndexError, ValueError):
            continue
        if ppid == os.getpid() and needle in cmdline:
            found.append(int(pid))
    return found


def truth_rows(run_dir):
    try:
        with open(os.path.join(run_dir, "truth.csv")) as f:
            return sum(1 for _ in f) - 1
    except OSError:
        return 0


def test_a_killed_hexfsw_raises_flight_software_error(tmp_path, short_hover_path):
    run_dir = str(tmp_path / "killed")
    scenario = hexsim.Scenario.load(short_hover_path).set("duration_s", 600)
    raised = []

    def fly():
        try:
            hexsim.run(scenario, run_dir)
        except BaseException as e:
            raised.append(e)

    thread = threading.Thread(target=fly)
    thread.start()
    # Two simulated seconds flown (truth.csv is flushed every second), then SIGKILL.
    deadline = time.monotonic() + 60
    while truth_rows(run_dir) < 400 and time.monotonic() < deadline and thread.is_alive():
        time.sleep(0.01)
    fsw = children_mentioning(run_dir)
    assert len(fsw) == 1, "hexfsw child of this process not found: %s" % fsw
    os.kill(fsw[0], signal.SIGKILL)
    thread.join(60)
    assert not thread.is_alive()
    assert len(raised) == 1
    error = raised[0]
    assert isinstance(error, hexsim.FlightSoftwareError), repr(error)
    assert error.exit_code == -signal.SIGKILL
    assert error.signal == signal.SIGKILL
    assert "hexfsw crashed at t=" in str(error)
    assert "killed by signal" in str(error)
    assert isinstance(error.stderr_tail, str)
    assert error.run_dir == run_dir
    assert os.path.exists(os.path.join(run_dir, "estimate.csv"))
    assert not os.path.exists(os.path.join(run_dir, "metrics.json"))
    assert children_mentioning(run_dir) == []
    # The logs up to the kill are there.
    assert len(hexsim.load_run(run_dir).truth) >= 400


def test_a_bad_fsw_override_is_refused_when_set_naming_the_override_and_the_key(tmp_path, short_hover_path):
    # The fsw: block is checked by hexfsw's own reader when the scenario loads: no flight
    # starts, and the error names the override and the key as the scenario writes it.
    with pytest.raises(hexsim.ScenarioError) as error:
        hexsim.Scenario.load(short_hover_path).set("fsw.control.lqr.q_pos_per_m3", [1, 1, 1])
    assert "--set fsw.control.lqr.q_pos_per_m3=" in str(error.value)
    assert "key 'fsw.control.lqr.q_pos_per_m3': unknown key" in str(error.value)


def test_sigint_ends_the_run_with_keyboard_interrupt_and_gives_pythons_handler_back(tmp_path, short_hover_path):
    run_dir = str(tmp_path / "interrupted")
    scenario = hexsim.Scenario.load(short_hover_path).set("duration_s", 600)
    raised = []

    def fly():
        try:
            hexsim.run(scenario, run_dir)
        except BaseException as e:
            raised.append(e)

    thread = threading.Thread(target=fly)
    thread.start()
    deadline = time.monotonic() + 60
    while truth_rows(run_dir) < 400 and time.monotonic() < deadline and thread.is_alive():
        time.sleep(0.01)
    assert thread.is_alive()
    # While a run flies, SIGINT is the run's: it stops, the interpreter goes on.
    os.kill(os.getpid(), signal.SIGINT)
    thread.join(60)
    assert len(raised) == 1 and isinstance(raised[0], KeyboardInterrupt), raised
    assert "interrupted by" in str(raised[0])
    assert children_mentioning(run_dir) == []
    # Once no run flies, SIGINT is Python's again.
    with pytest.raises(KeyboardInterrupt):
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(5)
