"""Behaviour cloning / DAgger of the env's expert (AT-DEA), then PPO fine-tuning.

``SlungLoad-v1`` with ``expert=True`` puts AT-DEA's command, expressed as an action of the
env's action mode, in ``info["expert_action"]`` for the state of every observation.
``train_with_bc`` (config section ``bc``, ``agents.config.BCConfig``):

1. round 0 steps ``collect_envs`` shielded training envs with the expert's actions; round
   k > 0 steps them with the current policy's deterministic action, replaced by the expert's
   with probability ``beta ** k`` (DAgger); every visited state is labelled with the
   expert's action;
2. after each round the observation normalisation is set from all states so far and the SB3
   policy's action mean is fitted to the labels (mean squared error, Adam);
3. every round's model (and its ``VecNormalize`` statistics) is saved as
   ``bc_round_<k>.zip``, the last one as ``bc_model.zip``, and
   ``agents.training.run_training`` continues from it with PPO (optionally with the policy
   frozen for ``critic_warmup_steps`` so the value function catches up first).

``algo: marl`` clones one policy shared by both vehicles (``agents.marl``): the data are
still collected in the single-agent env (the PettingZoo env equals it step for step), each
state is turned into both agents' views (``agent_views``: ``uav_1`` sees the mirrored
observation and is labelled with its half of the expert's command, mirrored back), and the
joint action of the shared policy is ``[pi(o), M pi(mirror(o))]`` (``joint_action``), as
``PolicyController(kind="marl")`` and the PettingZoo env apply it (both functions are in
``agents.policies``).

The held-out evaluation of each round (``train.eval_scenario``) only records the curve.
"""

from __future__ import annotations

import dataclasses
import json
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import torch

from agents.common import make_env
from agents.common import make_vec_env as make_single_agent_vec_env
from agents.config import BCConfig, TrainingConfig
from agents.mirror_policy import symmetric_statistics
from agents.policies import ObsNormalizer, PolicyController, agent_views, joint_action
from agents.training import (
    build_model,
    count_hard_limits,
    evaluate_policy_rmse,
    new_hard_limit_counts,
    run_training,
    save_artefacts,
    wrap_normalize,
)
from agents.warm_start import HIDDEN_VAR, CriticWarmup, input_indices
from slung_env.envs.termination import termination_name

#: Smallest variance of an observation entry in the normalisation set from BC data.
VAR_FLOOR = 1e-4
#: The last-action fields of the observation (both UAVs' blocks of the v0 layout).
LAST_ACTION = ("last_action_0", "last_action_1")

__all__ = ["collect", "fit_policy", "CriticWarmup", "train_with_bc", "validation_rmse"]


def collect(envs: list[Any], steps: int, rng: np.random.Generator, model: Any = None,
            normalizer: ObsNormalizer | None = None, expert_prob: float = 1.0,
            limits: dict[str, int] | None = None, kind: str = "ppo"
            ) -> tuple[np.ndarray, np.ndarray, dict[str, int]]:
    """Roll out ``envs`` for ``steps`` env steps in total; label every state with the expert.

    Args:
        envs: Gymnasium envs with ``expert=True`` (already reset once; they continue).
        steps: total env steps (split evenly over the envs).
        rng: draws the expert/policy choice per step.
        model, normalizer: the policy (None: expert only).
        expert_prob: probability of sending the expert's action instead of the policy's.
        limits: ``agents.training.new_hard_limit_counts()`` to add every step's hard-limit
            count to (the envs carry ``HardLimitMonitor``), or None.
        kind: the policy's kind, ``"ppo"`` or ``"marl"`` (``agents.policies.joint_action``).

    Returns:
        (observations (N, obs) float32, expert actions (N, 6) float32, counts of episode
        ends by termination reason).
    """
    obs_list, act_list = [], []
    ends: dict[str, int] = {}
    state = [getattr(e, "_bc_last", None) for e in envs]
    for k, env in enumerate(envs):
        if state[k] is None:
            obs, info = env.reset()
            state[k] = (obs, info["expert_action"])
    for _ in range(max(1, steps // len(envs))):
        obs_now = np.stack([s[0] for s in state])
        labels = np.stack([s[1] for s in state])
        obs_list.append(obs_now)
        act_list.append(labels)
        if model is None:
            actions = labels.astype(np.float64)
        else:
            actions = joint_action(model, normalizer, obs_now, kind)
            use_expert = rng.random(len(envs)) < expert_prob
            actions[use_expert] = labels[use_expert]
        for k, env in enumerate(envs):
            obs, _, term, trunc, info = env.step(actions[k])
            if limits is not None:
                count_hard_limits(limits, info)
            if term or trunc:
                reason = termination_name(info["termination_code"]) or "time_limit"
                ends[reason] = ends.get(reason, 0) + 1
                obs, info = env.reset()
            state[k] = (obs, info["expert_action"])
    for k, env in enumerate(envs):
        env._bc_last = state[k]
    return (np.concatenate(obs_list).astype(np.float32),
            np.concatenate(act_list).astype(np.float32), ends)


def fit_policy(model: Any, obs_n: np.ndarray, actions: np.ndarray, epochs: int,
               batch_size: int, learning_rate: float, seed: int = 0,
               cosine_lr: bool = False) -> float:
    """Fit the SB3 policy's action mean to ``actions`` on normalised observations ``obs_n``
    (Adam; ``cosine_lr``: step size annealed to 0 over the ``epochs``).

    Returns:
        Mean squared error of the last epoch (action units^2).
    """
    policy = model.policy
    params = [*policy.mlp_extractor.policy_net.parameters(), *policy.action_net.parameters()]
    opt = torch.optim.Adam(params, lr=learning_rate)
    x = torch.as_tensor(obs_n, dtype=torch.float32)
    y = torch.as_tensor(actions, dtype=torch.float32)
    gen = torch.Generator().manual_seed(seed)
    steps = epochs * -(-x.shape[0] // batch_size)
    schedule = torch.optim.lr_scheduler.CosineAnnealingLR(opt, steps) if cosine_lr else None
    loss_sum = 0.0
    policy.train()
    for _ in range(epochs):
        perm = torch.randperm(x.shape[0], generator=gen)
        loss_sum, batches = 0.0, 0
        for lo in range(0, x.shape[0], batch_size):
            idx = perm[lo:lo + batch_size]
            mean = policy.get_distribution(x[idx]).distribution.mean
            loss = torch.mean((mean - y[idx]) ** 2)
            opt.zero_grad()
            loss.backward()
            opt.step()
            if schedule is not None:
                schedule.step()
            loss_sum += loss.item()
            batches += 1
        loss_sum /= max(batches, 1)
    policy.eval()
    return loss_sum


def validation_rmse(model: Any, normalizer: ObsNormalizer, cfg: TrainingConfig,
                    seeds: tuple[int, ...] = (1000, 1001, 1002, 1003)) -> dict[str, Any]:
    """RMS payload position error (m) of the deterministic policy on training-distribution
    episodes (env seeds ``seeds``, shielded as in training): the tuning signal."""
    vcfg = dataclasses.replace(cfg, env=dataclasses.replace(cfg.env, expert=False))
    errs, ends = [], []
    for seed in seeds:
        env = make_env(vcfg, seed)()
        obs, _ = env.reset(seed=seed)
        e, reason = [], None
        while True:
            action = joint_action(model, normalizer, obs[None], cfg.algo)[0]
            obs, _, term, trunc, info = env.step(action)
            e.append(info["position_error_m"])
            if term or trunc:
                reason = termination_name(info["termination_code"])
                break
        errs.append(float(np.sqrt(np.mean(np.square(e)))))
        ends.append(reason)
        env.close()
    return {"rmse_m": float(np.mean(errs)), "per_episode_m": [round(v, 4) for v in errs],
            "terminations": ends}


def hidden_entries(bc: BCConfig, size: int) -> np.ndarray | None:
    """Indices of the entries ``bc`` hides (``hide_last_action``, ``hide_inputs``) in an
    observation of ``size`` entries; None if it hides none.

    Raises:
        ValueError: from ``agents.warm_start.input_indices`` (unknown name, or beyond
            ``size``).
    """
    names = (LAST_ACTION if bc.hide_last_action else ()) + bc.hide_inputs
    return input_indices(names, size, "bc.hide_inputs") if names else None


def _set_obs_rms(venv: Any, obs: np.ndarray, hide: np.ndarray | None = None,
                 mirror_symmetric: bool = False) -> ObsNormalizer:
    """Set ``venv``'s normalisation from ``obs``; ``mirror_symmetric``: from ``obs`` pooled
    with its mirror image (``agents.mirror_policy.symmetric_statistics``)."""
    if mirror_symmetric:
        mean, var = symmetric_statistics(obs)
    else:
        mean, var = obs.mean(axis=0), obs.var(axis=0)
    venv.obs_rms.mean = mean.astype(np.float64)
    # floor: an entry that hardly varies in the data must not blow up when it does at test
    venv.obs_rms.var = np.maximum(var, VAR_FLOOR).astype(np.float64)
    if hide is not None:  # normalised to ~0: the policy cannot lean on these entries
        venv.obs_rms.mean[hide] = 0.0
        venv.obs_rms.var[hide] = HIDDEN_VAR
    venv.obs_rms.count = float(obs.shape[0])
    return ObsNormalizer.from_vecnormalize(venv)


def train_with_bc(cfg: TrainingConfig, out_dir: str | Path, progress_bar: bool = False,
                  tb: bool = True, make_vec_env: Callable[[TrainingConfig], Any] | None = None
                  ) -> dict[str, Any]:
    """BC / DAgger per ``cfg.bc``, then PPO per ``cfg.ppo`` / ``cfg.train`` (``run_training``).

    Writes ``bc_model.zip`` (+ companions) and ``bc_curve.json`` besides ``run_training``'s
    files; the summary gains ``bc`` (per-round losses, validation and held-out RMSE, wall s).

    Args:
        make_vec_env: builds the training vec env of ``cfg`` (the model's spaces and
            normaliser, and PPO's env): ``agents.marl.make_vec_env`` for ``algo: marl``
            (the caller picks the algorithm's module); None: the single-agent
            ``agents.common.make_vec_env``.

    Raises:
        ValueError: no ``bc`` section, env not ``SlungLoad-v1``, or ``algo: marl`` without
            ``make_vec_env``.
    """
    kind = cfg.algo
    if make_vec_env is None:
        if kind == "marl":
            raise ValueError("train_with_bc with algo 'marl' needs make_vec_env="
                             "agents.marl.make_vec_env (the per-agent training env)")
        make_vec_env = make_single_agent_vec_env
    if cfg.bc is None:
        raise ValueError("train_with_bc needs a `bc` section in the training config")
    if cfg.env.env_id != "SlungLoad-v1":
        raise ValueError("behaviour cloning needs env.env_id SlungLoad-v1 (the expert labels)")
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    bc = cfg.bc
    t0 = time.time()
    # the model's spaces and VecNormalize are the training env's (per agent for marl); the
    # data come from single-agent envs with the expert's labels either way
    venv = wrap_normalize(cfg, make_vec_env(cfg), None)
    hidden = hidden_entries(bc, venv.observation_space.shape[0])  # bad names fail here
    model = build_model(cfg, venv, None)
    ecfg = dataclasses.replace(cfg, env=dataclasses.replace(cfg.env, expert=True))
    envs = [make_env(ecfg, cfg.train.seed + 100 + k)() for k in range(bc.collect_envs)]
    rng = np.random.default_rng(cfg.train.seed)
    all_obs, all_act, curve = [], [], []
    limits = new_hard_limit_counts()
    eval_s = 0.0
    normalizer = None
    for rnd in range(bc.rounds):
        prob = 1.0 if rnd == 0 else bc.beta ** rnd
        obs, act, ends = collect(envs, bc.steps_per_round, rng,
                                 None if rnd == 0 else model, normalizer, prob, limits, kind)
        if kind == "marl":
            obs, act = agent_views(obs, act)
        all_obs.append(obs)
        all_act.append(act)
        data_obs = np.concatenate(all_obs)
        normalizer = _set_obs_rms(venv, data_obs, hidden, cfg.ppo.mirror_equivariant)
        loss = fit_policy(model, normalizer(data_obs), np.concatenate(all_act), bc.epochs,
                          bc.batch_size, bc.learning_rate, cfg.train.seed + rnd,
                          bc.cosine_lr)
        t_eval = time.time()
        val = validation_rmse(model, normalizer, cfg)
        held = evaluate_policy_rmse(PolicyController(model, cfg, kind, normalizer),
                                    cfg.train.eval_scenario, cfg.train.eval_seeds)
        eval_s += time.time() - t_eval
        point = {"round": rnd, "expert_prob": prob, "samples": int(data_obs.shape[0]),
                 "bc_mse": round(loss, 5), "episode_ends": ends,
                 "validation_rmse_m": round(val["rmse_m"], 4),
                 "validation_terminations": val["terminations"],
                 "hard_limit_counts": dict(limits),
                 **{f"heldout_rmse_{a}_m": round(held["rmse_m"][a], 4) for a in "xyz"},
                 "heldout_terminated": any(t is not None for t in held["terminated"]),
                 "wall_s": round(time.time() - t0 - eval_s, 1)}
        curve.append(point)
        print(f"[bc] {point}", flush=True)
        (out_dir / "bc_curve.json").write_text(json.dumps(curve, indent=1))
        save_artefacts(model, cfg, out_dir / f"bc_round_{rnd}.zip", summary={"bc": curve})
    for env in envs:
        env.close()
    bc_wall = time.time() - t0 - eval_s
    save_artefacts(model, cfg, out_dir / "bc_model.zip", summary={"bc": curve})
    venv.close()
    summary: dict[str, Any] = {"bc": curve, "bc_wall_s": round(bc_wall, 1)}
    if cfg.train.total_timesteps > 1:
        extra = [CriticWarmup(bc.critic_warmup_steps)] if bc.critic_warmup_steps else []
        summary.update(run_training(cfg, out_dir, make_vec_env(cfg), kind,
                                    2 if kind == "marl" else 1,
                                    out_dir / "bc_model.zip", progress_bar, tb,
                                    extra_callbacks=extra, wall_offset_s=bc_wall))
    (out_dir / "bc_summary.json").write_text(json.dumps(summary, indent=1))
    return summary
