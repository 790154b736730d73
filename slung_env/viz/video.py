"""MP4 video of a closed-loop run, replayed from its ``RunLog`` (no re-simulation).

    from slung_env.viz.video import write_video
    write_video(log, "out/figure8_at-dea.mp4")          # MUJOCO_GL=egl when headless

Each frame sets the logged MuJoCo ``qpos`` of one cycle on a model built from the
parameters the simulator ran (``log.sim_params``: the true cable lengths and masses under a
mismatch) and renders it offscreen with ``mujoco.Renderer``; the tendons (cables) follow
from ``mj_forward``. Frames are written with imageio's ffmpeg plugin (the ``video`` extra).
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np

from slung_env.envs.rendering import check_render_target
from slung_env.model.mjcf import build_model

__all__ = ["write_video", "frame_indices"]


def frame_indices(cycles: int, dt_s: float, fps: float) -> np.ndarray:
    """Cycle indices sampled at ``fps`` frames per second of simulated time (first = 0)."""
    if not (fps > 0 and np.isfinite(fps)):
        raise ValueError(f"fps must be a finite number > 0; got {fps!r}")
    times = np.arange(0.0, cycles * dt_s, 1.0 / fps)
    return np.unique(np.minimum(np.round(times / dt_s).astype(int), cycles - 1))


def write_video(log, path: str | Path, fps: float = 30.0, width: int = 640, height: int = 480,
                camera: str = "track") -> Path:
    """Render ``log`` (a ``RunLog``) to an MP4 at ``path``; returns the path.

    Args:
        log: a run from ``run_closed_loop`` / ``evaluate`` (with ``qpos`` and ``sim_params``).
        fps: frames per second of simulated time (real-time playback).
        width, height: pixels, at most the model's offscreen buffer (640 x 480).
        camera: ``"track"`` (follows the payload) or ``"side"`` (fixed).
    """
    try:
        import imageio.v2 as imageio
    except ImportError as e:  # pragma: no cover - depends on the install
        raise ImportError("videos need imageio and imageio-ffmpeg: "
                          "pip install -e '.[video]'") from e
    if log.sim_params is None or log.qpos.shape[0] < log.cycles or log.cycles == 0:
        raise ValueError("log has no replayable states (needs qpos and sim_params from "
                         "run_closed_loop, at least one cycle)")
    frames = frame_indices(log.cycles, log.dt_s, fps)
    model = build_model(log.sim_params)
    if log.qpos.shape[1] != model.nq:
        raise ValueError(f"log.qpos has {log.qpos.shape[1]} coordinates; the model of "
                         f"log.sim_params has nq = {model.nq}")
    check_render_target(model, camera, width, height, prefix="")
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    data = mujoco.MjData(model)
    renderer = mujoco.Renderer(model, height, width)
    # macro_block_size=1: any frame size, no silent rescaling to multiples of 16.
    writer = imageio.get_writer(path, fps=fps, codec="libx264", quality=7,
                                macro_block_size=1, ffmpeg_log_level="error")
    try:
        for k in frames:
            data.qpos[:] = log.qpos[k]
            mujoco.mj_forward(model, data)
            renderer.update_scene(data, camera=camera)
            writer.append_data(renderer.render())
    finally:
        writer.close()
        renderer.close()
    return path
