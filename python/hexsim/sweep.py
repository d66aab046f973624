"""Monte Carlo sweeps (docs/sweeps.md) from a sweep file or a dict, their results as a
pandas.DataFrame."""

import json
import os

from . import _hexsim
from ._errors import InputError
from .run import default_fsw_path, default_hexsim_path
from .scenario import Scenario

# The file a sweep given as a dict is written to, and the folder of the scenarios it
# gives as Scenario objects or dicts, in the sweep directory.
SWEEP_FILE = "sweep.yaml"
INPUTS_DIR = "inputs"


def sweep(sweep_or_path, out_dir, jobs=1, *, shard=None, fsw=None, hexsim=None, gs_key=None,
          insecure_gs=False, progress=False):
    """Runs a sweep as `hexsim sweep` does and returns runs.csv as a pandas.DataFrame, with
    summary.json as a dict in its attrs["summary"] (and attrs "dir", "pass").

    sweep_or_path: a sweep file, or a dict of the same structure. In a dict, `scenarios`
      lists paths (relative to the working directory), Scenario objects or scenario
      dicts; the sweep is written to OUT_DIR/sweep.yaml and the scenarios that are not
      paths to OUT_DIR/inputs/NAME.yaml (each with its overrides applied; its name is
      the file's stem, the sweep's name for it).
    jobs: runs at once, each a `hexsim run` process (as the CLI's sweep flies them).
    shard: (i, n) flies only the runs whose index % n == i and returns None; merge the
      shards with merge_sweep(out_dir).
    fsw: the hexfsw executable of every run; hexsim: the hexsim executable that flies
      them (default: the build's or installation's); gs_key, insecure_gs: as the CLI's
      flags; progress: a progress line on stderr.

    A sweep directory that holds results of the same sweep keeps them (a resumed sweep).
    Raises InputError naming the sweep file, line and key (or the scenario and point),
    and when out_dir holds another sweep.
    """
    out_dir = os.fspath(out_dir)
    if isinstance(sweep_or_path, dict):
        path = _write_sweep(sweep_or_path, out_dir)
    elif isinstance(sweep_or_path, (str, os.PathLike)):
        path = os.fspath(sweep_or_path)
    else:
        raise TypeError("a sweep is a path or a dict, got " + type(sweep_or_path).__name__)
    if not isinstance(jobs, int) or jobs < 1:
        raise InputError("jobs %r: must be a whole number >= 1" % (jobs,))
    i, n = (0, 1) if shard is None else shard
    if not (0 <= i < n):
        raise InputError("shard %r: must be (i, n) with 0 <= i < n" % (shard,))
    hexsim = os.fspath(hexsim) if hexsim is not None else default_hexsim_path()
    if not os.access(hexsim, os.X_OK):
        raise InputError("hexsim %s: no such executable" % hexsim)
    fsw = os.fspath(fsw) if fsw is not None else ""
    result = _hexsim.sweep(path, out_dir, jobs, i, n, hexsim, fsw,
                           os.fspath(gs_key) if gs_key is not None else "", bool(insecure_gs), bool(progress))
    if shard is not None:
        return None
    return _frame(out_dir, result)


def merge_sweep(out_dir):
    """Merges the results of a sweep whose shards have run (`hexsim sweep merge`): the
    DataFrame sweep() returns. Raises InputError when runs have no result yet, naming
    how many."""
    out_dir = os.fspath(out_dir)
    return _frame(out_dir, _hexsim.merge_sweep(out_dir))


def load_sweep(out_dir):
    """The results of a finished sweep directory (runs.csv, summary.json) as sweep()
    returns them, without running or merging anything."""
    out_dir = os.fspath(out_dir)
    for name in ("runs.csv", "summary.json"):
        if not os.path.exists(os.path.join(out_dir, name)):
            raise InputError("%s: no %s (the sweep has not been merged)" % (out_dir, name))
    with open(os.path.join(out_dir, "summary.json")) as f:
        summary = json.load(f)
    return _frame(out_dir, {"complete": True, "pass": summary.get("pass", False), "missing": [],
                            "summary": summary})


def _frame(out_dir, result):
    import pandas as pd
    if not result["complete"]:
        missing = result["missing"]
        raise InputError("%s: %d runs have no result yet (runs %s%s)" % (
            out_dir, len(missing), ", ".join(str(r) for r in missing[:20]), ", ..." if len(missing) > 20 else ""))
    frame = pd.read_csv(os.path.join(out_dir, "runs.csv"))
    frame.attrs["summary"] = result["summary"]
    frame.attrs["pass"] = bool(result["pass"])
    frame.attrs["dir"] = out_dir
    return frame


def _write_sweep(spec, out_dir):
    spec = dict(spec)
    scenarios = spec.get("scenarios")
    if isinstance(scenarios, (list, tuple)):
        written = []
        for entry in scenarios:
            if isinstance(entry, (str, os.PathLike)):
                written.append(os.path.abspath(os.fspath(entry)))
                continue
            scenario = entry if isinstance(entry, Scenario) else Scenario.from_dict(entry)
            os.makedirs(os.path.join(out_dir, INPUTS_DIR), exist_ok=True)
            path = os.path.abspath(os.path.join(out_dir, INPUTS_DIR, scenario.name + ".yaml"))
            _write_if_changed(path, scenario.yaml())
            written.append(path)
        spec["scenarios"] = written
    os.makedirs(out_dir, exist_ok=True)
    path = os.path.join(out_dir, SWEEP_FILE)
    _write_if_changed(path, _hexsim.yaml_text(spec) + "\n")
    return path


def _write_if_changed(path, text):
    if os.path.exists(path):
        with open(path) as f:
            if f.read() == text:
                return
    with open(path, "w") as f:
        f.write(text)
