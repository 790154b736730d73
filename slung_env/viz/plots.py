"""Figures in the style of the paper's Figs. 4-9, from one or more ``RunLog``s.

Each function takes a list of logs of the same scenario (one per controller) and
writes one PNG. matplotlib runs headless (Agg).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from slung_env.metrics import DEADLINE_S, angle_deg  # noqa: E402

__all__ = ["plot_all", "plot_trajectory_3d", "plot_position_errors", "plot_swing",
           "plot_thrust", "plot_timing"]

_AXES = ("x", "y", "z")
ERROR_BAND_M = 0.1


def _save(fig, path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_trajectory_3d(logs: Sequence, path: Path) -> Path:
    """3D payload trajectory of each controller against the reference."""
    fig = plt.figure(figsize=(6.5, 5.5))
    ax = fig.add_subplot(projection="3d")
    ref = logs[0].payload_ref
    ax.plot(ref[:, 0], ref[:, 1], ref[:, 2], "k--", lw=1.2, label="reference")
    for log in logs:
        p = log.payload_pos
        ax.plot(p[:, 0], p[:, 1], p[:, 2], lw=1.0, label=log.controller)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.set_title(f"payload trajectory: {logs[0].scenario}")
    ax.legend(loc="upper left", fontsize=8)
    return _save(fig, path)


def plot_position_errors(logs: Sequence, path: Path) -> Path:
    """Per-axis payload position and tracking error with the +-0.1 m band."""
    fig, axes = plt.subplots(3, 2, figsize=(11, 7.5), sharex=True)
    ref = logs[0].payload_ref
    t_ref = logs[0].time_s
    for a, name in enumerate(_AXES):
        axes[a, 0].plot(t_ref, ref[:, a], "k--", lw=1.0, label="reference")
        for log in logs:
            axes[a, 0].plot(log.time_s, log.payload_pos[:, a], lw=0.9, label=log.controller)
            axes[a, 1].plot(log.time_s, log.payload_pos[:, a] - log.payload_ref[:, a], lw=0.9,
                            label=log.controller)
        for sign in (-1, 1):
            axes[a, 1].axhline(sign * ERROR_BAND_M, color="r", ls=":", lw=0.8)
        axes[a, 0].set_ylabel(f"{name} (m)")
        axes[a, 1].set_ylabel(f"e_{name} (m)")
    axes[0, 0].legend(fontsize=7)
    axes[0, 1].legend(fontsize=7)
    axes[2, 0].set_xlabel("t (s)")
    axes[2, 1].set_xlabel("t (s)")
    fig.suptitle(f"payload position and error: {logs[0].scenario}")
    return _save(fig, path)


def plot_swing(logs: Sequence, path: Path) -> Path:
    """Cable swing from the hover formation (paper's definition) for both cables."""
    fig, axes = plt.subplots(2, 1, figsize=(9, 5.5), sharex=True)
    hover = logs[0].params.hover_cable_dirs
    for log in logs:
        swing = angle_deg(log.cable_dir, hover[None])
        for i in range(2):
            axes[i].plot(log.time_s, swing[:, i], lw=0.9, label=log.controller)
    for i in range(2):
        axes[i].set_ylabel(f"cable {i + 1} swing (deg)")
    axes[0].legend(fontsize=8)
    axes[1].set_xlabel("t (s)")
    fig.suptitle(f"cable swing from the hover formation: {logs[0].scenario}")
    return _save(fig, path)


def plot_thrust(logs: Sequence, path: Path) -> Path:
    """Thrust-vector components of both UAVs."""
    fig, axes = plt.subplots(3, 2, figsize=(11, 7), sharex=True)
    for log in logs:
        for i in range(2):
            for a, name in enumerate(_AXES):
                axes[a, i].plot(log.time_s, log.thrust_cmd[:, i, a], lw=0.8, label=log.controller)
                axes[a, i].set_ylabel(f"u{i + 1},{name} (N)")
    axes[0, 0].legend(fontsize=7)
    axes[2, 0].set_xlabel("t (s)")
    axes[2, 1].set_xlabel("t (s)")
    fig.suptitle(f"commanded thrust vectors: {logs[0].scenario}")
    return _save(fig, path)


def plot_timing(logs: Sequence, path: Path) -> Path:
    """Per-cycle controller wall time with mean, p99 and the 5 ms deadline."""
    fig, ax = plt.subplots(figsize=(9, 4.5))
    for log in logs:
        us = log.controller_time_s * 1e6
        line = ax.plot(np.arange(len(us)), us, ".", ms=1.5, alpha=0.5, label=log.controller)[0]
        ax.axhline(us.mean(), color=line.get_color(), lw=1.0, ls="-")
        ax.axhline(np.percentile(us, 99), color=line.get_color(), lw=1.0, ls="--")
    ax.axhline(DEADLINE_S * 1e6, color="r", lw=1.2, label="5 ms deadline")
    ax.set_yscale("log")
    ax.set_xlabel("cycle")
    ax.set_ylabel("controller time (us)")
    ax.set_title("per-cycle controller time (solid: mean, dashed: p99)")
    ax.legend(fontsize=8, markerscale=6)
    return _save(fig, path)


def plot_all(logs: Sequence, directory: str | Path, prefix: str = "") -> list[Path]:
    """All five figures for one scenario; returns the written paths."""
    d = Path(directory)
    stem = prefix or logs[0].scenario
    return [
        plot_trajectory_3d(logs, d / f"{stem}_trajectory3d.png"),
        plot_position_errors(logs, d / f"{stem}_position_error.png"),
        plot_swing(logs, d / f"{stem}_swing.png"),
        plot_thrust(logs, d / f"{stem}_thrust.png"),
        plot_timing(logs, d / f"{stem}_timing.png"),
    ]
