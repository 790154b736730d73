"""Pieces shared by the trainers: env factories, the hard-limit monitor, artefact paths.

Hard limits (counted during training, design §6): for the command the simulator actually
receives (after the shield, if any), per step

- thrust magnitude |u_i| outside [thrust_min_n, thrust_max_n] (``params.limits``),
- commanded tilt angle(u_i, e3) above ``tilt_max_deg``,
- a model tension T_i(u) < 0 (``tension``: the cable would have to push) or > ``tension_max_n``
  (``tension_max``), the payload-layer model's tension for this command at the measured state.

"The measured state" is the state the shield projects for (the hook's ``state``), read the
way the shield reads it (``slung_env.safety.qp_kernels.sanitize_state``): q_i normalised and
the part of w_i along q_i dropped. The model's tension map (design §2) is defined for
w_i . q_i = 0 (design §1); sensor noise on w has a component along q_i that no cable state has,
and evaluating the map there adds m_j L_j (w_j . q_j)^2 to the other cable's tension scalar.
Counting on the raw noisy w flagged commands the shield had put exactly on its T_i >= 0 row
as "T_i < 0" by 1e-6 .. 1e-4 N (docs/safety.md, the hard-limit monitor).

These are the limits the applied command can be held to: the true state and the true
(randomised) parameters are unknown to the shield, so a violation there measures the
estimator and the model mismatch, not the command; the physical outcome of those is what
the simulator reports (slack events, termination reasons).

``HardLimitMonitor`` is a command hook installed *after* the shield's, so it sees the applied
command; it never changes it. Each step's info holds the per-kind flags ``hard_limit_<kind>``
(0-d bool arrays), ``hard_limit_any`` and the magnitudes ``hard_limit_<kind>_magnitude``
(``HARD_LIMIT_INFO_KEYS``; at reset all 0).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

import gymnasium
import numpy as np
from numba import njit

import slung_env  # noqa: F401  (registers the envs)
from slung_env import resources
from slung_env.distribution import check_training_seeds
from slung_env.envs.core import HookResult, SlungLoadCore
from slung_env.envs.info import flag
from slung_env.model.kernels import (
    band_violation,
    model_tensions,
    specific_cable_force,
    tension_scalars,
    thrust_and_tilt,
)
from slung_env.model.payload_dynamics import PayloadLayerModel
from slung_env.safety.qp_kernels import sanitize_state
from slung_env.sim.state import SystemState
from slung_env.vector.hooks import BatchHookResult, CommandBatch
from slung_env.wrappers import SafetyProjection

if TYPE_CHECKING:
    from agents.config import TrainingConfig

__all__ = ["HARD_LIMIT_KINDS", "HARD_LIMIT_INFO_KEYS", "HardLimitMonitor",
           "BatchHardLimitMonitor", "install_monitor", "artefact_paths", "config_path",
           "vecnormalize_for", "TOLERANCE", "SlimInfo", "slim_info", "make_env", "make_vec_env"]

HARD_LIMIT_KINDS = ("thrust", "tilt", "tension", "tension_max")
#: Numerical slack allowed before a step counts (N for thrust/tension, deg for tilt): the
#: QP solves to ~1e-8 relative accuracy.
TOLERANCE = {"thrust": 1e-6, "tilt": 1e-6, "tension": 1e-6, "tension_max": 1e-6}
#: The monitor's info entries: a flag per kind, ``hard_limit_any``, a magnitude per kind.
HARD_LIMIT_INFO_KEYS = (*(f"hard_limit_{k}" for k in HARD_LIMIT_KINDS), "hard_limit_any",
                        *(f"hard_limit_{k}_magnitude" for k in HARD_LIMIT_KINDS))


class HardLimitMonitor:
    """Command hook that flags hard-limit violations of the applied command (no change).

    Args:
        core: the env core (nominal ``params``: limits and the model tension map).
    """

    def __init__(self, core: SlungLoadCore) -> None:
        p = core.params
        lim = p.limits
        self.thrust_min_n = float(lim.thrust_min_n)
        self.thrust_max_n = float(lim.thrust_max_n)
        self.tilt_max_deg = float(lim.tilt_max_deg)
        model = PayloadLayerModel(p)
        self.tension_max_n = float(lim.tension_max_n)
        # m_1, m_2, m_L, L_1, L_2, g, thrust min/max, tilt max, tension max
        self._consts = np.array([*model.m_uav, model.m_payload, *model.length, model.g,
                                 self.thrust_min_n, self.thrust_max_n, self.tilt_max_deg,
                                 self.tension_max_n])
        self._out = np.zeros(len(HARD_LIMIT_KINDS))
        self._q = np.empty((2, 3))
        self._w = np.empty((2, 3))
        self.counts = dict.fromkeys(HARD_LIMIT_KINDS, 0)
        self.steps = 0

    def check(self, state: SystemState, thrust_w: np.ndarray) -> dict[str, float]:
        """Violation magnitudes (0 when satisfied) of the command ``thrust_w`` (2, 3) N at
        ``state`` (N for thrust and tension, deg for tilt), per ``HARD_LIMIT_KINDS``."""
        out = self._out
        _violations(np.ascontiguousarray(thrust_w, dtype=np.float64).reshape(2, 3),
                    np.ascontiguousarray(state.cable_dir, dtype=np.float64),
                    np.ascontiguousarray(state.cable_omega_w, dtype=np.float64),
                    self._consts, self._q, self._w, out)
        return {k: float(out[j]) for j, k in enumerate(HARD_LIMIT_KINDS)}

    def reset_info(self) -> dict[str, Any]:
        """The monitor's entries of the reset info (no command yet: all 0)."""
        info: dict[str, Any] = {f"hard_limit_{k}": flag(False) for k in HARD_LIMIT_KINDS}
        info["hard_limit_any"] = flag(False)
        info.update({f"hard_limit_{k}_magnitude": np.float64(0.0) for k in HARD_LIMIT_KINDS})
        return info

    def __call__(self, state: SystemState, thrust_w: np.ndarray) -> HookResult:
        v = self.check(state, thrust_w)
        flags = {k: bool(v[k] > TOLERANCE[k]) for k in HARD_LIMIT_KINDS}
        self.steps += 1
        for k, f in flags.items():
            self.counts[k] += int(f)
        info: dict[str, Any] = {f"hard_limit_{k}": flag(f) for k, f in flags.items()}
        info["hard_limit_any"] = flag(any(flags.values()))
        info.update({f"hard_limit_{k}_magnitude": np.float64(v[k]) for k in HARD_LIMIT_KINDS})
        return HookResult(thrust_w, info, None)


@njit(cache=True)
def _violations(u, q_raw, w_raw, c, q, w, out):  # pragma: no cover - numba
    """Thrust, tilt and model-tension violations (out (4,)) from the compiled model
    (``slung_env.model.kernels``), at the state as the shield reads it (q, w: scratch)."""
    m, length = c[0:2], c[3:5]
    v_thr = 0.0
    v_tilt = 0.0
    for i in range(2):
        mag, tilt = thrust_and_tilt(u[i])
        v_thr = max(v_thr, band_violation(mag, c[6], c[7]))
        v_tilt = max(v_tilt, band_violation(tilt, -math.inf, c[8]))
    out[0] = v_thr
    out[1] = v_tilt
    if sanitize_state(u.ravel(), q_raw, w_raw, q, w) != 0:  # non-finite or zero q: no model
        out[2] = math.inf
        out[3] = math.inf
        return
    mu = tension_scalars(q, w, u, m, length)
    tension = model_tensions(q, mu, specific_cable_force(q, mu, m, c[2]), m)
    out[2] = max(band_violation(tension[0], 0.0, math.inf),
                 band_violation(tension[1], 0.0, math.inf))
    out[3] = max(band_violation(tension[0], -math.inf, c[9]),
                 band_violation(tension[1], -math.inf, c[9]))


@njit(cache=True)
def _violations_all(u, q_raw, w_raw, run, c, q, w, out):  # pragma: no cover - numba
    """``_violations`` of every env k with ``run[k]``: u, q_raw, w_raw (N, 2, 3), c (N, 11)
    each env's constants, out (N, 4)."""
    for k in range(u.shape[0]):
        if run[k]:
            _violations(u[k], q_raw[k], w_raw[k], c[k], q, w, out[k])


class BatchHardLimitMonitor:
    """``HardLimitMonitor`` of every sub-env of a native vector env, as one batch hook
    (``slung_env.vector.hooks``): the same checks of each sub-env's applied command, one
    compiled call per step, the same info entries.

    Args:
        vec_env: a ``SlungLoadVectorEnv`` (``cores``: each sub-env's nominal model).
    """

    reward_term_names: tuple[str, ...] = ()

    def __init__(self, vec_env: Any) -> None:
        self.monitors = [HardLimitMonitor(core) for core in vec_env.cores]
        self._consts = np.ascontiguousarray(np.stack([m._consts for m in self.monitors]))
        self._tol = np.array([TOLERANCE[k] for k in HARD_LIMIT_KINDS])
        self._q, self._w = np.empty((2, 3)), np.empty((2, 3))
        n = len(self.monitors)
        self._out = np.zeros((n, len(HARD_LIMIT_KINDS)))
        #: per-kind counts of flagged steps and the number of checked steps, all sub-envs
        self.counts = dict.fromkeys(HARD_LIMIT_KINDS, 0)
        self.steps = 0

    def reset_info(self) -> dict[str, Any]:
        """A sub-env's entries of the reset info (all 0)."""
        return self.monitors[0].reset_info()

    def __call__(self, batch: CommandBatch) -> BatchHookResult:
        run = batch.stepping
        out = self._out
        out[:] = 0.0
        _violations_all(batch.thrust_w, np.ascontiguousarray(batch.cable_dir),
                        np.ascontiguousarray(batch.cable_omega_w), run, self._consts,
                        self._q, self._w, out)
        flags = (out > self._tol) & run[:, None]
        self.steps += int(run.sum())
        for j, k in enumerate(HARD_LIMIT_KINDS):
            self.counts[k] += int(flags[:, j].sum())
        info: dict[str, np.ndarray] = {f"hard_limit_{k}": flags[:, j].copy()
                                       for j, k in enumerate(HARD_LIMIT_KINDS)}
        info["hard_limit_any"] = flags.any(axis=1)
        info.update({f"hard_limit_{k}_magnitude": out[:, j].copy()
                     for j, k in enumerate(HARD_LIMIT_KINDS)})
        return BatchHookResult(batch.thrust_w, info)


def install_monitor(env: Any) -> HardLimitMonitor:
    """Install a ``HardLimitMonitor`` as the last command hook of a slung-env env (any API)."""
    core = getattr(getattr(env, "unwrapped", env), "core", None)
    if not isinstance(core, SlungLoadCore):
        raise TypeError(f"install_monitor needs a slung-env env; got {type(env).__name__}")
    mon = HardLimitMonitor(core)
    core.add_command_hook(mon)
    return mon


def artefact_paths(model_path: str | Path) -> dict[str, Path]:
    """Files saved beside a model ``X.zip``: ``X.yaml`` (config), ``X_obs_norm.npz``
    (observation normalisation), ``X_vecnormalize.pkl`` (full VecNormalize, for resuming),
    ``X_summary.json`` (training summary)."""
    p = Path(model_path)
    if p.suffix != ".zip":
        p = p.with_name(p.name + ".zip")
    stem = p.with_suffix("")
    return {"model": p, "config": stem.with_suffix(".yaml"),
            "obs_norm": stem.with_name(stem.name + "_obs_norm.npz"),
            "vecnormalize": stem.with_name(stem.name + "_vecnormalize.pkl"),
            "summary": stem.with_name(stem.name + "_summary.json")}


def config_path(model_path: str | Path) -> Path:
    """The training config of the model at ``model_path``.

    ``X.yaml`` beside ``X.zip`` (what training writes), or, for a policy shipped with the
    package (``agents/pretrained/X.zip``, which keeps no copy), its recipe
    ``configs/training/X.yaml``. Returns the path beside the model when neither exists, so
    the caller's error names the file a trained model needs.
    """
    beside = artefact_paths(model_path)["config"]
    if beside.is_file():
        return beside
    model = artefact_paths(model_path)["model"]
    try:
        shipped = model.resolve().parent == resources.pretrained_dir().resolve()
        return resources.config_file(f"training/{model.stem}.yaml") if shipped else beside
    except FileNotFoundError:  # no shipped policies here, or a shipped model with no recipe
        return beside


def vecnormalize_for(checkpoint: Path) -> Path | None:
    """The VecNormalize pickle of a checkpoint or a saved model (None if there is none)."""
    files = artefact_paths(checkpoint)
    if files["vecnormalize"].is_file():
        return files["vecnormalize"]
    name = checkpoint.name
    if name.endswith("_steps.zip"):  # CheckpointCallback: model_<n>_steps.zip
        prefix, steps = name[: -len("_steps.zip")].rsplit("_", 1)
        cand = checkpoint.with_name(f"{prefix}_vecnormalize_{steps}_steps.pkl")
        if cand.is_file():
            return cand
    return None


#: Info entries the trainers read; the rest (arrays of the shield, reward terms) is dropped
#: in the training envs, because SB3 deep-copies (DummyVecEnv) or pickles (SubprocVecEnv)
#: every info dict: ~100 us a step for the full one.
KEPT_INFO = (*HARD_LIMIT_INFO_KEYS, "termination_code", "position_error_m", "cost",
             "expert_action", "safety_fallback", "safety_correction_norm_n", "tension_n",
             "uav_tilt_deg")


def slim_info(info: dict[str, Any]) -> dict[str, Any]:
    """The training-relevant part of a step's info (see ``KEPT_INFO``)."""
    return {k: info[k] for k in KEPT_INFO if k in info}


class SlimInfo(gymnasium.Wrapper):
    """Keep only ``slim_info(info)`` (training envs)."""

    def step(self, action: Any) -> tuple[Any, float, bool, bool, dict[str, Any]]:
        obs, r, term, trunc, info = self.env.step(action)
        return obs, r, term, trunc, slim_info(info)


# --------------------------------------------------------------------------- single-agent envs
def make_env(cfg: TrainingConfig, seed: int) -> Callable[[], Any]:
    """A thunk building one (shielded, monitored) ``cfg.env.env_id`` env for ``cfg``.

    Raises:
        ValueError: ``seed`` in the evaluation range (``slung_env.distribution``).
    """
    check_training_seeds(seed, 1, "env seed")

    def thunk() -> Any:
        env = gymnasium.make(cfg.env.env_id, **cfg.env.env_kwargs())
        if cfg.env.shield:
            env = SafetyProjection(env, cfg.env.projection_config(),
                                   penalty_per_n=cfg.env.shield_penalty_per_n)
        install_monitor(env)
        env = SlimInfo(env)
        env.reset(seed=seed)
        env.action_space.seed(seed)
        return env
    return thunk


def make_vec_env(cfg: TrainingConfig, seed: int | None = None) -> Any:
    """``n_envs`` envs in a Subproc/DummyVecEnv or the native vector env (``vec_env:
    native``: the same shielded, monitored envs, slimmed info), env k seeded ``seed + k``,
    with a Monitor.

    Raises:
        ValueError: ``vec_env: native`` with an env that has no native vector env, or
            seeds reaching into the evaluation range (``slung_env.distribution``).
    """
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecMonitor
    seed = cfg.train.seed if seed is None else seed
    check_training_seeds(seed, cfg.train.n_envs, "train.seed")
    if cfg.train.vec_env == "native":
        from slung_env.vector.sb3 import make_sb3_vec_env
        return VecMonitor(make_sb3_vec_env(
            cfg.env.env_kwargs(), cfg.train.n_envs, seed, env_id=cfg.env.env_id,
            shield=cfg.env.shield, shield_config=cfg.env.projection_config(),
            shield_penalty_per_n=cfg.env.shield_penalty_per_n,
            batch_hook_factories=(BatchHardLimitMonitor,), info_keys=KEPT_INFO,
            info_filter=slim_info))
    fns = [make_env(cfg, seed + k) for k in range(cfg.train.n_envs)]
    if cfg.train.vec_env == "subproc" and cfg.train.n_envs > 1:
        venv = SubprocVecEnv(fns, start_method="fork")
    else:
        venv = DummyVecEnv(fns)
    venv.seed(seed)
    return VecMonitor(venv)
