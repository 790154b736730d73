"""The shipped tracking policies (dagger_track and dagger_marl_track: DAgger of AT-DEA through the
filtered command): what they were trained as, and that their command is the feed-forward plus
at most one action scale."""

import json
from pathlib import Path

import numpy as np
import pytest

from agents.config import load_config
from agents.policies import make_policy_controller
from agents.warm_start import input_indices
from slung_env.envs.core import SlungLoadCore
from slung_env.envs.observation import mirror_permutation
from slung_env.envs.tracking import TRACKING_OBS, TRACKING_OBS_LAYOUT, feedforward_thrust_w
from slung_env.model.params import SystemParams
from slung_env.resources import pretrained_file
from slung_env.scenarios.scenario import load_scenario

EXPERIMENTS = Path(__file__).resolve().parents[2] / "experiments"
NAMES = {"dagger_track": "ppo", "dagger_marl_track": "marl"}
#: Both clone AT-DEA through the filtered interface, where AT-DEA's own command keeps its
#: accuracy (agents.expert_flight), on the formation observation with relative rates.
OBSERVATION, COMMAND_RATE = "formation_rates", "filtered"


@pytest.mark.parametrize("name", sorted(NAMES))
def test_trained_as_shielded_feedforward_on_the_formation_observation(name):
    ctrl = make_policy_controller(f"{NAMES[name]}:{name}")
    cfg = ctrl.config
    env = cfg.env
    assert (env.env_id, env.action_mode, env.observation, env.command_rate) == (
        "SlungLoad-v1", "feedforward", OBSERVATION, COMMAND_RATE)
    assert env.shield
    summary = json.loads(pretrained_file(f"{name}_summary.json").read_text())
    # DAgger from a random network; every collected env step shielded and counted
    assert cfg.bc is not None and cfg.ppo.init_from is None
    rounds = summary["bc"]
    assert len(rounds) == cfg.bc.rounds
    counts = rounds[-1]["hard_limit_counts"]
    assert counts["steps"] == cfg.bc.rounds * cfg.bc.steps_per_round
    assert counts["any"] == 0 and counts["shield_fallbacks"] == 0


@pytest.mark.parametrize("name", sorted(NAMES))
def test_unshielded_command_is_the_feedforward_plus_at_most_one_scale(name):
    """Along the figure-eight's first 5 s, from a hover state: |u - u_ff| <= thrust_scale_n
    per component, and the policy does act (the command is not the feed-forward)."""
    params = SystemParams()
    ctrl = make_policy_controller(f"{NAMES[name]}-shield:{name}", params)
    reference = load_scenario("figure8").make_reference()
    core = SlungLoadCore(params=params)
    core.reset(np.random.default_rng(0))
    ctrl.reset(core.state)
    scale = ctrl.config.env.thrust_scale_n
    moved = 0.0
    for k in range(0, 1000, 20):  # control steps: the controller acts at t = k * dt
        t = k * core.dt
        u = np.asarray(ctrl.compute(t, core.state, reference).thrust_w)
        u_ff = feedforward_thrust_w(reference.sample(t), params)
        assert np.all(np.abs(u - u_ff) <= scale + 1e-9)
        moved = max(moved, float(np.abs(u - u_ff).max()))
    assert moved > 1e-3


def test_marl_stage3_drops_the_same_physical_inputs_for_both_agents():
    """The pure-RL per-vehicle stage 3 (experiments/rl_tracking_chain/marl_track_stage3.yaml)
    warm-starts a shared policy that reads each agent's mirrored view (``obs[perm] * sign``);
    its dropped inputs must map onto themselves under that view, or agent 0 and agent 1
    would ignore different physical quantities (dropping only ``uav_x_axis_0`` would)."""
    cfg = load_config(EXPERIMENTS / "rl_tracking_chain" / "marl_track_stage3.yaml")
    dropped = input_indices(cfg.ppo.init_drop_inputs, TRACKING_OBS.size)
    perm, _ = mirror_permutation(TRACKING_OBS_LAYOUT)
    assert dropped.size and set(perm[dropped]) == set(dropped)
    one_sided = input_indices(["uav_x_axis_0"], TRACKING_OBS.size)
    assert set(perm[one_sided]) != set(one_sided)
