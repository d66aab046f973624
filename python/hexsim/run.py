"""Closed-loop runs and run directories (docs/run_outputs.md) as numpy and pandas."""

import collections
import json
import math
import os
import re

import numpy as np

from . import _hexsim, _paths
from ._errors import FlightSoftwareError, HexsimError, InputError, OutputError
from .scenario import as_scenario

# Exit codes of `hexsim run` (sim/app/runner.h).
_EXPECT_FAILED = 1
_FSW_FAILED = 3
_CANNOT_WRITE = 4
_INTERRUPTED = 130

# The CSV logs of a run directory, by the name of their Run attribute.
TABLES = ("truth", "estimate", "control", "camera")

Event = collections.namedtuple("Event", "t_s level source message log")
Event.__doc__ = """One line of events.log (log "fsw") or sim_events.log (log "sim"); t_s on sim time."""


def default_fsw_path():
    """hexfsw next to the hexsim executable, as `hexsim run` finds it."""
    return os.path.join(_paths.BIN_DIR, "hexfsw")


def default_hexsim_path():
    """The hexsim executable a sweep's runs are flown by."""
    return os.path.join(_paths.BIN_DIR, "hexsim")


def default_fsw_config_path():
    """The base hexfsw config, fsw/config/default.yaml of the source tree."""
    return _hexsim.default_fsw_config_path()


def default_room_model_path():
    """The room model, models/mocap_room.xml of the source tree."""
    return _hexsim.default_room_model_path()


def run(scenario, out_dir, seed=None, video=False, *, fsw=None, fsw_config=None, timeout_s=None,
        realtime=False, gs_key=None, insecure_gs=False, gs_capture=None):
    """Flies `scenario` (a Scenario, a path or a dict) closed-loop with hexfsw, as
    `hexsim run` does, and writes the run directory `out_dir`. The GIL is released while
    it flies: runs started from several threads fly at once (each its own out_dir).

    seed: the scenario's seed instead of its own (its dispersions are drawn for it).
    video: render out_dir/video.mp4 from the logs afterwards (also when the scenario's
      render.enabled); videos render one at a time.
    fsw, fsw_config: the hexfsw executable (default: next to hexsim) and its base config
      (default: fsw/config/default.yaml); timeout_s: the wall-clock limit on any wait for
      hexfsw (default: RunConfig's, as `hexsim run --timeout`); realtime, gs_key, insecure_gs, gs_capture: as `hexsim run`'s flags.

    Returns a Run; a flight whose expect bounds failed is a Run with passed False.
    Raises ScenarioError or InputError for bad input, FlightSoftwareError when hexfsw
    exited, crashed or stopped answering, OutputError when a file of the run directory
    could not be written, KeyboardInterrupt on SIGINT (which ends every
    run in flight).
    """
    scenario = as_scenario(scenario)
    fsw = os.fspath(fsw) if fsw is not None else default_fsw_path()
    if not os.access(fsw, os.X_OK):
        raise InputError("fsw %s: no such executable" % fsw)
    if seed is not None and (isinstance(seed, bool) or int(seed) != seed or seed < 0):
        raise InputError("seed %r: must be a whole number >= 0" % (seed,))
    out_dir = os.fspath(out_dir)
    if timeout_s is None:
        timeout_s = _hexsim.DEFAULT_ANSWER_TIMEOUT_S
    outcome = _hexsim.run(scenario._impl, out_dir, None if seed is None else int(seed), bool(video), fsw,
                          os.fspath(fsw_config) if fsw_config is not None else "", float(timeout_s),
                          bool(realtime), os.fspath(gs_key) if gs_key is not None else "", bool(insecure_gs),
                          os.fspath(gs_capture) if gs_capture is not None else "")
    code = outcome["exit_code"]
    if code == _FSW_FAILED:
        if outcome["fsw_signaled"]:
            exit_code, signal = -outcome["fsw_signal"], outcome["fsw_signal"]
        elif outcome["fsw_exited"]:
            exit_code, signal = outcome["fsw_exit_code"], None
        else:
            exit_code, signal = None, None
        raise FlightSoftwareError(outcome["message"], exit_code=exit_code, signal=signal,
                                  stderr_tail=outcome["fsw_stderr_tail"], run_dir=out_dir)
    if code == _CANNOT_WRITE:
        raise OutputError(outcome["message"])
    if code == _INTERRUPTED:
        raise KeyboardInterrupt(outcome["message"])
    if outcome["render_code"] > 0:
        raise HexsimError("%s: the flight completed but its video failed (hexsim render's exit code %d)"
                          % (out_dir, outcome["render_code"]))
    return Run(out_dir, outcome)


def load_run(run_dir):
    """The run directory `run_dir` as a Run: one `hexsim run` wrote, or the log folder of a
    real flight (hexfsw's --log: estimate.csv, control.csv, camera.csv, events.log; no
    truth.csv, so truth is None and the metrics hold what hexfsw's logs give). Raises
    InputError when it holds neither."""
    run_dir = os.fspath(run_dir)
    if not os.path.isdir(run_dir):
        raise InputError("%s: no such run directory" % run_dir)
    if not any(os.path.exists(os.path.join(run_dir, t + ".csv")) for t in TABLES):
        raise InputError("%s: not a run directory (no truth.csv, estimate.csv, control.csv or camera.csv)"
                         % run_dir)
    return Run(run_dir, None)


class Run:
    """A run directory: its metrics, logs as numpy structured arrays (one field per CSV
    column, in the file's order; text columns such as `mode` and `status` as str), and
    events.

    The arrays hold the files' values as written: hexfsw's times (t_s of estimate,
    control and camera) are on sim time in lockstep runs, and on CLOCK_MONOTONIC in
    --realtime runs and real flights (fsw_time_at_sim_zero_s maps them).
    """

    def __init__(self, run_dir, outcome):
        self.dir = run_dir
        self._outcome = outcome
        self._tables = {}
        self._metrics = None

    # What the run itself reported (None for a loaded directory).
    @property
    def exit_code(self):
        """`hexsim run`'s exit code: 0 passed, 1 an expect bound failed (None when loaded)."""
        return self._outcome["exit_code"] if self._outcome else None

    @property
    def passed(self):
        """True when the flight completed and every expect bound held (metrics' `pass`)."""
        return bool(self.metrics.get("pass", False))

    @property
    def seed(self):
        return self._outcome["seed"] if self._outcome else self.metrics.get("seed")

    @property
    def wall_time_s(self):
        """Wall time of the whole run (start-up, flight, shutdown); None when loaded."""
        return self._outcome["wall_time_s"] if self._outcome else None

    @property
    def sim_time_s(self):
        return self._outcome["sim_time_s"] if self._outcome else None

    @property
    def fsw_peak_rss_mb(self):
        return self._outcome["fsw_peak_rss_mb"] if self._outcome else None

    @property
    def video(self):
        """The path of video.mp4, or None when the run has none."""
        path = os.path.join(self.dir, "video.mp4")
        return path if os.path.exists(path) else None

    @property
    def is_simulated(self):
        """True for a run hexsim flew (a truth.csv), False for a real flight's logs."""
        return os.path.exists(os.path.join(self.dir, "truth.csv"))

    @property
    def metrics(self):
        """metrics.json as a dict. For a real flight's logs: what hexfsw's logs give, the
        camera rows by status and hexfsw's counters under `counts`, and the seconds per
        control mode under `modes`."""
        if self._metrics is None:
            # The file's values (a statistic without samples is null there, None here),
            # so that a run and the same directory loaded again agree.
            if os.path.exists(os.path.join(self.dir, "metrics.json")):
                with open(os.path.join(self.dir, "metrics.json")) as f:
                    self._metrics = json.load(f)
            else:
                self._metrics = self._log_metrics()
        return self._metrics

    def metric(self, path):
        """The metric at the dotted `path` of metrics (for example "tracking.n.std", as
        expect bounds and sweeps name them) as a float: NaN when it is absent or null."""
        value = self.metrics
        for part in path.split("."):
            if not isinstance(value, dict) or part not in value:
                return math.nan
            value = value[part]
        if isinstance(value, bool):
            return float(value)
        return float(value) if isinstance(value, (int, float)) else math.nan

    def _log_metrics(self):
        counts = {}
        camera = os.path.join(self.dir, "camera.csv")
        if os.path.exists(camera):
            counts.update(_hexsim.camera_statuses(camera))
        counts.update(_hexsim.fsw_counters(os.path.join(self.dir, "events.log")))
        metrics = {"counts": counts}
        if self.control is not None and len(self.control) > 1:
            t, modes = self.control["t_s"], self.control["mode"]
            dt = np.diff(t)
            metrics["modes"] = {m: float(dt[modes[:-1] == m].sum()) for m in np.unique(modes)}
        return metrics

    @property
    def fsw_time_at_sim_zero_s(self):
        """hexfsw's log time at sim time 0 (0 for lockstep runs; fsw_clock.json)."""
        return _hexsim.fsw_time_at_sim_zero_s(self.dir)

    def table(self, name):
        """The CSV log `name` (truth, estimate, control, camera, or any NAME.csv of the
        directory) as a numpy structured array, or None when the file is absent. Raises
        InputError naming the file and line of a malformed row (a cut-short last line,
        from a killed run, is dropped)."""
        if name not in self._tables:
            path = os.path.join(self.dir, name + ".csv")
            self._tables[name] = read_csv(path) if os.path.exists(path) else None
        return self._tables[name]

    @property
    def truth(self):
        """truth.csv (hexsim's true state at the MoCap rate), or None for a real flight."""
        return self.table("truth")

    @property
    def estimate(self):
        """estimate.csv (hexfsw's EKF output)."""
        return self.table("estimate")

    @property
    def control(self):
        """control.csv (reference, commands, mode)."""
        return self.table("control")

    @property
    def camera(self):
        """camera.csv (every MoCap pose hexfsw received, with its fusion status)."""
        return self.table("camera")

    @property
    def events(self):
        """events.log and sim_events.log as Events, merged in time order."""
        offset = self.fsw_time_at_sim_zero_s
        events = _read_events(os.path.join(self.dir, "events.log"), "fsw", offset)
        events += _read_events(os.path.join(self.dir, "sim_events.log"), "sim", 0.0)
        events.sort(key=lambda e: e.t_s)
        return events

    def to_pandas(self, table=None):
        """A log as a pandas.DataFrame (`table` one of TABLES or another NAME.csv), or
        without `table` a dict of every log the directory has, by name."""
        import pandas as pd
        if table is not None:
            array = self.table(table)
            if array is None:
                raise InputError("%s: no %s.csv" % (self.dir, table))
            return pd.DataFrame.from_records(array)
        return {name: pd.DataFrame.from_records(self.table(name)) for name in TABLES
                if self.table(name) is not None}

    def __repr__(self):
        return "Run(%r, passed=%s)" % (self.dir, self.passed)


def read_csv(path):
    """A CSV log (header line and rows, as hexsim and hexfsw write them) as a numpy
    structured array, with the C++ reader the metrics use. Raises InputError naming the
    file (and line) when it is missing or malformed."""
    names, columns, _ = _hexsim.read_csv(os.fspath(path))
    fields = []
    for name in names:
        column = columns[name]
        if isinstance(column, np.ndarray):
            fields.append((name, np.float64))
        else:
            fields.append((name, "U%d" % max([1] + [len(v) for v in column])))
    rows = len(columns[names[0]]) if names else 0
    array = np.empty(rows, dtype=fields)
    for name in names:
        array[name] = columns[name]
    return array


_EVENT = re.compile(r"^(\S+) (\S+) ([^:]+): (.*)$")


def _read_events(path, log, offset_s):
    # A line without the "t_s LEVEL source: " head carries on the one before it.
    events = []
    if not os.path.exists(path):
        return events
    with open(path, errors="replace") as f:
        for line in f:
            line = line.rstrip("\n")
            match = _EVENT.match(line)
            try:
                t_s = float(match.group(1)) - offset_s if match else math.nan
            except ValueError:
                match = None
            if match:
                events.append(Event(t_s, match.group(2), match.group(3), match.group(4), log))
            elif line:
                last = events[-1] if events else Event(0.0, "", "", "", log)
                events.append(Event(last.t_s, last.level, last.source, line, log))
    return events
