"""Rendering shared by the Gymnasium and PettingZoo envs.

- ``"rgb_array"``: ``mujoco.Renderer`` offscreen; headless machines need an offscreen GL
  backend chosen *before* mujoco is imported, e.g. ``MUJOCO_GL=egl``.
- ``"human"``: ``mujoco.viewer.launch_passive`` when a display exists (``DISPLAY`` /
  ``WAYLAND_DISPLAY`` on Linux, always on macOS / Windows); without one a warning is issued
  once and ``render()`` does nothing, so code written for a desktop still runs in CI.
"""

from __future__ import annotations

import os
import sys
import warnings

import mujoco
import numpy as np

__all__ = ["RENDER_MODES", "MujocoRendering", "has_display", "check_render_target"]

RENDER_MODES = ("human", "rgb_array")


def has_display() -> bool:
    """True if a window can be opened (a heuristic, as in glfw)."""
    if sys.platform in ("darwin", "win32"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def check_render_target(model: mujoco.MjModel, camera: str, width: int, height: int,
                        prefix: str = "render_") -> None:
    """Raise ``ValueError`` naming the field unless ``camera`` exists in ``model`` and a
    ``width`` x ``height`` image (pixels) fits its offscreen buffer."""
    for name, v in ((prefix + "width", width), (prefix + "height", height)):
        if not (isinstance(v, int) and v > 0):
            raise ValueError(f"{name} must be a positive integer; got {v!r}")
    if width > model.vis.global_.offwidth or height > model.vis.global_.offheight:
        raise ValueError(f"image size {width}x{height} exceeds the model's offscreen "
                         f"buffer {model.vis.global_.offwidth}x{model.vis.global_.offheight}")
    try:
        model.camera(camera)
    except KeyError:
        raise ValueError(f"unknown camera {camera!r}; the model has "
                         f"{[model.camera(i).name for i in range(model.ncam)]}") from None


class MujocoRendering:
    """Lazily created renderer / viewer of one simulator.

    Args:
        model, data: the simulator's MuJoCo model and data.
        render_mode: None, ``"human"`` or ``"rgb_array"``.
        width, height: image size of ``"rgb_array"`` (pixels; at most the model's
            offscreen buffer, 640 x 480 by default).
        camera: camera name (``"track"`` follows the payload, ``"side"`` is fixed).
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, render_mode: str | None,
                 width: int = 640, height: int = 480, camera: str = "track") -> None:
        if render_mode is not None and render_mode not in RENDER_MODES:
            raise ValueError(f"render_mode must be None or one of {RENDER_MODES}; "
                             f"got {render_mode!r}")
        check_render_target(model, camera, width, height)
        self.model = model
        self.data = data
        self.render_mode = render_mode
        self.width = width
        self.height = height
        self.camera = camera
        self._renderer: mujoco.Renderer | None = None
        self._viewer = None
        self._warned = False

    def render(self) -> np.ndarray | None:
        """An (height, width, 3) uint8 image in ``"rgb_array"`` mode, else None."""
        if self.render_mode == "rgb_array":
            if self._renderer is None:
                self._renderer = mujoco.Renderer(self.model, self.height, self.width)
            self._renderer.update_scene(self.data, camera=self.camera)
            return self._renderer.render()
        if self.render_mode == "human":
            if self._viewer is None:
                if not has_display():
                    if not self._warned:
                        warnings.warn("render_mode='human' needs a display (DISPLAY is not "
                                      "set); render() does nothing. Use 'rgb_array' with "
                                      "MUJOCO_GL=egl for headless rendering.", stacklevel=3)
                        self._warned = True
                    return None
                from mujoco import viewer

                self._viewer = viewer.launch_passive(self.model, self.data)
            if self._viewer.is_running():
                self._viewer.sync()
        return None

    def close(self) -> None:
        """Release the GL context / window (safe to call twice)."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
        if self._viewer is not None:
            self._viewer.close()
            self._viewer = None
