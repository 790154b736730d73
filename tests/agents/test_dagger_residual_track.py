"""The shipped dagger_residual_track policy: a residual on AT-DEA cloned from a privileged
teacher."""

import json

import numpy as np

from agents.policies import make_policy_controller
from slung_env.control.registry import make_controller
from slung_env.envs.core import SlungLoadCore
from slung_env.model.params import SystemParams
from slung_env.resources import pretrained_file
from slung_env.scenarios.references import HoverReference


def test_shipped_residual_track_is_residual_on_at_dea():
    ctrl = make_policy_controller("ppo-shield:dagger_residual_track")
    env = ctrl.config.env
    assert (env.env_id, env.action_mode, env.base_controller) == ("SlungLoad-v1", "residual",
                                                                  "at-dea")
    assert env.expert_model == "true_rotors_wind" and env.error_integral and env.external_force
    assert ctrl.model.observation_space.shape == (74,)
    assert ctrl.config.env.shield  # trained shielded; "ppo-shield:" only forces it off here
    summary = json.loads(pretrained_file("dagger_residual_track_summary.json").read_text())
    assert summary["method"] == "dagger"
    assert all(p["hard_limit_counts"]["any"] == 0 for p in summary["bc"])
    shipped = summary["choice"]["shipped"]
    for name in ("N_mean", "N2_mean"):  # the rule it was chosen by
        assert shipped[name] <= 1.10 * summary["choice"]["at-dea"][name]


def test_residual_track_command_stays_within_its_scale_of_at_dea():
    """Unshielded, the command is AT-DEA's plus at most residual_scale_n per component."""
    params = SystemParams()
    ctrl = make_policy_controller("ppo-shield:dagger_residual_track", params)
    base = make_controller("at-dea", params)
    ref = HoverReference()
    core = SlungLoadCore(params=params)
    core.reset(np.random.default_rng(0))
    state = core.state
    ctrl.reset(state)
    base.reset(state)
    u = ctrl.compute(0.0, state, ref).thrust_w
    u_base = base.compute(0.0, state, ref).thrust_w
    scale = ctrl.config.env.residual_scale_n
    assert np.all(np.abs(np.asarray(u) - np.asarray(u_base)) <= scale + 1e-9)
    assert not np.array_equal(u, u_base)  # the policy does act
