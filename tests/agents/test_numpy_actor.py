"""The numpy actor of every shipped policy acts as its torch (or exported) actor does."""

import numpy as np
import pytest

from agents.asymmetric import actor_obs_dim
from agents.numpy_actor import NumpyActor
from agents.policies import joint_action, make_policy_controller

pytest.importorskip("stable_baselines3")

#: spec -> the actor's views (the kinds shipped: SB3 MlpPolicy with normalisation, the
#: mirror-equivariant actor, the shared MARL policy, the exported RLlib policy).
SHIPPED = {
    "ppo:ppo_shielded_hover": "single",
    "ppo:residual_gust": "single",
    "ppo:dagger_track": "mirror",
    "ppo:dagger_residual_track": "mirror",
    "ppo:ppo_track": "single",      # asymmetric actor-critic: the actor on the observation
    "ppo:mappo_track": "mirror",
    "marl:marl_hover": "agents",
    "marl:dagger_marl_track": "agents",
    "rllib:agents/pretrained/rllib_marl_hover": "agents",
}


def _observations(n_obs, rng, count=64):
    """Random observations around the scale of the env's (unit-scaled entries)."""
    return (rng.normal(size=(count, n_obs)) * rng.uniform(0.1, 3.0, (count, 1))).astype(
        np.float32)


@pytest.mark.parametrize("spec", sorted(SHIPPED))
def test_numpy_actor_equals_the_policy_it_was_copied_from(spec):
    ctrl = make_policy_controller(spec)
    actor = ctrl.actor
    assert isinstance(actor, NumpyActor)
    assert actor.views == SHIPPED[spec]
    rng = np.random.default_rng(7)
    n_actor = actor_obs_dim(ctrl.model) if hasattr(ctrl.model, "policy") else \
        ctrl.model.observation_space.shape[0]
    obs = _observations(n_actor, rng)
    # the privileged entries an asymmetric critic reads (agents.asymmetric): the actor does not
    extra = ctrl.model.observation_space.shape[0] - n_actor
    # SB3's predict / the export's, one observation per call as the controller acts
    want = np.stack([joint_action(ctrl.model, ctrl.normalizer,
                                  np.concatenate([o, rng.normal(size=extra)])[None].astype(
                                      np.float32), ctrl.kind)[0]
                     for o in obs])
    got = np.stack([actor(o) for o in obs])
    assert got.shape == want.shape == (len(obs), 6)
    assert got.dtype == np.float64
    assert np.all(np.abs(got) <= 1.0)
    np.testing.assert_allclose(got, want, rtol=0.0, atol=1e-6)
    # the tests see a variety of actions, not a saturated corner
    assert np.mean(np.abs(want) < 0.999) > 0.3


def test_mirror_views_give_the_mirrored_swapped_command():
    """a(P o) = [M a_1(o), M a_0(o)] for the mirror-equivariant and the shared actors."""
    from agents.policies import mirror_of
    from slung_env.envs.multi_agent import MIRROR_ACTION
    for spec in ("ppo:dagger_track", "marl:marl_hover"):
        actor = make_policy_controller(spec).actor
        perm, sign = mirror_of(actor.obs_dim)
        o = _observations(actor.obs_dim, np.random.default_rng(3), 1)[0] * 0.3
        a, b = actor(o), actor(o[perm] * sign)
        if spec.startswith("marl"):  # mirror before normalising: exact
            np.testing.assert_allclose(b, np.concatenate([a[3:] * MIRROR_ACTION,
                                                          a[:3] * MIRROR_ACTION]), atol=1e-6)
        else:  # the normalisation statistics are mirror-symmetric only approximately
            assert np.max(np.abs(b - np.concatenate([a[3:], a[:3]]) * np.tile(MIRROR_ACTION, 2))
                          ) < 0.5


def test_bad_actor_fields_are_named():
    w = (np.zeros((4, 3), np.float32), np.zeros((2, 4), np.float32))
    b = (np.zeros(4, np.float32), np.zeros(2, np.float32))
    with pytest.raises(ValueError, match="activation"):
        NumpyActor(w, b, "elu")
    with pytest.raises(ValueError, match="views"):
        NumpyActor(w, b, "tanh", views="both")
    with pytest.raises(ValueError, match="perm, sign"):
        NumpyActor(w, b, "tanh", views="agents")
    with pytest.raises(ValueError, match="equal length"):
        NumpyActor(w, b[:1], "tanh")


def test_unknown_network_falls_back_to_predict():
    """A policy with a layer the numpy actor does not compute keeps SB3's predict."""
    import gymnasium
    from stable_baselines3 import PPO
    from torch import nn

    env = gymnasium.make("Pendulum-v1")
    model = PPO("MlpPolicy", env, policy_kwargs={"activation_fn": nn.ELU,
                                                 "net_arch": [8]}, device="cpu")
    assert NumpyActor.from_sb3(model) is None
    model = PPO("MlpPolicy", env, policy_kwargs={"activation_fn": nn.ReLU,
                                                 "net_arch": [8, 8]}, device="cpu")
    actor = NumpyActor.from_sb3(model)
    assert actor is not None and actor.activation == "relu"
    o = np.random.default_rng(0).normal(size=(16, 3)).astype(np.float32)
    want = np.clip(model.predict(o, deterministic=True)[0], -1, 1)
    np.testing.assert_allclose(np.stack([actor(x) for x in o]), want, atol=1e-6)


def test_vehicle_actors_act_on_their_own_observations_as_the_joint_actor():
    """Decentralised execution: each vehicle's actor on its own PettingZoo observation gives
    its half of the mirror-equivariant joint action."""
    from slung_env.envs.multi_agent import MIRROR_ACTION
    from slung_env.envs.tracking_multi_agent import tracking_parallel_env
    ctrl = make_policy_controller("ppo:dagger_track")
    joint = ctrl.actor
    v0, v1 = joint.vehicle_actors()
    env = tracking_parallel_env(**ctrl.config.env.env_kwargs())
    obs, _ = env.reset(seed=4)
    rng = np.random.default_rng(0)
    for _ in range(20):
        a = joint(obs["uav_0"])  # uav_0's view is the world frame: the joint observation
        np.testing.assert_allclose(v0(obs["uav_0"]), a[:3], atol=1e-6)
        np.testing.assert_allclose(v1(obs["uav_1"]) * MIRROR_ACTION, a[3:], atol=1e-6)
        act = {"uav_0": a[:3] + 0.05 * rng.normal(size=3),
               "uav_1": a[3:] * MIRROR_ACTION + 0.05 * rng.normal(size=3)}
        obs, *_ = env.step({k: np.clip(v, -1, 1).astype(np.float32) for k, v in act.items()})
    with pytest.raises(ValueError, match="mirror-equivariant"):
        make_policy_controller("ppo:ppo_shielded_hover").actor.vehicle_actors()
