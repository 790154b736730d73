"""Pieces shared by the trainers: env factories, the hard-limit monitor, artefact paths.

Hard limits (counted during training, SPEC 6): for the command the simulator actually
receives (after the shield, if any), per step

- thrust magnitude |u_i| outside [thrust_min_n, thrust_max_n] (``params.limits``),
- commanded tilt angle(u_i, e3) above ``tilt_max_deg``,
- a model tension T_i(u) < 0 (the payload-layer model's tension for this command at the
  measured state: the cable would have to push).

``HardLimitMonitor`` is a command hook installed *after* the shield's, so it sees the applied
command; it never changes it. Each step's ``info["hard_limit"]`` holds the per-kind flags.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from slung_env.envs.core import HookResult, SlungLoadCore
from slung_env.model.payload_dynamics import PayloadLayerModel
from slung_env.sim.state import SystemState

__all__ = ["HARD_LIMIT_KINDS", "HardLimitMonitor", "install_monitor", "artefact_paths",
           "TOLERANCE"]

HARD_LIMIT_KINDS = ("thrust", "tilt", "tension")
#: Numerical slack allowed before a step counts (N for thrust/tension, deg for tilt): the
#: QP solves to ~1e-8 relative accuracy.
TOLERANCE = {"thrust": 1e-6, "tilt": 1e-6, "tension": 1e-6}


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
        self.model = PayloadLayerModel(p)
        self.counts = dict.fromkeys(HARD_LIMIT_KINDS, 0)
        self.steps = 0

    def check(self, state: SystemState, thrust_w: np.ndarray) -> dict[str, float]:
        """Violation magnitudes (0 when satisfied) of the command ``thrust_w`` (2, 3) N."""
        u = np.asarray(thrust_w, dtype=float).reshape(2, 3)
        mag = np.linalg.norm(u, axis=1)
        v_thrust = float(np.maximum(mag - self.thrust_max_n, 0.0).max()
                         + np.maximum(self.thrust_min_n - mag, 0.0).max())
        tilt = np.degrees(np.arctan2(np.linalg.norm(u[:, :2], axis=1), u[:, 2]))
        v_tilt = float(np.maximum(tilt - self.tilt_max_deg, 0.0).max())
        q, w = state.cable_dir, state.cable_omega_w
        acc = self.model.payload_acceleration(q, w, u)
        tension = self.model.tensions(q, w, u, acc)
        v_tension = float(np.maximum(-tension, 0.0).max())
        return {"thrust": v_thrust, "tilt": v_tilt, "tension": v_tension}

    def __call__(self, state: SystemState, thrust_w: np.ndarray) -> HookResult:
        v = self.check(state, thrust_w)
        flags = {k: bool(v[k] > TOLERANCE[k]) for k in HARD_LIMIT_KINDS}
        self.steps += 1
        for k, f in flags.items():
            self.counts[k] += int(f)
        info = {"hard_limit": {**flags, "any": any(flags.values()),
                               **{f"{k}_magnitude": v[k] for k in HARD_LIMIT_KINDS}}}
        return HookResult(thrust_w, info, None)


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


def seconds(t: float) -> str:
    m, s = divmod(int(round(t)), 60)
    return f"{m}:{s:02d}" if m else f"{t:.1f} s" if math.isfinite(t) else "n/a"
