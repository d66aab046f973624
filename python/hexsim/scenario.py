"""Scenarios (scenarios/README.md): loaded and validated by the C++ reader of `hexsim run`,
so that a bad key raises ScenarioError with the CLI's message (file, line, key)."""

import os

from . import _hexsim


class Scenario:
    """A validated scenario: its source (a file or a dict), the overrides applied to it,
    and the values it loads to (dispersions drawn for its seed).

    Build one with Scenario.load(path) or Scenario.from_dict(d); change it with
    set(key, value), which validates at once.
    """

    def __init__(self, impl):
        self._impl = impl

    @classmethod
    def load(cls, path, overrides=None, model=None):
        """Reads the scenario file `path`. `overrides` are "key.path=value" strings or a
        {key.path: value} dict applied first, as `hexsim run --set` does; `model` is the
        room model whose values its dispersions scale (default models/mocap_room.xml).
        Raises ScenarioError naming the file, line and key, or ModelError."""
        path = os.fspath(path)
        return cls(_hexsim.Scenario.from_file(path, _assignments(overrides), _model(model)))

    @classmethod
    def from_dict(cls, d, name="<dict>", overrides=None, model=None):
        """A scenario from a dict of the file's structure (YAML's types: dict, list, str,
        int, float, bool, None; numpy scalars too). `name` stands for the file in
        messages, whose line numbers count in the dict written as YAML (Scenario.yaml()
        of the result shows it). Raises ScenarioError as load() does."""
        if not isinstance(d, dict):
            raise TypeError("Scenario.from_dict needs a dict, got " + type(d).__name__)
        text = _hexsim.yaml_text(d)
        return cls(_hexsim.Scenario.from_text(text, name, _assignments(overrides), _model(model)))

    @classmethod
    def from_yaml(cls, text, name="<yaml>", overrides=None, model=None):
        """A scenario from YAML text; `name` stands for the file in messages."""
        return cls(_hexsim.Scenario.from_text(text, name, _assignments(overrides), _model(model)))

    def set(self, key, value):
        """Sets the dotted key `key` to `value` (a Python value, or a str read as YAML) as
        `hexsim run --set key=value` does, and validates: raises ScenarioError naming the
        override and the key, leaving the scenario as it was. Returns the scenario."""
        self._impl.set(key, value)
        return self

    def copy(self):
        """An independent copy (set() on it leaves this one alone)."""
        return Scenario(self._impl.copy())

    def yaml(self):
        """The source's YAML with the overrides applied, dispersions kept: a scenario file
        that loads to this scenario."""
        return self._impl.source_yaml()

    def effective_yaml(self):
        """Every value the scenario flies with, defaults included and dispersions as
        drawn (the scenario.yaml of a run directory)."""
        return self._impl.dump()

    @property
    def name(self):
        return self._impl.name

    @property
    def description(self):
        return self._impl.description

    @property
    def duration_s(self):
        return self._impl.duration_s

    @property
    def seed(self):
        return self._impl.seed

    @property
    def file(self):
        """The path it was read from (or the name standing for it)."""
        return self._impl.file

    @property
    def overrides(self):
        """The "key=value" overrides applied, in order."""
        return list(self._impl.overrides)

    @property
    def fsw_yaml(self):
        """Its `fsw:` overrides of the hexfsw config, as YAML."""
        return self._impl.fsw_yaml

    @property
    def dispersed(self):
        """The values its dispersions drew for its seed: {key: value text}."""
        return dict(self._impl.dispersed)

    def __reduce__(self):
        # Pickled as its source and overrides (for multiprocessing): loaded and checked
        # again where it is unpickled.
        impl = self._impl
        return (_rebuild, (impl.path, impl.text, impl.source_name, list(impl.overrides), impl.model))

    def __repr__(self):
        return "Scenario(%r, file=%r, seed=%d, duration_s=%g)" % (self.name, self.file, self.seed,
                                                                self.duration_s)


def _rebuild(path, text, name, overrides, model):
    if path:
        return Scenario(_hexsim.Scenario.from_file(path, overrides, model))
    return Scenario(_hexsim.Scenario.from_text(text, name, overrides, model))


def as_scenario(scenario):
    """A Scenario from a Scenario, a path or a dict."""
    if isinstance(scenario, Scenario):
        return scenario
    if isinstance(scenario, dict):
        return Scenario.from_dict(scenario)
    if isinstance(scenario, (str, os.PathLike)):
        return Scenario.load(scenario)
    raise TypeError("a scenario is a Scenario, a path or a dict, got " + type(scenario).__name__)


def _assignments(overrides):
    if overrides is None:
        return []
    if isinstance(overrides, dict):
        return ["%s=%s" % (k, v if isinstance(v, str) else _hexsim.yaml_text(v, True))
                for k, v in overrides.items()]
    return list(overrides)


def _model(model):
    return os.fspath(model) if model is not None else ""
