"""``env.shield_config``: the shield's ``ProjectionConfig`` changes reach every shield the
trainers and a saved policy build, and bad values are named."""

import numpy as np
import pytest

from agents.config import parse_config
from slung_env.model.params import SystemParams

PARAMS = SystemParams()
BAND_FREE = {"cbf": False}


def _cfg(shield_config, **env):
    return parse_config({
        "algo": "ppo",
        "env": {"env_id": "SlungLoad-v1", "episode_length_s": 0.3, "action_mode": "feedforward",
                "shield_config": shield_config, **env},
        "train": {"n_envs": 2, "vec_env": "native", "seed": 3},
    })


def _band_correction_n(projector) -> float:
    """The projector's correction of the hover thrust with both cables 19 deg from the
    vertical, at rest: 1 deg inside the band's lower end, where only the band rows act."""
    a = np.radians(19.0)
    q = np.array([[np.sin(a), 0.0, np.cos(a)], [-np.sin(a), 0.0, np.cos(a)]])
    _, info = projector.project((q, np.zeros((2, 3))), PARAMS.hover_thrusts_w())
    return info.correction_norm


def _wrapped(env, attribute):
    """The first object along ``env``'s wrapper chain (``env`` / ``venv``) with ``attribute``."""
    while not hasattr(env, attribute):
        env = getattr(env, "venv", None) or env.env
    return env


@pytest.mark.parametrize("shield_config, band_rows", [(None, True), (BAND_FREE, False)])
def test_every_shield_takes_the_config(shield_config, band_rows):
    from agents.checkpoint_eval import training_env
    from agents.common import make_env
    from agents.ppo import make_vec_env
    cfg = _cfg(shield_config)
    assert cfg.env.projection_config().cbf is band_rows
    native = _wrapped(make_vec_env(cfg), "projectors").projectors
    single = _wrapped(make_env(cfg, 0)(), "hook").hook.projector
    evaluated = _wrapped(training_env(cfg), "hook").hook.projector
    for projector in (*native, single, evaluated):
        assert projector.config == cfg.env.projection_config()
        assert (_band_correction_n(projector) > 1.0) is band_rows


@pytest.mark.parametrize("shield_config, band_rows", [(None, True), (BAND_FREE, False)])
def test_the_per_vehicle_env_and_a_saved_policy_take_it(shield_config, band_rows):
    from gymnasium import spaces

    from agents.marl import make_parallel_env
    from agents.policies import PolicyController
    from slung_env.envs.tracking import TRACKING_OBS_SIZE
    marl_cfg = parse_config({"algo": "marl", "env": {"shield_config": shield_config}})
    hook = _wrapped(make_parallel_env(marl_cfg), "hook").hook
    assert (_band_correction_n(hook.projector) > 1.0) is band_rows
    cfg = _cfg(shield_config)
    model = type("Model", (), {
        "observation_space": spaces.Box(-np.inf, np.inf, (TRACKING_OBS_SIZE,), np.float32),
        "action_space": spaces.Box(-1.0, 1.0, (6,), np.float32)})()
    ctrl = PolicyController(model, cfg, "ppo")
    assert (_band_correction_n(ctrl._projector) > 1.0) is band_rows


@pytest.mark.parametrize("value, message", [
    ({"cbff": False}, r"env\.shield_config: .*unknown key\(s\) \['cbff'\]"),
    ({"rho": -1.0}, r"env\.shield_config: ProjectionConfig\.rho must be"),
    ([1], r"env\.shield_config must be a mapping"),
])
def test_bad_shield_config_is_named(value, message):
    with pytest.raises(ValueError, match=message):
        _cfg(value)


def test_a_shipped_policy_flies_with_changed_env_options():
    from agents.policies import make_policy_controller
    as_trained = make_policy_controller("ppo:ppo_shielded_hover", PARAMS)
    band_free = make_policy_controller("ppo:ppo_shielded_hover", PARAMS,
                                       {"shield_config": BAND_FREE})
    assert _band_correction_n(as_trained._projector) > 1.0
    assert _band_correction_n(band_free._projector) == 0.0
    assert band_free.config.env.shield_config == BAND_FREE
    with pytest.raises(ValueError, match="env_changes: .*bogus"):
        make_policy_controller("ppo:ppo_shielded_hover", PARAMS, {"bogus": 1})
    with pytest.raises(ValueError, match=r"env\.shield_config"):
        make_policy_controller("ppo:ppo_shielded_hover", PARAMS, {"shield_config": {"rho": 0}})
