"""Runs from several Python threads fly at once (the GIL is released while they fly) and
give the same flights as runs one after the other."""
import os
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

    print("\n%d runs of %d s: serial %.2f s, %d threads %.2f s, speed-up %.2fx (%d cores)" % (
        RUNS, DURATION_S, serial_s, RUNS, threaded_s, serial_s / threaded_s, os.cpu_count()))
    assert not errors, errors
    for a, b in zip(serial, threaded):
        assert a.passed and b.passed
        # Lockstep runs repeat exactly, whichever thread flew them.
        np.testing.assert_array_equal(a.truth, b.truth)
        np.testing.assert_array_equal(a.estimate, b.estimate)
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
