"""hexsim from Python: scenarios, closed-loop runs with hexfsw, run directories as numpy
and pandas, Monte Carlo sweeps (docs/python.md).

    import hexsim
    s = hexsim.Scenario.load("scenarios/demo.yaml").set("duration_s", 5)
    run = hexsim.run(s, "runs/py_demo", seed=3)
    run.metrics["tracking"]["n"]["std"], run.estimate["n_m"], run.truth["n_m"]
"""

from ._errors import FlightSoftwareError, HexsimError, InputError, ModelError, OutputError, ScenarioError
from .run import (TABLES, Event, Run, default_fsw_config_path, default_fsw_path, default_hexsim_path,
                  default_room_model_path, load_run, read_csv, run)
from .scenario import Scenario
from .sweep import load_sweep, merge_sweep, sweep

__all__ = [
    "Event", "FlightSoftwareError", "HexsimError", "InputError", "ModelError", "OutputError", "Run", "Scenario",
    "ScenarioError", "TABLES", "default_fsw_config_path", "default_fsw_path", "default_hexsim_path",
    "default_room_model_path", "load_run", "load_sweep", "merge_sweep", "read_csv", "run", "sweep",
]
