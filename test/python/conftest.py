"""Shared fixtures of the Python module's tests: the short scenario they fly and a
flight of it, flown once per test session."""
import os

import pytest

import hexsim

HERE = os.path.dirname(os.path.abspath(__file__))
SHORT_HOVER = os.path.join(HERE, "short_hover.yaml")


@pytest.fixture(scope="session")
def short_hover_path():
    return SHORT_HOVER


@pytest.fixture(scope="session")
def short_run(tmp_path_factory):
    """One short flight of short_hover.yaml."""
    out = tmp_path_factory.mktemp("short_run") / "run"
    return hexsim.run(hexsim.Scenario.load(SHORT_HOVER), out)
