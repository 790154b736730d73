"""The one implementation of every reported metric (design §10).

Scripts, envs and tests call these functions on a ``RunLog`` (or on plain arrays),
so every number in a table comes from the same code.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from slung_env.model.params import SystemParams

__all__ = ["angle_deg", "tilt_deg", "tracking_errors", "summarize", "DEADLINE_S"]

DEADLINE_S = 5e-3  # the paper's 5 ms control deadline (200 Hz)
_AXES = ("x", "y", "z")


def angle_deg(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Angle between unit vectors along the last axis (deg)."""
    dot = np.clip(np.sum(a * b, axis=-1), -1.0, 1.0)
    return np.degrees(np.arccos(dot))


def tilt_deg(u: np.ndarray) -> np.ndarray:
    """Angle between thrust vectors (..., 3) and e3 (deg)."""
    n = np.linalg.norm(u, axis=-1)
    return np.degrees(np.arccos(np.clip(u[..., 2] / np.maximum(n, 1e-12), -1.0, 1.0)))


def tracking_errors(payload_pos: np.ndarray, payload_ref: np.ndarray) -> dict[str, Any]:
    """Per-axis RMSE and max |e| of the payload position (m)."""
    e = np.asarray(payload_pos) - np.asarray(payload_ref)
    rmse = np.sqrt(np.mean(e**2, axis=0))
    mx = np.max(np.abs(e), axis=0)
    return {"rmse_m": dict(zip(_AXES, map(float, rmse), strict=True)),
            "max_abs_error_m": dict(zip(_AXES, map(float, mx), strict=True))}


def _stats(x: np.ndarray) -> dict[str, float]:
    return {"mean": float(np.mean(x)), "median": float(np.median(x)),
            "p99": float(np.percentile(x, 99)), "max": float(np.max(x))}


def _slack_events(slack: np.ndarray) -> int:
    """Number of taut -> slack transitions over both cables."""
    s = np.asarray(slack, dtype=bool)
    return int(np.sum(s[1:] & ~s[:-1]) + np.sum(s[0]))


def summarize(log: Any, params: SystemParams | None = None) -> dict[str, Any]:
    """All design §10 metrics of a run, in the JSON layout of design §12.

    Args:
        log: a ``RunLog`` (``slung_env.runner``).
        params: limits to judge against (default: the log's).

    Returns:
        Nested dict of plain floats/ints (JSON-serialisable).
    """
    p = params or log.params
    lim = p.limits
    w = log.time_s >= log.metrics_start_s - 1e-9
    if not np.any(w):
        raise ValueError(f"run of {log.cycles} cycles ends before metrics_start_s="
                         f"{log.metrics_start_s}")
    dt = log.dt_s
    out: dict[str, Any] = {
        "controller": log.controller,
        "scenario": log.scenario,
        "cycles": int(log.cycles),
        "metric_cycles": int(np.sum(w)),
        "terminated": log.terminated,
    }
    out.update(tracking_errors(log.payload_pos[w], log.payload_ref[w]))

    ten = log.tension_n[w]
    out["tension_n"] = {"min": float(ten.min()), "max": float(ten.max())}
    outside = (ten < lim.tension_min_n) | (ten > lim.tension_max_n)
    out["tension_outside_time_s"] = float(np.any(outside, axis=1).sum() * dt)
    out["slack_events"] = _slack_events(log.slack[w])

    hover = p.hover_cable_dirs
    swing_hover = angle_deg(log.cable_dir[w], hover[None])
    swing_ref = angle_deg(log.cable_dir[w], log.cable_ref[w])
    out["swing_deg"] = {"max": float(swing_hover.max()),
                        "rms": float(math.sqrt(np.mean(swing_hover**2)))}
    out["swing_from_reference_deg"] = {"max": float(swing_ref.max()),
                                       "rms": float(math.sqrt(np.mean(swing_ref**2)))}
    vertical = angle_deg(log.cable_dir[w], np.array([0.0, 0.0, 1.0]))
    out["cable_angle_deg"] = {"min": float(vertical.min()), "max": float(vertical.max())}

    u = log.thrust_cmd[w]
    mag = np.linalg.norm(u, axis=-1)
    tilt = tilt_deg(u)
    out["thrust_n"] = {"max": float(mag.max()), "min": float(mag.min())}
    out["tilt_deg"] = {"max": float(tilt.max())}
    saturated = ((mag >= lim.thrust_max_n - 1e-6) | (mag <= lim.thrust_min_n + 1e-6)
                 | (tilt >= lim.tilt_max_deg - 1e-6))
    out["saturation_fraction"] = float(np.any(saturated, axis=1).mean())
    du = np.linalg.norm(np.diff(u.reshape(len(u), 6), axis=0), axis=1)
    out["thrust_total_variation_n"] = float(du.sum())

    ct = log.controller_time_s
    out["timing_us"] = {k: v * 1e6 for k, v in _stats(ct).items()}
    out["deadline_misses"] = int(np.sum(ct > DEADLINE_S))
    out["deadline_miss_fraction"] = float(np.mean(ct > DEADLINE_S))

    has_qp = bool(np.any(log.qp_iterations >= 0))
    if has_qp:
        qt = log.qp_time_s[log.qp_iterations >= 0]
        it = log.qp_iterations[log.qp_iterations >= 0]
        out["qp"] = {
            "mean_us": float(qt.mean() * 1e6),
            "median_us": float(np.median(qt) * 1e6),
            "p99_us": float(np.percentile(qt, 99) * 1e6),
            "mean_iterations": float(it.mean()),
            "max_iterations": int(it.max()),
            "fallbacks": int(log.qp_fallback.sum()),
            "activation_rate": float(log.qp_active.mean()),
            "slack_use_rate": float(np.mean(np.nan_to_num(log.qp_slack_n) > 1e-6)),
            "max_slack_n": float(np.nanmax(log.qp_slack_n)),
            "mean_correction_n": float(np.nanmean(log.qp_correction_n)),
        }
    else:
        out["qp"] = {"mean_us": None, "median_us": None, "p99_us": None,
                     "mean_iterations": None, "max_iterations": None, "fallbacks": None,
                     "activation_rate": None, "slack_use_rate": None, "max_slack_n": None,
                     "mean_correction_n": None}
    out["controller_fallback_cycles"] = int(np.sum(~log.ok))
    return out
