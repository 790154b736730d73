"""Shared fixtures of the env tests."""

import warnings

import pytest


@pytest.fixture
def quiet_unknown_reset_options():
    """PettingZoo's API tests pass unknown reset options on purpose; our envs warn about them."""
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="ignoring unknown reset option")
        yield
