"""The asymmetric actor-critic (agents.asymmetric) and the curriculum callback."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from gymnasium import spaces
from stable_baselines3 import PPO
from stable_baselines3.common.vec_env import VecMonitor

from agents.asymmetric import AsymmetricPolicy, PrivilegedCritic, actor_obs_dim
from agents.config import CurriculumConfig
from agents.curriculum import Curriculum, episode_success
from agents.numpy_actor import NumpyActor
from agents.policies import ObsNormalizer
from slung_env.envs.privileged import PRIVILEGED_SIZE
from slung_env.vector.sb3 import make_sb3_vec_env

N_OBS = 65


def _policy(mirror):
    obs = spaces.Box(-np.inf, np.inf, (N_OBS + PRIVILEGED_SIZE,), np.float32)
    act = spaces.Box(-1.0, 1.0, (6,), np.float32)
    return AsymmetricPolicy(obs, act, lambda _: 3e-4, actor_obs_dim=N_OBS, mirror=mirror,
                            net_arch={"pi": [32, 32], "vf": [32, 32]})


@pytest.mark.parametrize("mirror", [False, True])
def test_actor_ignores_and_critic_reads_the_privileged_entries(mirror):
    policy = _policy(mirror)
    with torch.no_grad():
        for p in policy.action_net.parameters():  # a non-trivial action mean
            p.normal_(0, 0.3)
    rng = np.random.default_rng(0)
    x = torch.as_tensor(rng.normal(size=(16, N_OBS + PRIVILEGED_SIZE)), dtype=torch.float32)
    y = x.clone()
    y[:, N_OBS:] += torch.as_tensor(rng.normal(size=(16, PRIVILEGED_SIZE)), dtype=torch.float32)
    with torch.no_grad():
        a_x = policy.get_distribution(x).distribution.mean
        a_y = policy.get_distribution(y).distribution.mean
        v_x, v_y = policy.predict_values(x), policy.predict_values(y)
    torch.testing.assert_close(a_x, a_y, rtol=0, atol=0)
    assert (v_x - v_y).abs().max() > 1e-4
    y[:, :N_OBS] += 0.5
    with torch.no_grad():
        assert (policy.get_distribution(y).distribution.mean - a_x).abs().max() > 1e-4


@pytest.mark.parametrize("mirror", [False, True])
def test_numpy_actor_of_an_asymmetric_policy_reads_the_observation_only(mirror):
    venv = make_sb3_vec_env({"config": "SlungLoadTracking-v0"}, 2, 0,
                            env_id="SlungLoadTracking-v0")
    model = PPO(AsymmetricPolicy, PrivilegedCritic(VecMonitor(venv)), n_steps=8,
                policy_kwargs={"actor_obs_dim": N_OBS, "mirror": mirror,
                               "net_arch": {"pi": [32], "vf": [32]}}, device="cpu")
    assert actor_obs_dim(model) == N_OBS
    with torch.no_grad():
        for p in model.policy.action_net.parameters():
            p.normal_(0, 0.3)
    rng = np.random.default_rng(1)
    mean = rng.normal(size=N_OBS + PRIVILEGED_SIZE)
    var = rng.uniform(0.5, 2.0, N_OBS + PRIVILEGED_SIZE)
    norm = ObsNormalizer(mean, var, 1e-8, 10.0)
    actor = NumpyActor.from_sb3(model, norm)
    assert actor is not None and actor.obs_dim == N_OBS
    for _ in range(8):
        o = rng.normal(size=N_OBS).astype(np.float32)
        full = np.concatenate([o, rng.normal(size=PRIVILEGED_SIZE)]).astype(np.float32)
        a, _ = model.predict(norm(full[None]), deterministic=True)
        np.testing.assert_allclose(actor(o), np.clip(a[0], -1, 1), atol=1e-5)
    venv.close()


def test_privileged_critic_appends_the_rows_and_keeps_the_terminal_episodes():
    venv = make_sb3_vec_env({"config": "SlungLoadTracking-v0", "episode_length_s": 0.05}, 2, 3,
                            env_id="SlungLoadTracking-v0")
    wrapped = PrivilegedCritic(venv)
    assert wrapped.observation_space.shape == (N_OBS + PRIVILEGED_SIZE,)
    obs = wrapped.reset()
    np.testing.assert_array_equal(obs[:, N_OBS:], venv.base.privileged_state())
    before = obs[:, N_OBS:].copy()
    for step in range(10):  # 10 steps of 5 ms: every sub-env truncates at its 10th
        wrapped.step_async(np.zeros((2, 6), np.float32))
        obs, _, dones, infos = wrapped.step_wait()
        if step < 9:
            assert not dones.any()
            np.testing.assert_array_equal(obs[:, N_OBS:], venv.base.privileged_state())
            before = obs[:, N_OBS:].copy()
    assert dones.all()
    for k in range(2):
        terminal = infos[k]["terminal_observation"]
        assert terminal.shape == (N_OBS + PRIVILEGED_SIZE,)
        np.testing.assert_array_equal(terminal[N_OBS:], before[k])  # the step before's row
        assert obs[k, -1] == 0.0  # the next episode's progress
    venv.close()


class _Target:
    def __init__(self):
        self.levels = []

    def set_curriculum_level(self, level):
        self.levels.append(level)


class _Venv:
    num_envs = 1

    def __init__(self):
        self.target = _Target()
        self.__dict__["venv"] = self.target


def _drive(cb, episodes):
    """Finish one episode per entry (terminated, error m, steps) in env 0."""
    for terminated, error, steps in episodes:
        for t in range(steps):
            done = t == steps - 1
            info = {"position_error_m": error,
                    "termination_code": 3 if (done and terminated) else 0}
            cb.locals = {"infos": [info], "dones": np.array([done])}
            cb._on_step()


def test_episode_success_is_its_definition():
    assert episode_success(False, 4 * 0.01, 4, 0.1)
    assert not episode_success(False, 4 * 0.0121, 4, 0.1)
    assert not episode_success(True, 0.0, 4, 0.1)


def test_curriculum_raises_the_level_on_successful_windows_only():
    venv = _Venv()
    cb = Curriculum(CurriculumConfig(start_level=0.0, step=0.25, window=4, success_rate=0.75,
                                     success_error_m=0.1))
    logger = type("L", (), {"record": lambda *a, **k: None})()
    cb.model = type("M", (), {"get_env": lambda self: venv, "logger": logger})()
    cb._on_training_start()
    assert venv.target.levels == [0.0]
    _drive(cb, [(False, 0.05, 3)])                  # started before the first level: unjudged
    _drive(cb, [(False, 0.05, 3)] * 3 + [(True, 0.05, 3)])     # 3 / 4 successes: raise
    assert venv.target.levels == [0.0, 0.25] and cb.level == 0.25
    _drive(cb, [(False, 0.05, 3)])                  # drawn at 0.0: unjudged
    _drive(cb, [(False, 0.2, 3)] * 2 + [(False, 0.05, 3)] * 2)  # 2 / 4 (too far off): stay
    assert cb.level == 0.25 and cb.history[-1] == {
        "timesteps": 0, "level": 0.25, "success_rate": 0.5, "raised": False}
    # to 0.5: 4 judged episodes; to 0.75 and 1.0: 1 drawn at the old level + 4 judged each
    episodes = 0
    while cb.level < 1.0:
        _drive(cb, [(False, 0.0, 2)])
        episodes += 1
    assert episodes == 14 and venv.target.levels == [0.0, 0.25, 0.5, 0.75, 1.0]
    _drive(cb, [(False, 0.0, 2)] * 5)  # at 1.0 the level stays
    assert cb.level == 1.0 and cb.history[-1]["raised"] is False


@pytest.mark.parametrize("section, value, match", [
    ("curriculum", {"start_level": 1.5}, "curriculum.start_level must be in"),
    ("curriculum", {"step": 0.0}, "curriculum.step must be in"),
    ("curriculum", {"window": 0}, "curriculum.window must be"),
    ("curriculum", {"success_error_m": -1.0}, "curriculum.success_error_m"),
    ("curriculum", {"level": 0.3}, "unknown key"),
])
def test_a_bad_curriculum_section_names_its_field(section, value, match):
    from agents.config import parse_config
    with pytest.raises(ValueError, match=match):
        parse_config({"env": {"env_id": "SlungLoad-v1"}, section: value})


def test_privileged_critic_and_curriculum_need_the_tracking_task():
    from agents.config import parse_config
    for extra in ({"ppo": {"privileged_critic": True}}, {"curriculum": {}}):
        with pytest.raises(ValueError, match="on the tracking task"):
            parse_config(extra)
        parse_config({"env": {"env_id": "SlungLoad-v1"}, **extra})


def test_validation_draws_stay_out_of_the_evaluation_range():
    from agents.training import evaluate_policy_draws
    with pytest.raises(ValueError, match="reserved for evaluation"):
        evaluate_policy_draws(None, 8, 999_995)


def test_checkpoint_rule_puts_success_before_accuracy():
    from agents.training import checkpoint_score
    a = {"success_rate": 0.75, "rmse_max_axis_m": 0.05, "terminated": True}
    b = {"success_rate": 0.875, "rmse_max_axis_m": 0.09, "terminated": True}
    c = {"success_rate": 0.875, "rmse_max_axis_m": 0.07, "terminated": True}
    assert max([a, b, c], key=checkpoint_score) is c
    assert checkpoint_score({"terminated": False, "rmse_max_axis_m": 0.2}) > checkpoint_score(
        {"terminated": True, "rmse_max_axis_m": 0.1})


def test_a_resumed_curriculum_keeps_its_level_and_decisions(tmp_path):
    from agents.curriculum import resumed_curriculum
    assert resumed_curriculum(tmp_path) == (None, [])
    cb = Curriculum(CurriculumConfig(window=1, step=0.5), out_dir=tmp_path)
    venv = _Venv()
    logger = type("L", (), {"record": lambda *a, **k: None})()
    cb.model = type("M", (), {"get_env": lambda self: venv, "logger": logger})()
    cb._on_training_start()
    _drive(cb, [(False, 0.0, 2)] * 2)  # the first is unjudged, the second raises
    level, history = resumed_curriculum(tmp_path)
    assert level == 0.5 and history == cb.history and len(history) == 1
    again = Curriculum(CurriculumConfig(window=1, step=0.5), level, tmp_path, history)
    assert again.level == 0.5 and again.history == history
