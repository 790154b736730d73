"""DAgger for the shared per-vehicle policy: the agents' views and labels of single-env states
drive the PettingZoo env exactly as the joint expert drives the single env, the shared
policy's joint action is the PettingZoo env's, and a tiny run trains and loads as ``marl:``."""

from __future__ import annotations

import numpy as np
import pytest

from agents.policies import agent_views, joint_action

ENV = {"action_mode": "feedforward", "command_rate": "filtered", "observation": "formation_rates",
       "domain_randomization": False, "episode_length_s": 2.0}


def _pair(seed: int, expert: bool):
    import gymnasium

    import slung_env  # noqa: F401
    from slung_env.envs.tracking_multi_agent import tracking_parallel_env
    single = gymnasium.make("SlungLoad-v1", expert=expert, **ENV)
    par = tracking_parallel_env(**ENV)
    # an offset start: the expert corrects hard, and differently for the two vehicles
    offset = {"initial_offset_m": [0.25, -0.15, 0.1]}
    obs, info = single.reset(seed=seed, options=offset)
    par_obs, _ = par.reset(seed=seed, options=offset)
    return single, par, obs, info, par_obs


def test_agent_views_and_labels_fly_the_pettingzoo_env_as_the_expert_flies_the_single_env():
    single, par, obs, info, par_obs = _pair(7, expert=True)
    largest_x = 0.0
    for _ in range(40):
        views, labels = agent_views(obs[None], info["expert_action"][None])
        largest_x = max(largest_x, abs(labels[1][0]))
        np.testing.assert_array_equal(views[0], par_obs["uav_0"])
        np.testing.assert_array_equal(views[1], par_obs["uav_1"])
        obs, _, _, _, info = single.step(info["expert_action"])
        par_obs, *_ = par.step({"uav_0": labels[0], "uav_1": labels[1]})
        np.testing.assert_allclose(par_obs["uav_0"], obs, rtol=0, atol=1e-6)
    # the commands were large enough that a wrong mirror of UAV 1's x would show
    assert largest_x > 0.02


class _LinearPolicy:
    """``predict``: a fixed linear map of the (n, 62) observations to (n, 3) actions."""

    def __init__(self) -> None:
        self.w = np.random.default_rng(0).normal(0.0, 0.05, (62, 3))

    def predict(self, x, deterministic=True):
        return np.tanh(np.asarray(x) @ self.w), None


def test_joint_action_of_the_shared_policy_is_what_the_pettingzoo_env_applies():
    policy = _LinearPolicy()
    single, par, obs, _, par_obs = _pair(3, expert=False)
    for _ in range(40):
        a = joint_action(policy, None, obs[None], "marl")
        assert a.shape == (1, 6)
        per_agent = policy.predict(np.stack([par_obs["uav_0"], par_obs["uav_1"]]))[0]
        obs, *_ = single.step(a[0])
        par_obs, *_ = par.step({"uav_0": per_agent[0], "uav_1": per_agent[1]})
        np.testing.assert_allclose(par_obs["uav_0"], obs, rtol=0, atol=1e-6)
    single_kind = joint_action(policy, None, np.zeros((2, 62)), "marl")
    np.testing.assert_allclose(single_kind[:, :3], single_kind[:, 3:] * [-1, 1, 1])


@pytest.mark.parametrize("algo", ["ppo", "marl"])
def test_a_tiny_dagger_run_saves_every_round_and_loads_as_a_policy(tmp_path, algo):
    from agents.config import parse_config
    from agents.imitation import train_with_bc
    from agents.policies import make_policy_controller
    from slung_env.evaluation import evaluate
    cfg = parse_config({
        "algo": algo, "env": {"env_id": "SlungLoad-v1", "shield": True, **ENV},
        "ppo": {"net_arch": [16, 16]},
        "bc": {"rounds": 2, "steps_per_round": 200, "collect_envs": 2, "epochs": 2,
               "hide_last_action": True, "hide_inputs": ["uav_x_axis_0", "uav_x_axis_1"]},
        "train": {"total_timesteps": 1, "n_envs": 1, "vec_env": "dummy", "eval_freq": 0,
                  "checkpoint_freq": 0}})
    from agents.marl import make_vec_env
    summary = train_with_bc(cfg, tmp_path, tb=False,
                            make_vec_env=make_vec_env if algo == "marl" else None)
    # hidden inputs: normalised to ~0 whatever their value; the others are scaled as data
    from agents.policies import ObsNormalizer
    from agents.warm_start import HIDDEN_VAR
    from slung_env.envs.tracking import TRACKING_OBS
    norm = ObsNormalizer.load(tmp_path / "bc_model_obs_norm.npz")
    hidden = np.zeros(TRACKING_OBS.size, dtype=bool)
    for name in ("uav_x_axis_0", "uav_x_axis_1", "last_action_0", "last_action_1"):
        hidden[TRACKING_OBS.slice(name)] = True
    np.testing.assert_array_equal(norm.var[hidden], HIDDEN_VAR)
    np.testing.assert_array_equal(norm.mean[hidden], 0.0)
    assert np.all(norm.var[~hidden] < 1e3)
    rounds = summary["bc"]
    assert [r["round"] for r in rounds] == [0, 1]
    per_state = 2 if algo == "marl" else 1   # samples: both agents' views of every state
    assert [r["samples"] for r in rounds] == [200 * per_state, 400 * per_state]
    assert rounds[-1]["hard_limit_counts"]["steps"] == 400
    assert all((tmp_path / f"bc_round_{k}.zip").is_file() for k in range(2))
    ctrl = make_policy_controller(f"{algo}:{tmp_path / 'bc_model.zip'}")
    s, _ = evaluate(ctrl, "hover", duration_s=0.5)
    assert s["cycles"] == 100


def test_an_unknown_hidden_input_is_refused_before_any_collection(tmp_path):
    from agents.config import parse_config
    from agents.imitation import train_with_bc
    cfg = parse_config({"env": {"env_id": "SlungLoad-v1", **ENV}, "ppo": {"net_arch": [8]},
                        "bc": {"rounds": 1, "steps_per_round": 10, "hide_inputs": ["yaw"]},
                        "train": {"n_envs": 1, "vec_env": "dummy"}})
    with pytest.raises(ValueError, match=r"bc.hide_inputs: unknown observation block 'yaw'"):
        train_with_bc(cfg, tmp_path, tb=False)
    assert not list(tmp_path.glob("bc_round_*"))
    with pytest.raises(ValueError, match="bc.hide_inputs must be a list"):
        parse_config({"env": {"env_id": "SlungLoad-v1"}, "bc": {"hide_inputs": "uav_x_axis_0"}})


def test_marl_dagger_needs_the_per_agent_env():
    from agents.config import parse_config
    from agents.imitation import train_with_bc
    cfg = parse_config({"algo": "marl", "env": {"env_id": "SlungLoad-v1"}, "bc": {}})
    with pytest.raises(ValueError, match="make_vec_env=agents.marl.make_vec_env"):
        train_with_bc(cfg, "unused")
