"""Runs from several Python threads fly at once (the GIL is released while they fly) and
give the same flights as runs one after the other."""
import os
import subprocess
import threading
import time

import numpy as np

import hexsim

RUNS = 2
DURATION_S = 20


def fly(scenario, out_dirs):
    return [hexsim.run(scenario, d, seed=10 + i) for i, d in enumerate(out_dirs)]


def test_threads_fly_in_parallel_and_repeat_the_serial_flights(tmp_path, short_hover_path):
    scenario = hexsim.Scenario.load(short_hover_path).set("duration_s", DURATION_S)

    start = time.monotonic()
    serial = fly(scenario, [tmp_path / ("serial_%d" % i) for i in range(RUNS)])
    serial_s = time.monotonic() - start

    threaded = [None] * RUNS
    errors = []

    def worker(i):
        try:
            threaded[i] = hexsim.run(scenario, tmp_path / ("thread_%d" % i), seed=10 + i)
        except Exception as e:  # reported below, with the thread's index
            errors.append((i, e))

    threads = [threading.Thread(target=worker, args=(i,)) for i in range(RUNS)]
    start = time.monotonic()
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    threaded_s = time.monotonic() - start

    # For reference, the same runs as `hexsim run` processes, at once: what the machine
    # gives two flights now (the cores may be shared with other work).
    path = tmp_path / "scenario.yaml"
    path.write_text(scenario.yaml())
    start = time.monotonic()
    processes = [subprocess.Popen([hexsim.default_hexsim_path(), "run", str(path), "--quiet", "--seed", str(10 + i),
                                   "--out", str(tmp_path / ("process_%d" % i))], stdout=subprocess.DEVNULL)
                 for i in range(RUNS)]
    codes = [p.wait() for p in processes]
    processes_s = time.monotonic() - start

    print("\n%d runs of %d s: serial %.2f s, %d threads %.2f s (speed-up %.2fx), %d processes %.2f s "
          "(speed-up %.2fx), %d cores, load %.1f" % (
              RUNS, DURATION_S, serial_s, RUNS, threaded_s, serial_s / threaded_s, RUNS, processes_s,
              serial_s / processes_s, os.cpu_count(), os.getloadavg()[0]))
    assert codes == [0] * RUNS
    assert not errors, errors
    for a, b in zip(serial, threaded):
        assert a.passed and b.passed
        # Lockstep runs repeat exactly, whichever thread flew them.
        np.testing.assert_array_equal(a.truth, b.truth)
        np.testing.assert_array_equal(a.estimate, b.estimate)
    for i, a in enumerate(serial):
        np.testing.assert_array_equal(a.truth, hexsim.load_run(tmp_path / ("process_%d" % i)).truth)
    # Different seeds, different flights.
    assert not np.array_equal(serial[0].truth["n_m"], serial[1].truth["n_m"])


def test_the_main_thread_runs_python_while_a_run_flies(tmp_path, short_hover_path):
    scenario = hexsim.Scenario.load(short_hover_path).set("duration_s", 4)
    done = threading.Event()
    result = []
    thread = threading.Thread(target=lambda: (result.append(hexsim.run(scenario, tmp_path / "bg")), done.set()))
    thread.start()
    ticks = 0
    while not done.is_set():
        ticks += 1  # only runs if the flight released the GIL
        time.sleep(0.001)
    thread.join()
    assert result[0].passed
    assert ticks > 10


def test_videos_of_runs_on_two_threads(tmp_path, short_hover_path):
    scenario = hexsim.Scenario.load(short_hover_path).set("duration_s", 2)
    scenario.set("render", {"size": [160, 120], "fps": 10, "overlays": False})
    runs, errors = [None, None], []

    def worker(i):
        try:
            runs[i] = hexsim.run(scenario, tmp_path / ("video_%d" % i), seed=i + 1, video=True)
        except Exception as e:
            errors.append(e)

    threads = [threading.Thread(target=worker, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors, errors
    for run in runs:
        assert run.video is not None
        with open(run.video, "rb") as f:
            head = f.read(12)
        assert head[4:8] == b"ftyp"  # an MP4 file
        assert os.path.getsize(run.video) > 1000
