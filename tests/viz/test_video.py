"""Run videos (slung_env.viz.video): replayed states match the log; an MP4 is written."""

import os
import subprocess
import sys

import mujoco
import numpy as np
import pytest

from slung_env.control.registry import make_controller
from slung_env.model.mjcf import build_model
from slung_env.model.params import SystemParams
from slung_env.runner import run_closed_loop
from slung_env.scenarios.scenario import load_scenario
from slung_env.sim.simulator import Simulator
from slung_env.viz.video import frame_indices, write_video


def _short_run(scenario="cable-mismatch", seconds=0.5):
    params = SystemParams()
    spec = load_scenario(scenario)
    sim = Simulator(spec.sim_params(params), spec.disturbances)
    return run_closed_loop(make_controller("dea", params), spec.make_reference(), sim, params,
                           scenario=spec.name, duration_s=seconds,
                           initial_offset_m=spec.initial_offset_m)


def test_frame_indices_sample_simulated_time():
    idx = frame_indices(4000, 0.005, 30.0)
    assert len(idx) == 600 and idx[0] == 0 and idx[-1] < 4000
    assert np.all(np.diff(idx) > 0)
    np.testing.assert_allclose(np.diff(idx) * 0.005, 1 / 30, atol=0.005)
    with pytest.raises(ValueError, match="fps"):
        frame_indices(10, 0.005, 0.0)


def test_logged_qpos_replays_the_logged_state():
    # Under a cable-length mismatch the replay model must be the simulator's, not the
    # controller's: the cables are 1.05 m and 0.95 m long there.
    log = _short_run()
    assert log.sim_params.cables.length_m != log.params.cables.length_m
    model = build_model(log.sim_params)
    data = mujoco.MjData(model)
    payload = model.body("payload").id
    uavs = [model.body(f"uav{i}").id for i in range(2)]
    for k in (0, log.cycles // 2, log.cycles - 1):
        data.qpos[:] = log.qpos[k]
        mujoco.mj_forward(model, data)
        np.testing.assert_allclose(data.xpos[payload], log.payload_pos[k], atol=1e-9)
        np.testing.assert_allclose(data.xpos[uavs], log.uav_pos[k], atol=1e-9)


def test_bad_video_requests_are_named(tmp_path):
    log = _short_run("hover", 0.05)
    with pytest.raises(ValueError, match="camera 'top'"):
        write_video(log, tmp_path / "a.mp4", camera="top")
    with pytest.raises(ValueError, match="fps"):
        write_video(log, tmp_path / "a.mp4", fps=-1)
    log.sim_params = None
    with pytest.raises(ValueError, match="replayable"):
        write_video(log, tmp_path / "a.mp4")


_VIDEO_SCRIPT = """
import sys
import numpy as np
sys.path.insert(0, {tests!r})
from test_video import _short_run
from slung_env.viz.video import frame_indices, write_video
try:
    log = _short_run()
    path = write_video(log, {out!r}, fps=30)
except Exception as e:  # no usable offscreen GL on this machine
    if "gl" in repr(e).lower() or "egl" in repr(e).lower():
        print("NO_GL", repr(e)); sys.exit(0)
    raise
import imageio.v2 as imageio
frames = [f for f in imageio.get_reader(path)]
print("FRAMES", len(frames), len(frame_indices(log.cycles, log.dt_s, 30)))
print("SHAPE", frames[0].shape, float(np.std(frames[-1])))
"""


def test_video_is_written_headless(tmp_path):
    env = dict(os.environ, MUJOCO_GL="egl", PYOPENGL_PLATFORM="egl")
    env.pop("DISPLAY", None)
    out = str(tmp_path / "run.mp4")
    script = _VIDEO_SCRIPT.format(tests=os.path.dirname(__file__), out=out)
    r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                       env=env, timeout=300)
    assert r.returncode == 0, r.stderr
    if "NO_GL" in r.stdout:
        pytest.skip(f"no offscreen GL available: {r.stdout.strip()}")
    n_read, n_expected = map(int, r.stdout.split("FRAMES")[1].split()[:2])
    assert n_read == n_expected == 15
    assert "SHAPE (480, 640, 3)" in r.stdout
    assert float(r.stdout.split()[-1]) > 1.0  # not a blank frame
