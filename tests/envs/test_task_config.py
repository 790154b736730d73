"""The task config trees: frozen, validated, YAML round-trip, the option list declared once."""

import dataclasses
import inspect

import pytest

from slung_env.envs.config import RewardWeights
from slung_env.envs.task_config import (
    HoverTaskConfig,
    TrackingTaskConfig,
    UnknownKeyError,
    UnknownOptionError,
    tracking_v1_config,
)
from slung_env.scenarios.randomization import DomainRandomization
from slung_env.scenarios.tracking_config import TrackingConfig, load_tracking_config

TREES = [HoverTaskConfig.default(), TrackingTaskConfig.default(), tracking_v1_config(),
         TrackingTaskConfig.default().with_options(tracking=False, domain_randomization=False,
                                                   reward_weights={"alive": 4.0})]


@pytest.mark.parametrize("cfg", TREES, ids=["hover", "tracking", "tracking_v1", "edited"])
def test_dict_and_yaml_round_trip(cfg, tmp_path):
    cls = type(cfg)
    assert cls.from_dict(cfg.to_dict()) == cfg
    assert cls.from_yaml(cfg.to_yaml(tmp_path / "task.yaml")) == cfg


def test_trees_are_frozen_and_branches_are_the_existing_dataclasses():
    cfg = TrackingTaskConfig.default()
    with pytest.raises(dataclasses.FrozenInstanceError):
        cfg.episode_length_s = 1.0  # type: ignore[misc]
    assert isinstance(cfg.reward, RewardWeights)
    assert isinstance(cfg.reference, TrackingConfig)
    assert isinstance(cfg.domain, DomainRandomization)
    assert cfg.reference == load_tracking_config()  # the shipped distribution


def test_partial_mapping_keeps_the_other_defaults():
    cfg = TrackingTaskConfig.from_dict({"observation": {"kind": "absolute"},
                                        "reference": {"weights": {"hover": 1.0}}})
    default = TrackingTaskConfig.default()
    assert cfg.observation.kind == "absolute"
    assert cfg.observation.error_integral == default.observation.error_integral
    assert cfg.reference.weights.hover == 1.0
    assert cfg.reference.weights.lissajous == default.reference.weights.lissajous
    assert cfg.reference.lissajous == default.reference.lissajous
    assert TrackingTaskConfig.from_dict({"reference": None}).reference is None
    assert TrackingTaskConfig.from_dict({"domain": False}).domain is None


@pytest.mark.parametrize("data, key", [
    ({"observaton": {}}, "task config.observaton"),
    ({"observation": {"knd": "absolute"}}, "task config.observation.knd"),
    ({"reward": {"alive_bonus": 1.0}}, "task config.reward.alive_bonus"),
    ({"reference": {"lissajous": {"period": [1, 2]}}}, "task config.reference.lissajous.period"),
])
def test_unknown_keys_are_named_with_the_allowed_ones(data, key):
    with pytest.raises(UnknownKeyError, match=f"{key}.*allowed") as err:
        TrackingTaskConfig.from_dict(data)
    assert isinstance(err.value, ValueError)


@pytest.mark.parametrize("options, match", [
    ({"command_filter_s": 0.0}, r"command_filter_s must be a finite number > 0 \(s\); got 0.0"),
    ({"command_rate": "spline"}, "command_rate must be one of"),
    ({"observation": "relative"}, "observation must be one of"),
    ({"error_integral": 1}, "error_integral must be a bool"),
    ({"thrust_scale_n": -2.0}, r"thrust_scale_n must be a finite number > 0 \(N\)"),
    ({"reward_weights": {"alive": -1.0}}, r"reward_weights: RewardWeights.alive must be"),
    ({"tracking": {"duration_s": -1.0}}, "tracking: TrackingConfig.duration_s must be"),
    ({"action_mode": "residual"}, "command_rate 'filtered' needs action_mode"),
    ({"episode_length_s": 0.0}, "episode_length_s must be"),
])
def test_bad_values_name_the_field_and_the_range(options, match):
    with pytest.raises(ValueError, match=match):
        TrackingTaskConfig.default().with_options(**options)


def test_unknown_options_are_a_type_error_listing_the_allowed():
    with pytest.raises(UnknownOptionError,
                       match=r"unexpected keyword argument 'obsrvation'.*allowed.*'observation'"):
        TrackingTaskConfig.default().with_options(obsrvation="absolute")
    with pytest.raises(TypeError, match="command_rate"):  # a tracking option on hover
        HoverTaskConfig.default().with_options(command_rate="none")


def test_keyword_overrides_merge_onto_the_config():
    base = TrackingTaskConfig.default().with_options(reward_weights={"alive": 4.0})
    cfg = base.with_options(reward_weights={"effort": 0.0}, expert=True,
                            expert_model="true", tracking={"weights": {"hover": 0.5}})
    assert (cfg.reward.alive, cfg.reward.effort) == (4.0, 0.0)
    assert cfg.expert.enabled and cfg.expert.model == "true"
    assert cfg.reference.weights.hover == 0.5
    assert cfg.with_options(tracking=False).reference is None
    assert cfg.with_options(tracking=None).reference == load_tracking_config()


def test_the_option_list_is_the_tree():
    """Every place that takes the tracking task's options derives their names from
    ``TrackingTaskConfig.keywords()`` instead of listing them."""
    from agents.config import EnvConfig
    from slung_env.envs.tracking_adapter import TrackingAdapter
    from slung_env.envs.tracking_env import SlungLoadTrackingEnv
    from slung_env.envs.tracking_multi_agent import SlungLoadTrackingParallelEnv
    from slung_env.vector.arguments import ENV_KWARGS
    from slung_env.vector.tracking import SlungLoadTrackingVectorEnv

    tracking = set(TrackingTaskConfig.keywords())
    assert {"command_rate", "observation", "error_integral", "expert_model", "tracking",
            "domain_randomization", "reward_weights", "episode_length_s"} <= tracking
    for cls in (SlungLoadTrackingEnv, SlungLoadTrackingParallelEnv, SlungLoadTrackingVectorEnv,
                TrackingAdapter):
        params = set(inspect.signature(cls.__init__).parameters)
        assert not params & tracking, (cls.__name__, params & tracking)
    assert tracking <= {f.name for f in dataclasses.fields(EnvConfig)}
    assert ENV_KWARGS == set(HoverTaskConfig.keywords()) | {"config", "params"}


def test_env_config_defaults_follow_the_task():
    from agents.config import EnvConfig

    v1 = EnvConfig(env_id="SlungLoad-v1")
    assert v1.task_config() == tracking_v1_config().with_options(episode_length_s=5.0)
    hover = EnvConfig()
    assert hover.task_config() == HoverTaskConfig.default().with_options(episode_length_s=5.0)
    with pytest.raises(ValueError, match="env.observation needs env.env_id SlungLoad-v1"):
        EnvConfig(observation="formation")
