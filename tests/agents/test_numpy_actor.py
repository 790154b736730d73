"""The numpy actor of every shipped policy acts as its torch (or exported) actor does."""

import numpy as np
import pytest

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
    obs = _observations(ctrl.model.observation_space.shape[0], rng)
    # SB3's predict / the export's, one observation per call as the controller acts
    want = np.stack([joint_action(ctrl.model, ctrl.normalizer, o[None], ctrl.kind)[0]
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
