"""The shield enforces the paper controller's constraint set.

A shielded residual env stepped with a zero residual applies AT-DEA's command through the
env's safety projection: with one safety configuration for both, the shield must leave the
controller's closed loop intact.
"""

from __future__ import annotations

import dataclasses

import gymnasium as gym
import numpy as np
import pytest

import slung_env  # noqa: F401 - registers SlungLoad-v0
from slung_env.control.registry import make_controller
from slung_env.envs.termination import termination_name
from slung_env.model.params import SystemParams
from slung_env.safety import ProjectionConfig
from slung_env.safety.projection_config import load_safety_config
from slung_env.wrappers import SafetyProjection


def _zero_residual_run(scenario: str, shield: bool) -> dict:
    env = gym.make("SlungLoad-v0", scenario=scenario, action_mode="residual")
    if shield:
        env = SafetyProjection(env)
    env.reset(seed=0)
    core = env.unwrapped.core
    start = int(round(core.reference.metrics_start_s / core.dt))
    errors, corrected, reason = [], 0, None
    for _ in range(core.max_steps):
        _, _, terminated, truncated, info = env.step(np.zeros(6))
        errors.append(info["position_error_m"])
        corrected += shield and info["safety_correction_norm_n"] > 0.0
        if terminated:
            reason = termination_name(info["termination_code"])
        if terminated or truncated:
            break
    env.close()
    e = np.asarray(errors[start:])
    return {"terminated": reason, "steps": len(errors), "max_steps": core.max_steps,
            "corrected": corrected / len(errors), "rms_m": float(np.sqrt(np.mean(e ** 2)))}


@pytest.mark.parametrize("scenario", ["figure8", "staircase"])
def test_shield_over_zero_residual_keeps_the_controller_loop(scenario):
    """No termination, corrections on <= 5 % of steps, error within 1.5x AT-DEA's own."""
    own = _zero_residual_run(scenario, shield=False)
    shielded = _zero_residual_run(scenario, shield=True)
    assert own["terminated"] is None and own["steps"] == own["max_steps"]
    assert shielded["terminated"] is None, shielded
    assert shielded["steps"] == shielded["max_steps"]
    assert shielded["corrected"] <= 0.05, shielded
    assert shielded["rms_m"] <= 1.5 * own["rms_m"], (shielded, own)


def test_controller_and_shield_share_one_safety_configuration():
    params = SystemParams()
    env = SafetyProjection(gym.make("SlungLoad-v0", action_mode="residual"))
    controller = make_controller("at-dea", params)
    assert env.projector.config == controller.projector.config == ProjectionConfig()
    assert env.projector.names == controller.projector.names
    # ... and that configuration is the file's, field for field.
    file_values = load_safety_config()
    for field in dataclasses.fields(ProjectionConfig):
        value = file_values[field.name]
        expected = tuple(value) if isinstance(value, list) else value
        assert getattr(ProjectionConfig(), field.name) == expected, field.name


def test_safety_config_file_must_hold_every_field(tmp_path):
    data = load_safety_config()
    path = tmp_path / "safety.yaml"
    import yaml
    path.write_text(yaml.safe_dump({k: v for k, v in data.items() if k != "rho"}))
    with pytest.raises(ValueError, match="missing key.*rho"):
        load_safety_config(path)
    path.write_text(yaml.safe_dump({**data, "rhoo": 1.0}))
    with pytest.raises(ValueError, match="unknown key.*rhoo"):
        load_safety_config(path)


def test_wrapper_overrides_fields_of_the_file():
    env = SafetyProjection(gym.make("SlungLoad-v0"), {"cbf_k0_per_s2": 25.0,
                                                      "cbf_k1_per_s": 10.0})
    cfg = env.projector.config
    assert (cfg.cbf_k0_per_s2, cfg.cbf_k1_per_s) == (25.0, 10.0)
    assert dataclasses.replace(cfg, cbf_k0_per_s2=225.0, cbf_k1_per_s=30.0) == ProjectionConfig()
