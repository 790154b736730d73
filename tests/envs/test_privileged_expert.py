"""The privileged expert of SlungLoad-v1 (``expert_model="true"``): AT-DEA built with the
episode's true parameters, as labels of residual mode (u_teacher - u_base) / scale."""

import dataclasses

import gymnasium
import numpy as np
import pytest

import slung_env  # noqa: F401  (registers the envs)
from agents.config import EnvConfig
from slung_env.control.registry import make_controller

SCALE_N = 2.0


def _residual_env(**kw):
    kw = {"action_mode": "residual", "base_controller": "at-dea", "expert": True,
          "expert_model": "true", "residual_scale_n": SCALE_N, **kw}
    return gymnasium.make("SlungLoad-v1", **kw).unwrapped


def test_without_mismatch_the_teacher_is_the_base_and_every_label_is_zero():
    env = _residual_env(domain_randomization=False)
    _, info = env.reset(seed=3)
    labels = [info["expert_action"]]
    for k in range(150):  # residuals that move the state, so the controllers' states evolve
        _, _, term, _, info = env.step(np.full(6, 0.3 * np.sin(k / 10.0)))
        assert not term
        labels.append(info["expert_action"])
    assert np.all(np.asarray(labels) == 0.0)


def test_the_base_twin_predicts_the_base_command_of_the_next_step():
    # heavier payload and random draws: labels are nonzero, the twin must still be in step
    env = _residual_env(domain_randomization={"payload_mass_kg": [0.42, 0.48]})
    _, info = env.reset(seed=5)
    checked = 0
    for _ in range(120):
        a = info["expert_action"]
        twin_w = info["expert_thrust_w"] - SCALE_N * a.reshape(2, 3)  # u_teacher - scale a
        unclipped = np.all(np.abs(a) < 1.0)
        _, _, term, _, info = env.step(0.5 * a)
        assert not term
        if unclipped:
            np.testing.assert_allclose(info["base_thrust_w"], twin_w, atol=1e-5)
            checked += 1
    assert checked > 100


def test_the_label_is_at_dea_with_the_true_parameters_minus_at_dea_with_the_model():
    env = _residual_env(domain_randomization={"payload_mass_kg": [0.45, 0.45],
                                              "noise_scale": [0.0, 0.0]})
    _, info = env.reset(seed=1)
    core = env.core
    assert core.sim_params.payload.mass_kg == pytest.approx(0.45)
    teacher = make_controller("at-dea", core.sim_params, None)
    nominal = make_controller("at-dea", core.params, None)
    teacher.reset(core.measured)
    nominal.reset(core.measured)
    u_t = teacher.compute(core.time_s, core.measured, core.reference).thrust_w
    u_n = nominal.compute(core.time_s, core.measured, core.reference).thrust_w
    want = np.clip((np.asarray(u_t) - np.asarray(u_n)).ravel() / SCALE_N, -1, 1)
    np.testing.assert_allclose(info["expert_action"], want, atol=1e-6)
    # the heavier load needs more vertical thrust from both vehicles
    assert info["expert_action"][2] > 0.05 and info["expert_action"][5] > 0.05


def test_bad_expert_settings_are_refused_with_the_field_named():
    with pytest.raises(ValueError, match="expert_model"):
        _residual_env(expert_model="nominal")  # the nominal expert of residual is the base
    with pytest.raises(ValueError, match="expert_model"):
        gymnasium.make("SlungLoad-v1", expert=True, expert_model="oracle")
    with pytest.raises(ValueError, match="expert_model.*SlungLoad-v1"):
        EnvConfig(env_id="SlungLoad-v0", expert_model="true")
    kw = EnvConfig(env_id="SlungLoad-v1", action_mode="residual", expert_model="true")
    assert kw.env_kwargs()["expert_model"] == "true"
    assert "expert_model" not in dataclasses.replace(kw, expert_model="nominal").env_kwargs()


def test_a_base_given_as_an_object_has_no_twin():
    from slung_env.model.params import SystemParams
    base = make_controller("at-dea", SystemParams(), None)
    with pytest.raises(ValueError, match="base_controller given by name"):
        _residual_env(base_controller=base)


def test_the_rotor_teacher_divides_its_command_by_each_vehicles_rotor_efficiency():
    dr = {"rotor_efficiency": [0.8, 0.8], "noise_scale": [0.0, 0.0]}
    env = _residual_env(domain_randomization=dr, expert_model="true_rotors")
    _, info = env.reset(seed=2)
    core = env.core
    eff = np.asarray(core.sim.rotor_efficiency)
    assert sorted(eff) == pytest.approx([0.8, 1.0])  # one vehicle loses rotor efficiency
    teacher = make_controller("at-dea", core.sim_params, None)
    nominal = make_controller("at-dea", core.params, None)
    teacher.reset(core.measured)
    nominal.reset(core.measured)
    u_t = np.asarray(teacher.compute(core.time_s, core.measured, core.reference).thrust_w)
    u_n = np.asarray(nominal.compute(core.time_s, core.measured, core.reference).thrust_w)
    np.testing.assert_allclose(info["expert_thrust_w"], u_t / eff[:, None], atol=1e-9)
    want = np.clip((u_t / eff[:, None] - u_n).ravel() / SCALE_N, -1, 1)
    np.testing.assert_allclose(info["expert_action"], want, atol=1e-6)
    weak = int(np.argmin(eff))
    assert info["expert_action"][3 * weak + 2] > 0.5  # ~ 16 N x 0.25 / 2 N more lift


def test_the_wind_teacher_cancels_the_last_steps_wind_force():
    # the "true" teacher's command minus each vehicle's wind force and half the payload's
    dr = {"payload_mass_kg": [0.4, 0.4], "wind_speed_m_s": [1.5, 1.5],
          "gust_std_m_s": [1.0, 1.0], "noise_scale": [0.0, 0.0]}
    wind_env = _residual_env(domain_randomization=dr, expert_model="true_wind")
    true_env = _residual_env(domain_randomization=dr, expert_model="true")
    _, iw = wind_env.reset(seed=4)
    _, it = true_env.reset(seed=4)
    np.testing.assert_array_equal(iw["expert_thrust_w"], it["expert_thrust_w"])  # no wind yet
    pushed = 0
    for k in range(60):
        a = np.full(6, 0.2 * np.sin(k / 7.0))  # the same actions: the same states
        _, _, _, _, iw = wind_env.step(a)
        _, _, _, _, it = true_env.step(a)
        f = wind_env.core.sim.wind_force_n
        np.testing.assert_allclose(f, true_env.core.sim.wind_force_n, atol=1e-12)
        want = it["expert_thrust_w"] - f[1:] - 0.5 * f[0]
        np.testing.assert_allclose(iw["expert_thrust_w"], want, atol=1e-9)
        # the same base command in both: the labels differ by the cancelled force
        np.testing.assert_allclose(iw["expert_action"] - it["expert_action"],
                                   -(f[1:] + 0.5 * f[0]).ravel() / SCALE_N, atol=1e-6)
        pushed += np.linalg.norm(f[1:]) > 0.1
    assert pushed > 50  # the wind was there to cancel


def test_the_rotor_and_wind_teacher_divides_the_wind_cancelling_command_by_the_efficiency():
    dr = {"wind_speed_m_s": [1.5, 1.5], "gust_std_m_s": [1.0, 1.0],
          "rotor_efficiency": [0.8, 0.8], "noise_scale": [0.0, 0.0]}
    both_env = _residual_env(domain_randomization=dr, expert_model="true_rotors_wind")
    true_env = _residual_env(domain_randomization=dr, expert_model="true")
    both_env.reset(seed=6)
    true_env.reset(seed=6)
    eff = np.asarray(both_env.core.sim.rotor_efficiency)[:, None]
    assert sorted(eff.ravel()) == pytest.approx([0.8, 1.0])
    for k in range(40):
        a = np.full(6, 0.2 * np.sin(k / 7.0))
        _, _, _, _, ib = both_env.step(a)
        _, _, _, _, it = true_env.step(a)
        f = both_env.core.sim.wind_force_n
        want = (it["expert_thrust_w"] - f[1:] - 0.5 * f[0]) / eff
        np.testing.assert_allclose(ib["expert_thrust_w"], want, atol=1e-9)
        np.testing.assert_allclose(ib["expert_thrust_rate_w"], it["expert_thrust_rate_w"] / eff,
                                   atol=1e-9)
    assert np.linalg.norm(f[1:]) > 0.1


def test_the_pettingzoo_tracking_env_carries_the_same_privileged_teacher():
    from slung_env.envs.tracking_multi_agent import tracking_parallel_env
    dr = {"payload_mass_kg": [0.45, 0.45], "noise_scale": [0.0, 0.0]}
    par = tracking_parallel_env(action_mode="residual", base_controller="at-dea", expert=True,
                                expert_model="true", residual_scale_n=SCALE_N,
                                domain_randomization=dr)
    single = _residual_env(domain_randomization=dr)
    _, infos = par.reset(seed=1)
    _, info = single.reset(seed=1)
    np.testing.assert_allclose(infos["uav_0"]["expert_action"], info["expert_action"],
                               atol=1e-6)
    assert info["expert_action"][2] > 0.05   # the heavier load: a nonzero label
