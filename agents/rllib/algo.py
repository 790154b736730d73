"""RLlib ``PPOConfig`` (new API stack: RLModule, Learner, EnvRunner, ConnectorV2) from an
``RLlibConfig``.

- Model: RLlib's default PPO torch RLModule, separate policy and value MLPs
  (``vf_share_layers`` off, as SB3's default), a state-independent (free) log std.
- Observation normalisation: RLlib's ``MeanStdFilter`` env-to-module connector (running mean
  and std per agent, synchronised over the env runners every iteration).
- Multi-agent: one module ``SHARED_POLICY``; ``policy_mapping_fn`` maps both UAVs to it.
- Single agent: each env runner steps one native vector env of
  ``num_envs_per_env_runner`` sub-envs (``gym_env_vectorize_mode="vector_entry_point"``).
"""

from __future__ import annotations

from typing import Any

from agents.rllib.config import RLlibConfig
from agents.rllib.envs import MULTI_AGENT_ENV, SHARED_POLICY, SINGLE_AGENT_ENV, env_context

__all__ = ["build_ppo_config", "module_ids", "shared_policy_mapping"]


def shared_policy_mapping(agent_id: Any, episode: Any = None, **kwargs: Any) -> str:
    """Both UAVs act through the one shared module."""
    return SHARED_POLICY


def module_ids(cfg: RLlibConfig) -> tuple[str, ...]:
    """The RLModule ids the algorithm trains."""
    from ray.rllib.core import DEFAULT_MODULE_ID
    return (SHARED_POLICY,) if cfg.multi_agent else (DEFAULT_MODULE_ID,)


def _obs_filter(multi_agent: bool, clip: float) -> Any:
    def build(env: Any = None, spaces: Any = None, device: Any = None) -> Any:
        from ray.rllib.connectors.env_to_module import MeanStdFilter
        return MeanStdFilter(multi_agent=multi_agent, clip_by_value=clip)
    return build


def build_ppo_config(cfg: RLlibConfig) -> Any:
    """The ``ray.rllib.algorithms.ppo.PPOConfig`` of ``cfg`` (not built).

    The learner runs in the driver (``num_learners=0``); ``train.num_env_runners`` sampling
    processes each take one CPU.
    """
    from ray.rllib.algorithms.ppo import PPOConfig
    from ray.rllib.core.rl_module.default_model_config import DefaultModelConfig
    p, t = cfg.ppo, cfg.train
    lr: Any = p.learning_rate
    if p.lr_schedule == "linear":
        # RLlib's piecewise-linear schedule over sampled env steps; it ends at a tiny rate
        # rather than 0 (a zero rate is refused by some optimisers' checks).
        lr = [[0, p.learning_rate], [t.total_env_steps, p.learning_rate * 1e-3]]
    model = DefaultModelConfig(fcnet_hiddens=list(p.net_arch), fcnet_activation=p.activation,
                               vf_share_layers=False, free_log_std=True)
    config = (
        PPOConfig()
        .environment(MULTI_AGENT_ENV if cfg.multi_agent else SINGLE_AGENT_ENV,
                     env_config=env_context(cfg), disable_env_checking=True)
        .env_runners(
            num_env_runners=t.num_env_runners,
            num_envs_per_env_runner=t.num_envs_per_env_runner,
            num_cpus_per_env_runner=1,
            rollout_fragment_length="auto",
            gym_env_vectorize_mode="sync" if cfg.multi_agent else "vector_entry_point",
            env_to_module_connector=(_obs_filter(cfg.multi_agent, t.clip_obs)
                                     if t.normalize_obs else None),
        )
        .learners(num_learners=0)
        .training(
            lr=lr, gamma=p.gamma, lambda_=p.gae_lambda, clip_param=p.clip_param,
            vf_clip_param=p.vf_clip_param, vf_loss_coeff=p.vf_loss_coeff,
            entropy_coeff=p.entropy_coeff, use_kl_loss=p.use_kl_loss, kl_coeff=p.kl_coeff,
            kl_target=p.kl_target, grad_clip=p.grad_clip, grad_clip_by="global_norm",
            train_batch_size_per_learner=p.train_batch_size, minibatch_size=p.minibatch_size,
            num_epochs=p.num_epochs,
        )
        .rl_module(model_config=model)
        .debugging(seed=t.seed, log_level="WARN")
    )
    if cfg.multi_agent:
        config = config.multi_agent(policies={SHARED_POLICY},
                                    policy_mapping_fn=shared_policy_mapping)
    return config
