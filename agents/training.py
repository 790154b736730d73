"""The training machinery shared by PPO and MARL: model, normalisation, callbacks, the loop.

``agents.ppo`` and ``agents.marl`` only build their vector envs and call ``run_training``;
everything after that is here and identical for both:

- ``build_model``: SB3 ``PPO`` from ``cfg.ppo`` (or loaded from a checkpoint to resume);
- ``wrap_normalize``: ``VecNormalize`` (fresh, or the checkpoint's statistics);
- ``HardLimitCounter``: counts steps whose applied command broke a hard limit
  (``info["hard_limit_*"]`` from ``agents.common.HardLimitMonitor``), shield activity, and the
  episode outcomes (episodes, terminations by the name of ``info["termination_code"]``, the
  sum of ``info["cost"]``);
- ``ClosedLoopEval``: every ``eval_freq`` steps, the closed-loop RMSE of the current policy
  through ``slung_env.evaluation.evaluate`` (the numbers of scripts/evaluate.py), or with
  ``train.eval_draws`` its success rate and RMSE on draws of the tracking task
  (``evaluate_policy_draws``); keeps ``best_model.zip`` (the point ``checkpoint_score``
  ranks first) and ``curve.json``;
- ``save_artefacts``: a model and its companion files (``agents.common.artefact_paths``);
- ``run_training``: callbacks, ``learn``, checkpoints, resume, final evaluation, summary.

Files written into ``out_dir``:

| file | content |
|---|---|
| ``tb/<ALGO>_1/`` | TensorBoard: SB3's scalars plus ``eval/rmse_*_m``, ``safety/*`` |
| ``checkpoints/`` | ``model_<steps>_steps.zip`` + ``model_vecnormalize_<steps>_steps.pkl`` |
| ``model.zip`` | final model; ``model.yaml`` (its config), ``model_obs_norm.npz``, |
|  | ``model_vecnormalize.pkl``, ``model_summary.json`` (curve, violations, times) |
| ``best_model.zip`` | the evaluation with the lowest hover RMS (same companion files) |
| ``config.yaml`` | the config of the run |

``run_training(..., resume=CHECKPOINT)`` continues from a checkpoint (model + VecNormalize
stats) with ``reset_num_timesteps=False`` into the same TensorBoard run; ``total_timesteps`` is
then the overall target, and the curve of the earlier run is kept (read from
``model_summary.json`` / ``curve.json`` in ``out_dir``).
"""

from __future__ import annotations

import json
import math
import time
from pathlib import Path
from typing import Any

import numpy as np
import torch
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import BaseCallback, CallbackList, CheckpointCallback
from stable_baselines3.common.utils import get_linear_fn
from stable_baselines3.common.vec_env import VecNormalize

from agents.asymmetric import AsymmetricPolicy, find_attr
from agents.common import HARD_LIMIT_KINDS, artefact_paths, config_path, vecnormalize_for
from agents.config import TrainingConfig, load_config, save_config
from agents.mirror_policy import MirrorEquivariantPolicy
from agents.policies import ObsNormalizer, PolicyController, resolve_policy_path
from agents.warm_start import CriticWarmup, warm_start
from slung_env.distribution import check_training_seeds, evaluate_distribution
from slung_env.envs.termination import termination_name
from slung_env.evaluation import evaluate
from slung_env.model.params import SystemParams

__all__ = ["build_model", "wrap_normalize", "HardLimitCounter", "ClosedLoopEval",
           "TRUE_STATE_KINDS", "true_state_violations", "new_hard_limit_counts",
           "count_hard_limits",
           "save_artefacts", "run_training", "evaluate_policy_rmse", "evaluate_policy_draws",
           "checkpoint_score"]


def evaluate_policy_rmse(controller: PolicyController, scenario: str, seeds: tuple[int, ...]
                         ) -> dict[str, Any]:
    """Mean over ``seeds`` of the closed-loop summary (RMSE per axis and its norm, m).

    Each run is ``slung_env.evaluation.evaluate``, so a point of the learning curve is what
    scripts/evaluate.py reports for the same policy, scenario and seed.
    """
    rows = [evaluate(controller, scenario, seed=seed, params=controller.params)[0]
            for seed in seeds]
    rmse = {a: float(np.mean([r["rmse_m"][a] for r in rows])) for a in "xyz"}
    return {"rmse_m": rmse, "rmse_max_axis_m": max(rmse.values()),
            "rmse_3d_m": float(np.sqrt(sum(v * v for v in rmse.values()))),
            "max_abs_error_m": {a: float(np.max([r["max_abs_error_m"][a] for r in rows]))
                                for a in "xyz"},
            "terminated": [r["terminated"] for r in rows]}


def evaluate_policy_draws(controller: PolicyController, draws: int, seed: int
                          ) -> dict[str, Any]:
    """The policy on draws ``seed .. seed + draws - 1`` of the tracking task's distribution
    (``slung_env.distribution.evaluate_distribution``, in this process), summarised as
    ``evaluate_policy_rmse`` is (per-axis RMSE: the median over the draws) plus
    ``success_rate``; ``terminated`` lists each draw's termination reason (None: none).

    Raises:
        ValueError: draws reaching into the evaluation range.
    """
    check_training_seeds(seed, draws, "train.eval_draw_seed")
    report = evaluate_distribution(lambda: controller, draws, seed)
    rmse = {a: report["rmse_m"][a]["median"] for a in "xyz"}
    return {"rmse_m": rmse, "rmse_max_axis_m": max(rmse.values()),
            "rmse_3d_m": float(np.sqrt(sum(v * v for v in rmse.values()))),
            "success_rate": report["success_rate"],
            "terminated": [d["termination_reason"] for d in report["per_draw"]]}


def checkpoint_score(point: dict[str, Any]) -> tuple[float, float]:
    """The rule that picks ``best_model.zip`` among a curve's points (larger is better):
    on the task's distribution, the success rate first, then the lower per-axis median RMSE;
    on a scenario, a flight that did not terminate first, then the lower RMSE."""
    first = point["success_rate"] if "success_rate" in point else float(not point["terminated"])
    return (first, -point["rmse_max_axis_m"])


#: Hard limits on the true state with the true parameters, counted beside the monitor's
#: (``HARD_LIMIT_KINDS``: the applied command at the state the shield measures): what the
#: vehicles lived through. ``slack``: a cable's true tension at or below
#: ``cables.slack_threshold_n``; ``tension_max``: a true tension above
#: ``limits.tension_max_n``; ``tilt``: a UAV's body tilt (``info["uav_tilt_deg"]``) above
#: ``limits.tilt_max_deg``. The limits are the nominal ``SystemParams()``' (no task changes
#: them; the randomised parameters move the state, not the limits).
TRUE_STATE_KINDS = ("slack", "tension_max", "tilt")
_NOMINAL = SystemParams()
_SLACK_N = _NOMINAL.cables.slack_threshold_n
_TENSION_MAX_N = _NOMINAL.limits.tension_max_n
_TILT_MAX_DEG = _NOMINAL.limits.tilt_max_deg


def new_hard_limit_counts() -> dict[str, int]:
    """Zeroed counts of ``count_hard_limits``: the monitor's kinds, ``any``, ``steps``, the
    shield's fallbacks and corrections, and ``true_<kind>`` / ``true_any`` per
    ``TRUE_STATE_KINDS``."""
    return {k: 0 for k in (*HARD_LIMIT_KINDS, "any", "steps", "shield_fallbacks",
                           "shield_corrections", *(f"true_{k}" for k in TRUE_STATE_KINDS),
                           "true_any")}


def true_state_violations(info: dict[str, Any]) -> dict[str, bool]:
    """Which ``TRUE_STATE_KINDS`` a step's true state breaks (``info["tension_n"]`` (2,) N,
    ``info["uav_tilt_deg"]`` (2,) deg), either vehicle or cable."""
    tension = np.asarray(info["tension_n"])
    return {"slack": bool(np.any(tension <= _SLACK_N)),
            "tension_max": bool(np.any(tension > _TENSION_MAX_N)),
            "tilt": bool(np.any(np.asarray(info["uav_tilt_deg"]) > _TILT_MAX_DEG))}


def count_hard_limits(counts: dict[str, int], info: dict[str, Any]) -> None:
    """Add one env step's ``hard_limit_*`` flags, its true-state violations
    (``true_state_violations``) and the shield's activity (``safety_fallback``,
    ``safety_correction_norm_n``) to ``counts``; a step without the monitor's entries is not
    counted."""
    if "hard_limit_any" not in info:
        return
    counts["steps"] += 1
    for k in (*HARD_LIMIT_KINDS, "any"):
        counts[k] += int(info[f"hard_limit_{k}"])
    if "uav_tilt_deg" in info:
        true = true_state_violations(info)
        for k, broken in true.items():
            counts[f"true_{k}"] += int(broken)
        counts["true_any"] += int(any(true.values()))
    if "safety_fallback" in info:
        counts["shield_fallbacks"] += int(info["safety_fallback"] != 0)
        counts["shield_corrections"] += int(info["safety_correction_norm_n"] > 1e-9)


#: the info entries ``count_hard_limits`` and ``HardLimitCounter`` read
_COUNTED_KEYS = (*(f"hard_limit_{k}" for k in (*HARD_LIMIT_KINDS, "any")), "tension_n",
                 "uav_tilt_deg", "safety_fallback", "safety_correction_norm_n", "cost",
                 "termination_code")


def count_hard_limit_rows(counts: dict[str, int], outcomes: dict[str, Any],
                          rows: dict[str, tuple[np.ndarray, np.ndarray]],
                          dones: np.ndarray) -> None:
    """``count_hard_limits`` and ``HardLimitCounter``'s outcomes for one step of N sub-envs
    at once: ``rows`` key -> (values (N, ...), present (N,)) as ``SB3VecEnv.step_rows``
    gives them, ``dones`` (N,) bool. Counts what the per-env dicts would count."""
    def row(key: str) -> tuple[np.ndarray, np.ndarray]:
        n = len(dones)
        return rows.get(key, (np.zeros(n), np.zeros(n, dtype=np.bool_)))

    cost, has_cost = row("cost")
    for v in np.where(has_cost, cost, 0.0).tolist():  # in sub-env order, as one by one
        outcomes["cost_sum"] += float(v)
    ended = np.flatnonzero(dones)
    outcomes["episodes"] += len(ended)
    code, has_code = row("termination_code")
    for k in ended.tolist():
        reason = termination_name(int(code[k]) if has_code[k] else 0)
        if reason is not None:
            outcomes["terminations"][reason] = outcomes["terminations"].get(reason, 0) + 1
    _, counted = row("hard_limit_any")
    counts["steps"] += int(counted.sum())
    for k in (*HARD_LIMIT_KINDS, "any"):
        flags, present = row(f"hard_limit_{k}")
        counts[k] += int(np.count_nonzero(flags.astype(bool) & present & counted))
    tilt, has_tilt = row("uav_tilt_deg")
    true_rows = counted & has_tilt
    if true_rows.any():
        tension = row("tension_n")[0].reshape(len(dones), -1)
        true = {"slack": np.any(tension <= _SLACK_N, axis=1),
                "tension_max": np.any(tension > _TENSION_MAX_N, axis=1),
                "tilt": np.any(tilt.reshape(len(dones), -1) > _TILT_MAX_DEG, axis=1)}
        for k, broken in true.items():
            counts[f"true_{k}"] += int(np.count_nonzero(broken & true_rows))
        counts["true_any"] += int(np.count_nonzero(
            (true["slack"] | true["tension_max"] | true["tilt"]) & true_rows))
    fallback, has_shield = row("safety_fallback")
    shielded = counted & has_shield
    if shielded.any():
        counts["shield_fallbacks"] += int(np.count_nonzero((fallback != 0) & shielded))
        norm = row("safety_correction_norm_n")[0]
        counts["shield_corrections"] += int(np.count_nonzero((norm > 1e-9) & shielded))


class HardLimitCounter(BaseCallback):
    """Counts steps whose applied command broke a hard limit (``info["hard_limit_*"]``).

    Args:
        agents_per_env: infos per env step (2 for the shared-parameter MARL vec env, whose
            two agents share one info dict; only the first of each group is counted).
        initial: counts carried over from a resumed run.
        initial_outcomes: ``outcomes`` carried over from a resumed run.

    Attributes:
        counts: steps per hard-limit kind, ``any``, ``steps``, shield fallbacks/corrections.
        outcomes: ``episodes`` (ended: terminated or truncated), ``terminations`` (reason ->
            count; a crash is a termination, design §13) and ``cost_sum`` (sum of
            ``info["cost"]`` over all steps).
    """

    def __init__(self, agents_per_env: int = 1, initial: dict[str, int] | None = None,
                 initial_outcomes: dict[str, Any] | None = None) -> None:
        super().__init__()
        self.agents_per_env = agents_per_env
        self.counts = new_hard_limit_counts()
        if initial:
            for k, v in initial.items():
                if k in self.counts:
                    self.counts[k] = int(v)
        prev = initial_outcomes or {}
        self.outcomes: dict[str, Any] = {
            "episodes": int(prev.get("episodes", 0)),
            "terminations": {str(k): int(v) for k, v in prev.get("terminations", {}).items()},
            "cost_sum": float(prev.get("cost_sum", 0.0))}

    def _init_callback(self) -> None:
        # the native vec env gives the step's entries as arrays over all sub-envs
        env = self.training_env
        while env is not None and not hasattr(env, "step_rows"):
            env = getattr(env, "venv", None)
        self._rows_env = env if self.agents_per_env == 1 else None

    def _on_step(self) -> bool:
        dones = self.locals.get("dones")
        if getattr(self, "_rows_env", None) is not None and dones is not None:
            count_hard_limit_rows(self.counts, self.outcomes,
                                  self._rows_env.step_rows(_COUNTED_KEYS), np.asarray(dones))
        else:
            self._count_infos(self.locals.get("infos", []), dones)
        if self.n_calls % 256 == 0:
            for k, v in self.counts.items():
                self.logger.record(f"safety/{k}", v)
        return True

    def _count_infos(self, infos: list[dict[str, Any]], dones: Any) -> None:
        c, o = self.counts, self.outcomes
        for i in range(0, len(infos), self.agents_per_env):
            o["cost_sum"] += float(infos[i].get("cost", 0.0))
            if dones is not None and dones[i]:
                o["episodes"] += 1
                reason = termination_name(infos[i].get("termination_code", 0))
                if reason is not None:
                    o["terminations"][reason] = o["terminations"].get(reason, 0) + 1
            count_hard_limits(c, infos[i])


class ClosedLoopEval(BaseCallback):
    """Every ``eval_freq`` env steps: closed-loop RMSE of the current policy; keeps the best.

    Args:
        cfg: training config (``eval_scenario``, ``eval_seeds``).
        out_dir: where ``best_model.zip`` and ``curve.json`` go.
        kind: ``"ppo"`` or ``"marl"``.
        start_time: wall-clock origin of the curve (s, ``time.time()``).
        curve: earlier points (resumed run).
        elapsed_offset_s: training time of the earlier run(s) (s).
    """

    def __init__(self, cfg: TrainingConfig, out_dir: Path, kind: str, start_time: float,
                 curve: list[dict[str, Any]] | None = None, elapsed_offset_s: float = 0.0,
                 counter: HardLimitCounter | None = None) -> None:
        super().__init__()
        self.cfg, self.out_dir, self.kind = cfg, out_dir, kind
        self.start_time = start_time
        self.elapsed_offset_s = elapsed_offset_s
        self.curve = list(curve or [])
        self.best = min((p["rmse_max_axis_m"] for p in self.curve), default=float("inf"))
        self.best_score = max((checkpoint_score(p) for p in self.curve),
                              default=(-math.inf, -math.inf))
        self.counter = counter
        self._next = 0

    def _init_callback(self) -> None:
        freq = self.cfg.train.eval_freq
        # self.num_timesteps is only set in on_step; a resumed model already has steps
        self._next = (self.model.num_timesteps // freq + 1) * freq if freq else -1

    def _on_step(self) -> bool:
        if self._next > 0 and self.num_timesteps >= self._next:
            self._next += self.cfg.train.eval_freq
            self.evaluate()
        return True

    def _normalizer(self) -> ObsNormalizer | None:
        venv = self.model.get_env()
        return ObsNormalizer.from_vecnormalize(venv) if isinstance(venv, VecNormalize) else None

    def evaluate(self) -> dict[str, Any]:
        t_eval = time.time()
        ctrl = PolicyController(self.model, self.cfg, self.kind, self._normalizer())
        t = self.cfg.train
        if t.eval_draws:
            res = evaluate_policy_draws(ctrl, t.eval_draws, t.eval_draw_seed)
        else:
            res = evaluate_policy_rmse(ctrl, t.eval_scenario, t.eval_seeds)
        elapsed = self.elapsed_offset_s + (t_eval - self.start_time)
        point = {"timesteps": int(self.num_timesteps), "wall_s": round(elapsed, 1),
                 **{f"rmse_{a}_m": round(res["rmse_m"][a], 4) for a in "xyz"},
                 "rmse_max_axis_m": round(res["rmse_max_axis_m"], 4),
                 "rmse_3d_m": round(res["rmse_3d_m"], 4),
                 "terminated": any(t is not None for t in res["terminated"])}
        if "success_rate" in res:
            point["success_rate"] = round(res["success_rate"], 4)
        ep = [e["r"] for e in self.model.ep_info_buffer] if self.model.ep_info_buffer else []
        point["ep_rew_mean"] = round(float(np.mean(ep)), 2) if ep else None
        if self.counter is not None:
            c, o = self.counter.counts, self.counter.outcomes
            point["hard_limit_steps"] = c["any"]
            point["hard_limit_counts"] = {k: c[k] for k in (*HARD_LIMIT_KINDS, "steps")}
            point["true_state_counts"] = {k: c[f"true_{k}"] for k in (*TRUE_STATE_KINDS, "any")}
            point["episodes"] = o["episodes"]
            point["terminations"] = dict(o["terminations"])
            point["cost_sum"] = round(o["cost_sum"], 6)
        self.curve.append(point)
        for a in "xyz":
            self.logger.record(f"eval/rmse_{a}_m", res["rmse_m"][a])
        self.logger.record("eval/rmse_max_axis_m", res["rmse_max_axis_m"])
        self.logger.record("eval/wall_s", elapsed)
        # on a scenario, a flight that terminated is never kept
        keep = "success_rate" in point or not point["terminated"]
        if keep and checkpoint_score(point) > self.best_score:
            self.best_score = checkpoint_score(point)
            self.best = res["rmse_max_axis_m"]
            save_artefacts(self.model, self.cfg, self.out_dir / "best_model.zip",
                           summary={"eval": point})
        (self.out_dir / "curve.json").write_text(json.dumps(self.curve, indent=1))
        print(f"[eval] {point}", flush=True)
        self.start_time += time.time() - t_eval  # evaluation time is not training time
        return point


def save_artefacts(model: Any, cfg: TrainingConfig, path: Path,
                   summary: dict[str, Any] | None = None) -> dict[str, Path]:
    """Save ``model`` and its companions (config, obs normalisation, VecNormalize, summary)."""
    files = artefact_paths(path)
    files["model"].parent.mkdir(parents=True, exist_ok=True)
    model.save(files["model"])
    save_config(cfg, files["config"])
    venv = model.get_env()
    if isinstance(venv, VecNormalize):
        norm = ObsNormalizer.from_vecnormalize(venv)
        if norm is not None:
            norm.save(files["obs_norm"])
        venv.save(str(files["vecnormalize"]))
    if summary is not None:
        files["summary"].write_text(json.dumps(summary, indent=1))
    return files


def build_model(cfg: TrainingConfig, venv: Any, tb_dir: Path | None,
                resume: Path | None = None) -> Any:
    """A new PPO for ``cfg`` (or the one saved at ``resume``) on ``venv``."""
    torch.set_num_threads(1)  # 2 cores: the envs need the other one; 64x64 nets gain nothing
    if resume is not None:
        return PPO.load(resume, env=venv, device=cfg.train.device,
                        tensorboard_log=str(tb_dir) if tb_dir else None)
    p = cfg.ppo
    act = {"tanh": torch.nn.Tanh, "relu": torch.nn.ReLU}[p.activation]
    policy_kwargs = {"net_arch": {"pi": list(p.net_arch), "vf": list(p.net_arch)},
                     "activation_fn": act, "log_std_init": p.log_std_init}
    # SB3 calls a schedule with the remaining progress, 1 -> 0 over total_timesteps.
    lr = p.learning_rate if p.lr_schedule == "constant" else get_linear_fn(p.learning_rate,
                                                                            0.0, 1.0)
    policy: Any = "MlpPolicy"
    if p.privileged_critic:
        wrapper = find_attr(venv, "actor_obs_dim")
        if wrapper is None:
            raise ValueError("ppo.privileged_critic needs the vec env wrapped in "
                             "agents.asymmetric.PrivilegedCritic")
        policy = AsymmetricPolicy
        policy_kwargs.update(actor_obs_dim=wrapper.actor_obs_dim, mirror=p.mirror_equivariant)
    elif p.mirror_equivariant:
        policy = MirrorEquivariantPolicy
    model = PPO(policy, venv, learning_rate=lr, n_steps=p.n_steps,
               batch_size=p.batch_size, n_epochs=p.n_epochs, gamma=p.gamma,
               gae_lambda=p.gae_lambda, clip_range=p.clip_range, ent_coef=p.ent_coef,
               vf_coef=p.vf_coef, max_grad_norm=p.max_grad_norm, target_kl=p.target_kl,
               use_sde=p.use_sde, sde_sample_freq=p.sde_sample_freq,
               policy_kwargs=policy_kwargs, tensorboard_log=str(tb_dir) if tb_dir else None,
               seed=cfg.train.seed, device=cfg.train.device, verbose=0)
    if p.init_from is not None:
        warm_start(model, venv, p.init_from, drop_inputs=p.init_drop_inputs,
                   action_scale=source_action_scale(p.init_from) / action_scale_n(cfg))
    if p.zero_init_action:
        with torch.no_grad():
            model.policy.action_net.weight.zero_()
            model.policy.action_net.bias.zero_()
    return model


def action_scale_n(cfg: TrainingConfig) -> float:
    """N per unit action of ``cfg``'s env (``thrust_scale_n``; ``residual_scale_n`` in
    residual mode)."""
    action = cfg.env.task_config().action
    return float(action.residual_scale_n if action.action_mode == "residual"
                 else action.thrust_scale_n)


def source_action_scale(source: str | Path) -> float:
    """N per unit action of the policy saved at ``source``: its training config (beside a
    saved model, the recipe of a shipped one, or a checkpoint's run's ``config.yaml``).

    Raises:
        FileNotFoundError: no training config for ``source``.
    """
    model = artefact_paths(resolve_policy_path(source))["model"]
    candidates = [config_path(model), model.parent / "config.yaml",
                  model.parent.parent / "config.yaml"]
    for path in candidates:
        if path.is_file():
            return action_scale_n(load_config(path))
    raise FileNotFoundError(f"ppo.init_from: no training config for {model} (looked for "
                            f"{', '.join(str(c) for c in candidates)}); its action scale "
                            "is needed")


def wrap_normalize(cfg: TrainingConfig, venv: Any, resume: Path | None) -> Any:
    t = cfg.train
    if not (t.normalize_obs or t.normalize_reward):
        return venv
    if resume is not None:
        pkl = vecnormalize_for(resume)
        if pkl is None:
            raise FileNotFoundError(f"resuming from {resume}: its VecNormalize statistics "
                                    "(*_vecnormalize*.pkl beside it) are missing")
        venv = VecNormalize.load(str(pkl), venv)
        venv.training = True
        return venv
    return VecNormalize(venv, norm_obs=t.normalize_obs, norm_reward=t.normalize_reward,
                        clip_obs=t.clip_obs, gamma=cfg.ppo.gamma)


def run_training(cfg: TrainingConfig, out_dir: str | Path, venv: Any, kind: str,
                 agents_per_env: int = 1, resume: str | Path | None = None,
                 progress_bar: bool = True, tb: bool = True,
                 extra_callbacks: list[BaseCallback] | None = None,
                 wall_offset_s: float = 0.0) -> dict[str, Any]:
    """The loop shared by PPO and MARL: callbacks, learn, save, summary.

    ``extra_callbacks`` run after the counters; ``wall_offset_s`` is training time spent
    before this run (e.g. a behaviour-cloning warm start), added to the curve's wall times.
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    resume = Path(resume) if resume is not None else None
    if resume is not None and not resume.is_file():
        raise FileNotFoundError(f"checkpoint to resume from not found: {resume}")
    prev: dict[str, Any] = {}
    prev_file = artefact_paths(out_dir / "model.zip")["summary"]
    if resume is not None and prev_file.is_file():
        prev = json.loads(prev_file.read_text())
    curve = prev.get("curve")
    if resume is not None and curve is None and (out_dir / "curve.json").is_file():
        curve = json.loads((out_dir / "curve.json").read_text())
    venv = wrap_normalize(cfg, venv, resume)
    tb_dir = out_dir / "tb" if tb else None
    model = build_model(cfg, venv, tb_dir, resume)
    save_config(cfg, out_dir / "config.yaml")
    carried = prev.get("hard_limit_counts")
    wall0 = prev.get("train_wall_s", 0.0) + wall_offset_s
    if resume is not None and not prev and curve:  # interrupted run: only curve.json is left
        wall0 = curve[-1]["wall_s"]
        carried = {"any": curve[-1].get("hard_limit_steps", 0)}
    counter = HardLimitCounter(agents_per_env, carried, prev.get("training_outcomes"))
    start = time.time()
    evaluator = ClosedLoopEval(cfg, out_dir, kind, start, curve, wall0, counter)
    cbs = [counter, evaluator, *(extra_callbacks or [])]
    if cfg.ppo.critic_warmup_steps and resume is None:
        cbs.append(CriticWarmup(cfg.ppo.critic_warmup_steps))
    if cfg.train.checkpoint_freq:
        per_call = max(cfg.train.checkpoint_freq // venv.num_envs, 1)
        cbs.append(CheckpointCallback(per_call, str(out_dir / "checkpoints"), "model",
                                      save_vecnormalize=True))
    remaining = cfg.train.total_timesteps - (model.num_timesteps if resume else 0)
    if remaining > 0:
        model.learn(remaining, callback=CallbackList(cbs), progress_bar=progress_bar,
                    reset_num_timesteps=resume is None, tb_log_name=kind.upper())
    train_wall = evaluator.elapsed_offset_s + (time.time() - evaluator.start_time)
    final = None
    if cfg.train.eval_freq:
        last = evaluator.curve[-1] if evaluator.curve else None
        same = last is not None and last["timesteps"] == model.num_timesteps
        final = last if same else evaluator.evaluate()
    summary = {"algo": kind, "timesteps": int(model.num_timesteps),
               "train_wall_s": round(train_wall, 1), "final_eval": final,
               "best_rmse_max_axis_m": evaluator.best,
               "hard_limit_counts": counter.counts,
               "training_outcomes": counter.outcomes, "curve": evaluator.curve}
    save_artefacts(model, cfg, out_dir / "model.zip", summary)
    venv.close()
    return summary
