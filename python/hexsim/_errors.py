"""The exceptions of hexsim. Every error of the C++ side crosses as one of them, with the
C++ message (which names the file, line and key of bad input)."""


class HexsimError(Exception):
    """Base class of every hexsim error."""


class InputError(HexsimError, ValueError):
    """Bad input: a file, a key, a value, a run directory. The message names the file,
    line and key (or the override, or the column) that is wrong."""


class ScenarioError(InputError):
    """A scenario that does not load: unknown key, wrong type, value out of range, a
    dispersion that draws a bad value. The message reads "FILE:LINE: key 'a.b': problem"
    (or "--set a.b=VALUE: key 'a.b': problem" for a value given by Scenario.set)."""


class ModelError(InputError):
    """A vehicle or room model (MJCF) that cannot be read or lacks a parameter."""


class OutputError(HexsimError, OSError):
    """A file hexsim makes could not be written: a full disk, an I/O error (`hexsim
    run`'s exit code 4). The message reads "cannot write FILE: REASON"; what was written
    before stays."""


class FlightSoftwareError(HexsimError, RuntimeError):
    """hexfsw exited, crashed or stopped answering during a run (`hexsim run`'s exit
    code 3). The run directory keeps its logs.

    Attributes:
      exit_code: hexfsw's exit status, or minus the signal that killed it (as
        subprocess.Popen.returncode has it); None when it never started.
      signal: the signal that killed it, or None.
      stderr_tail: the last lines hexfsw wrote to its stderr.
      run_dir: the run directory.
    """

    def __init__(self, message, exit_code=None, signal=None, stderr_tail="", run_dir=None):
        super().__init__(message)
        self.exit_code = exit_code
        self.signal = signal
        self.stderr_tail = stderr_tail
        self.run_dir = run_dir


# Shown as hexsim.X in tracebacks, where users catch them.
for _cls in (HexsimError, InputError, ScenarioError, ModelError, OutputError, FlightSoftwareError):
    _cls.__module__ = "hexsim"
del _cls
