"""The task kernel's pieces: formation fallback and termination codes."""

from __future__ import annotations

import numpy as np
import pytest

from slung_env.envs.config import TerminationConfig
from slung_env.envs.core import SlungLoadCore
from slung_env.envs.observation import OBS_SIZE
from slung_env.envs.task import TASK_OUT, evaluate
from slung_env.envs.termination import (
    TERMINATION_NAMES,
    TerminationReason,
    termination_code,
    termination_constants,
)
from slung_env.model.params import SystemParams


def _evaluate_at(core, q, ref):
    s = core.state
    obs = np.zeros(OBS_SIZE, np.float32)
    out = np.zeros(TASK_OUT.size)
    code = evaluate(s.payload_pos_w, s.payload_vel_w, q, s.cable_omega_w, s.uav_rot_w,
                    s.uav_omega_b, s.tension_n, s.payload_pos_w, s.payload_vel_w, q,
                    s.uav_pos_w, s.uav_rot_w, s.tension_n, ref, core.hover_thrust_w,
                    np.zeros(6), np.zeros(6), core._k, obs, out)
    return out, code


@pytest.mark.parametrize("acc_z", [-9.81, -19.62])
def test_swing_is_measured_from_the_hover_formation_where_the_formation_is_undefined(acc_z):
    params = SystemParams()
    core = SlungLoadCore(params=params)
    core.reset(np.random.default_rng(0))
    ref = np.zeros((5, 3))
    ref[0] = core.state.payload_pos_w
    ref[2, 2] = acc_z  # free fall / force straight down: no quasi-static formation
    out, _ = _evaluate_at(core, np.ascontiguousarray(params.hover_cable_dirs), ref)
    assert out[TASK_OUT.reward_terms + 1] == pytest.approx(0.0, abs=1e-6)
    tilted = params.hover_cable_dirs.copy()
    tilted[0] = [0.0, 0.0, 1.0]  # cable 0 vertical: 45 deg off its hover direction
    out, _ = _evaluate_at(core, tilted, ref)
    assert out[TASK_OUT.swing_max_deg] == pytest.approx(45.0, abs=1e-9)


def test_termination_codes_follow_the_thresholds_in_order():
    c = termination_constants(TerminationConfig())
    ok = termination_code(0.1, 1.4, 20.0, 1.0, c)
    assert ok == TerminationReason.NONE and TERMINATION_NAMES[ok] == "none"
    assert termination_code(np.nan, 1.4, 20.0, 1.0, c) == TerminationReason.NON_FINITE_STATE
    assert termination_code(0.1, 0.1, 20.0, -1.0, c) == TerminationReason.GROUND_CONTACT
    assert termination_code(0.1, 0.1, 80.0, 1.0, c) == TerminationReason.UAV_COLLISION
    assert termination_code(5.0, 1.4, 80.0, 1.0, c) == TerminationReason.EXCESSIVE_TILT
    code = termination_code(5.0, 1.4, 20.0, 1.0, c)
    assert TERMINATION_NAMES[code] == "out_of_bounds"
