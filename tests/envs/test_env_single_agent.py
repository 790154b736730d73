"""SlungLoad-v0: API conformance, reward/cost/termination semantics, determinism, rendering."""

from __future__ import annotations

import math
import os
import subprocess
import sys
import textwrap
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import slung_env  # noqa: F401  (registers SlungLoad-v0)
from slung_env.envs import MAX_EPISODE_STEPS
from slung_env.envs.core import OBS_LAYOUT, OBS_SIZE, REWARD_TERMS, VIOLATION_NAMES
from slung_env.envs.info import reward_terms_of, violations_of
from slung_env.envs.single_agent import SlungLoadEnv
from slung_env.envs.termination import termination_name
from slung_env.model.params import SystemParams

ZERO = np.zeros(6, dtype=np.float32)


def _obs(obs: np.ndarray, name: str) -> np.ndarray:
    lo, hi = next((lo, hi) for lo, hi, n, _ in OBS_LAYOUT if n == name)
    return obs[lo:hi]


def _make(**kwargs) -> SlungLoadEnv:
    return gym.make("SlungLoad-v0", **kwargs).unwrapped


def _set_taut(env: SlungLoadEnv, angles_deg=(45.0, 45.0), omega=(0.0, 0.0), rot=None) -> None:
    """Put the cables at the given angles from vertical in the x-z plane (UAV 0 at -x)."""
    a = np.radians(angles_deg)
    q = np.array([[-math.sin(a[0]), 0.0, math.cos(a[0])], [math.sin(a[1]), 0.0, math.cos(a[1])]])
    w = np.array([[0.0, omega[0], 0.0], [0.0, omega[1], 0.0]])
    env.core.sim.set_taut_state(np.array([0.0, 0.0, 1.5]), np.zeros(3), q, w, uav_rot_w=rot)


# --------------------------------------------------------------------------- API
def test_registered_with_time_limit_and_spaces():
    env = gym.make("SlungLoad-v0")
    assert env.spec.max_episode_steps == MAX_EPISODE_STEPS
    assert env.action_space == gym.spaces.Box(-1.0, 1.0, (6,), np.float32)
    assert env.observation_space.shape == (OBS_SIZE,)
    assert env.observation_space.dtype == np.float32
    assert env.unwrapped.dt == pytest.approx(0.005)
    assert env.unwrapped.metadata["render_fps"] == 200
    obs, info = env.reset(seed=0)
    assert obs.dtype == np.float32 and obs.shape == (OBS_SIZE,)
    assert env.unwrapped.core.scenario.name == "hover"


@pytest.mark.parametrize("kwargs", [
    {},
    {"action_mode": "residual", "base_controller": "hover-pd"},
    {"scenario": "noise", "randomization": {"payload_mass_kg": (0.25, 0.45),
                                            "cable_length_m": (0.9, 1.1),
                                            "wind_speed_m_s": (0.0, 2.0),
                                            "initial_offset_m": (0.1, 0.1, 0.1)}},
])
def test_gymnasium_check_env(kwargs):
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*Box observation space m.*")
        check_env(_make(**kwargs), skip_render_check=True)


def test_sb3_check_env():
    sb3_checker = pytest.importorskip("stable_baselines3.common.env_checker")
    sb3_checker.check_env(_make(), warn=True)
    sb3_checker.check_env(_make(action_mode="residual", base_controller="hover-pd"), warn=True)


def test_unknown_kwargs_rejected():
    with pytest.raises(TypeError, match="bogus_option"):
        gym.make("SlungLoad-v0", bogus_option=1)
    with pytest.raises(TypeError, match="bogus_option"):
        SlungLoadEnv(bogus_option=1)
    with pytest.raises(ValueError, match="trackng"):
        SlungLoadEnv(reward_weights={"trackng": 1.0})
    with pytest.raises(ValueError, match="payload_mass"):
        SlungLoadEnv(randomization={"payload_mass": (0.2, 0.3)})
    with pytest.raises(ValueError, match="floor"):
        SlungLoadEnv(termination={"floor": 0.2})


@pytest.mark.parametrize("kwargs, field", [
    ({"action_mode": "torque"}, "action_mode"),
    ({"episode_length_s": 1.0025}, "episode_length_s"),
    ({"episode_length_s": -1.0}, "episode_length_s"),
    ({"thrust_scale_n": 0.0}, "thrust_scale_n"),
    ({"scenario": "nowhere"}, "nowhere"),
    ({"reward_weights": {"alive": -1.0}}, "RewardWeights.alive"),
    ({"randomization": {"payload_mass_kg": (0.5, 0.2)}}, "Randomization.payload_mass_kg"),
    ({"render_mode": "ascii"}, "render_mode"),
    ({"params": "default"}, "params"),
])
def test_invalid_arguments_name_the_field(kwargs, field):
    with pytest.raises(ValueError, match=field):
        SlungLoadEnv(**kwargs)


def test_reset_does_not_rebuild_the_model():
    env = _make(randomization={"payload_mass_kg": (0.25, 0.45), "cable_length_m": (0.9, 1.1)})
    model = env.core.sim.model
    masses = set()
    for seed in range(5):
        env.reset(seed=seed)
        assert env.core.sim.model is model
        masses.add(env.core.sim.params.payload.mass_kg)
        assert model.body_mass[model.body("payload").id] == env.core.sim.params.payload.mass_kg
    assert len(masses) == 5


def test_randomization_is_seeded_and_within_ranges():
    rnd = {"payload_mass_kg": (0.25, 0.45), "cable_length_m": (0.9, 1.1),
           "wind_speed_m_s": (0.5, 2.0), "gust_std_m_s": (0.0, 0.5),
           "initial_offset_m": (0.3, 0.3, 0.1)}
    env = _make(randomization=rnd)
    domains = []
    for seed in (1, 2, 1):
        _, info = env.reset(seed=seed)
        d = {k[len("domain_"):]: v for k, v in info.items() if k.startswith("domain_")}
        domains.append(d)
        assert 0.25 <= d["payload_mass_kg"] <= 0.45
        assert all(0.9 <= x <= 1.1 for x in d["cable_length_m"])
        assert 0.5 <= math.hypot(*d["wind_mean_m_s"][:2]) <= 2.0
        assert 0.0 <= d["gust_std_m_s"] <= 0.5
        off = np.asarray(d["initial_offset_m"]) - np.asarray((0.2, 0.2, 0.2))  # hover's own
        assert np.all(np.abs(off) <= (0.3, 0.3, 0.1))
        # The episode really starts there.
        start = env.core.state.payload_pos_w
        np.testing.assert_allclose(start, np.array([0.0, 0.0, 1.5]) + d["initial_offset_m"],
                                   atol=1e-9)
    assert all(np.array_equal(domains[0][k], domains[2][k]) for k in domains[0])
    assert not all(np.array_equal(domains[0][k], domains[1][k]) for k in domains[0])


def _rollout(env, seed, actions):
    obs, info = env.reset(seed=seed)
    out = [obs]
    for a in actions:
        obs, r, term, trunc, info = env.step(a)
        out.append((obs, r, term, trunc, info["cost"], info["tension_n"], info["thrust_w"]))
        if term or trunc:
            break
    return out


def test_same_seed_identical_rollouts():
    # Noise, gusts and randomisation all draw from np_random: same seed, same episode.
    kwargs = {"scenario": "gust", "randomization": {"payload_mass_kg": (0.25, 0.45),
                                                     "initial_offset_m": (0.1, 0.1, 0.1)}}
    actions = np.random.default_rng(3).uniform(-0.3, 0.3, (300, 6)).astype(np.float32)
    a = _rollout(_make(**kwargs), 7, actions)
    b = _rollout(_make(**kwargs), 7, actions)
    c = _rollout(_make(**kwargs), 8, actions)
    assert len(a) == len(b)
    np.testing.assert_array_equal(a[0], b[0])
    for x, y in zip(a[1:], b[1:], strict=True):
        for u, v in zip(x, y, strict=True):
            np.testing.assert_array_equal(u, v)
    assert not np.array_equal(a[-1][0], c[-1][0])


def test_reward_is_the_sum_of_its_terms():
    env = _make()
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    for _ in range(300):
        _, reward, term, trunc, info = env.step(rng.uniform(-1, 1, 6).astype(np.float32))
        assert set(reward_terms_of(info)) == set(REWARD_TERMS)
        assert reward == sum(reward_terms_of(info).values())
        if term or trunc:
            env.reset()
    # And every term is exercised (non-zero) by this rollout's last step or so.
    assert info["reward_tracking"] < 0 and info["reward_effort"] < 0


def test_observation_at_hover():
    env = _make()
    obs, _ = env.reset(seed=0, options={"initial_offset_m": [0.0, 0.0, 0.0]})
    p = SystemParams()
    np.testing.assert_allclose(obs[0:9], 0.0, atol=1e-6)
    np.testing.assert_allclose(_obs(obs, "cable_dir_0"), p.hover_cable_dirs[0], atol=1e-6)
    np.testing.assert_allclose(_obs(obs, "cable_dir_1"), p.hover_cable_dirs[1], atol=1e-6)
    np.testing.assert_allclose(obs[39:41], 1.0, atol=0.01)  # tension / hover tension
    u = p.hover_thrusts_w()
    np.testing.assert_allclose(_obs(obs, "uav_z_axis_0"), u[0] / np.linalg.norm(u[0]), atol=1e-6)
    np.testing.assert_allclose(obs[41:], 0.0)
    obs, *_ = env.step(np.full(6, 0.5, np.float32))
    np.testing.assert_allclose(obs[41:], 0.5)


def test_initial_offset_option():
    env = _make()
    obs, info = env.reset(seed=0, options={"initial_offset_m": [0.3, -0.1, 0.2]})
    np.testing.assert_allclose(obs[0:3], [0.3, -0.1, 0.2], atol=1e-6)
    with pytest.raises(ValueError, match="initial_offset_m"):
        env.reset(options={"initial_offset_m": [0.1, 0.2]})


# --------------------------------------------------------------------------- actions
def test_thrust_mode_maps_around_hover():
    env = _make(thrust_scale_n=5.0)
    env.reset(seed=0)
    a = np.array([0.1, -0.2, 0.3, -0.4, 0.5, -0.6], np.float32)
    *_, info = env.step(a)
    expected = SystemParams().hover_thrusts_w() + 5.0 * a.astype(float).reshape(2, 3)
    np.testing.assert_allclose(info["thrust_w"], expected, rtol=1e-6)
    assert not info["action_clipped"] and info["action_clip_amount"] == 0.0


def test_out_of_range_actions_are_clipped_and_reported():
    env = _make()
    env.reset(seed=0)
    a = np.array([3.0, 0.0, -5.0, 0.0, 1.0, 0.5], np.float32)
    obs, *_, info = env.step(a)
    assert info["action_clipped"] and info["action_clip_amount"] == pytest.approx(4.0)
    clipped = np.clip(a, -1, 1).astype(float)
    np.testing.assert_allclose(info["thrust_w"],
                               SystemParams().hover_thrusts_w() + 10.0 * clipped.reshape(2, 3))
    np.testing.assert_allclose(obs[41:], clipped)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_action_raises_naming_the_element(bad):
    env = _make()
    env.reset(seed=0)
    a = np.zeros(6, np.float32)
    a[3] = bad
    with pytest.raises(ValueError, match=r"action\[3\]"):
        env.step(a)
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(5, np.float32))
    env.step(ZERO)  # still usable


def test_residual_mode_adds_to_the_base_controller():
    env = _make(action_mode="residual", base_controller="hover-pd", residual_scale_n=3.0)
    env.reset(seed=0)
    *_, info = env.step(ZERO)
    np.testing.assert_array_equal(info["thrust_w"], info["base_thrust_w"])
    a = np.array([1.0, 0.0, -1.0, 0.5, 0.5, 0.0], np.float32)
    *_, info = env.step(a)
    np.testing.assert_allclose(info["thrust_w"], info["base_thrust_w"] + 3.0 * a.reshape(2, 3))
    assert info["base_ok"]


def test_residual_base_controller_tracks_hover_with_zero_residual():
    env = _make(action_mode="residual", base_controller="hover-pd")
    env.reset(seed=0)
    for _ in range(1000):
        _, _, term, trunc, info = env.step(ZERO)
        assert not term
    assert info["position_error_m"] < 0.1


# --------------------------------------------------------------------------- cost
def test_cost_is_zero_at_hover():
    env = _make()
    env.reset(seed=0, options={"initial_offset_m": [0.0, 0.0, 0.0]})
    for _ in range(200):
        *_, info = env.step(ZERO)
        assert info["cost"] == 0.0
        assert set(violations_of(info)) == set(VIOLATION_NAMES)
        assert all(v == 0.0 for v in violations_of(info).values())
    np.testing.assert_allclose(info["tension_n"], SystemParams().hover_tension_n, rtol=0.02)


def test_cost_when_commanded_tilt_exceeds_the_limit():
    env = _make()
    env.reset(seed=0, options={"initial_offset_m": [0.0, 0.0, 0.0]})
    # u_0 = (-1.57 + 10, 0, 16.3 - 10): 53 deg from vertical > 40 deg.
    *_, info = env.step(np.array([1.0, 0.0, -1.0, 0.0, 0.0, 0.0], np.float32))
    u = info["thrust_w"][0]
    tilt = math.degrees(math.atan2(math.hypot(u[0], u[1]), u[2]))
    assert violations_of(info)["tilt"] == pytest.approx(tilt - 40.0)
    assert info["cost"] > 0


def test_cost_when_tension_exceeds_the_limit():
    env = _make()
    env.reset(seed=0, options={"initial_offset_m": [0.0, 0.0, 0.0]})
    # Both cables swinging fast (8 rad/s): the centripetal load takes the tension above 12 N.
    _set_taut(env, omega=(8.0, -8.0))
    *_, info = env.step(ZERO)
    assert max(info["tension_n"]) > SystemParams().limits.tension_max_n
    assert violations_of(info)["tension"] == pytest.approx(
        sum(max(t - 12.0, 0.0) + max(0.5 - t, 0.0) for t in info["tension_n"]))
    assert info["cost"] > 0


def test_cost_when_a_cable_goes_slack():
    env = _make()
    env.reset(seed=0, options={"initial_offset_m": [0.0, 0.0, 0.0]})
    drop = np.array([1.0, 0.0, -1.0, 0.0, 0.0, 0.0], np.float32)  # UAV 0 dives at the load
    for _ in range(40):
        *_, info = env.step(drop)
        if info["tension_n"][0] < 0.5:
            break
    t0 = info["tension_n"][0]
    assert t0 < 0.5
    assert violations_of(info)["tension"] >= 0.5 - t0 - 1e-12
    assert info["cost"] > 0


def test_cost_when_clearance_and_cable_angle_limits_are_crossed():
    env = _make()
    env.reset(seed=0, options={"initial_offset_m": [0.0, 0.0, 0.0]})
    _set_taut(env, angles_deg=(18.0, 18.0))  # UAVs 0.62 m apart (< 0.75 m), 18 < 20 deg
    *_, info = env.step(ZERO)
    v = violations_of(info)
    assert v["clearance"] == pytest.approx(0.75 - 2 * math.sin(math.radians(18)), abs=0.01)
    assert v["cable_angle"] == pytest.approx(2 * (20 - 18), abs=0.5)
    assert info["cost"] > 0
    assert info["termination_code"] == 0


# --------------------------------------------------------------------------- episode end
def test_falling_is_terminated_not_truncated():
    env = _make()
    env.reset(seed=0)
    down = np.array([0, 0, -1, 0, 0, -1], np.float32)  # 6.3 N per UAV < weight 14.7 N
    for _ in range(400):
        _, reward, term, trunc, info = env.step(down)
        if term:
            break
    assert term and not trunc
    assert termination_name(info["termination_code"]) in ("ground_contact", "collision")
    assert info["reward_alive"] == 0.0


def test_time_limit_truncates():
    env = _make(episode_length_s=0.05)
    env.reset(seed=0)
    for k in range(10):
        _, _, term, trunc, info = env.step(ZERO)
        assert not term
        assert trunc == (k == 9)
    assert info["termination_code"] == 0


def test_uav_collision_terminates():
    env = _make()
    env.reset(seed=0)
    _set_taut(env, angles_deg=(5.0, 5.0))  # UAVs 0.17 m apart
    _, _, term, trunc, info = env.step(ZERO)
    assert term and not trunc
    assert termination_name(info["termination_code"]) in ("uav_collision", "collision")


def test_excessive_tilt_terminates():
    env = _make(termination={"on_contact": False})
    env.reset(seed=0)
    c, s = math.cos(math.radians(85)), math.sin(math.radians(85))
    rot = np.array([[[c, 0, s], [0, 1, 0], [-s, 0, c]]] * 2)  # 85 deg about y
    _set_taut(env, rot=rot)
    _, _, term, trunc, info = env.step(ZERO)
    assert term and not trunc
    assert termination_name(info["termination_code"]) == "excessive_tilt"


def test_out_of_bounds_terminates():
    env = _make(termination={"max_position_error_m": 0.5})
    env.reset(seed=0, options={"initial_offset_m": [0.6, 0.0, 0.0]})
    _, _, term, _, info = env.step(ZERO)
    assert term and termination_name(info["termination_code"]) == "out_of_bounds"


def test_simulator_instability_terminates_with_finite_observation():
    env = _make()
    env.reset(seed=0)
    env.core.sim.data.qvel[:] = 1e12  # MuJoCo flags a bad qvel and resets its state
    obs, _, term, trunc, info = env.step(ZERO)
    assert term and not trunc
    assert termination_name(info["termination_code"]) in ("simulator_warning", "non_finite_state")
    assert np.all(np.isfinite(obs)) and env.observation_space.contains(obs)


# --------------------------------------------------------------------------- rendering
_RENDER_SCRIPT = textwrap.dedent("""
    import numpy as np, gymnasium as gym, slung_env
    try:
        env = gym.make("SlungLoad-v0", render_mode="rgb_array", render_width=160,
                       render_height=120)
        env.reset(seed=0)
        env.step(np.zeros(6, np.float32))
        img = env.render()
    except Exception as exc:  # no usable GL here
        print("NO_GL", type(exc).__name__, exc)
        raise SystemExit(0)
    print("SHAPE", img.shape, img.dtype, float(img.std()))
    env.close()
    env.close()
    # Gymnasium's checker with its render checks: it makes the env in every declared mode
    # ("human" without a display warns and returns None).
    import warnings
    from gymnasium.utils.env_checker import check_env
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        check_env(gym.make("SlungLoad-v0", render_mode="rgb_array").unwrapped)
    print("CHECK_ENV_OK")
""")


def test_rgb_array_rendering_headless_egl():
    env = dict(os.environ, MUJOCO_GL="egl", PYOPENGL_PLATFORM="egl")
    env.pop("DISPLAY", None)
    r = subprocess.run([sys.executable, "-c", _RENDER_SCRIPT], capture_output=True, text=True,
                       env=env, timeout=300)
    assert r.returncode == 0, r.stderr
    if "NO_GL" in r.stdout:
        pytest.skip(f"no offscreen GL available: {r.stdout.strip()}")
    assert "SHAPE (120, 160, 3) uint8" in r.stdout
    std = float(r.stdout.split("SHAPE")[1].splitlines()[0].split()[-1])
    assert std > 1.0  # not a blank image
    assert "CHECK_ENV_OK" in r.stdout


def test_human_mode_without_display_warns_and_does_nothing(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    if sys.platform in ("darwin", "win32"):
        pytest.skip("always has a display")
    env = _make(render_mode="human")
    with pytest.warns(UserWarning, match="display"):
        env.reset(seed=0)
    assert env.render() is None
    env.close()
