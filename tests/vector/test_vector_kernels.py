"""The one new formula of the vector env: cable tension from the joint-space constraint
force (the batch cannot export ``efc_force``) equals the tendon-limit row's force."""

from __future__ import annotations

import mujoco
import numpy as np

from slung_env.model.params import SystemParams
from slung_env.sim.simulator import Simulator, tendon_limit_forces
from slung_env.vector.kernels import cable_tensions


def _tensions_both_ways(sim: Simulator) -> tuple[np.ndarray, np.ndarray]:
    m, d = sim.model, sim.data
    exact = np.zeros(2)
    tendon_limit_forces(d.efc_type, d.efc_id, d.efc_force, sim._tendon_ids, exact)
    got = np.zeros((1, 2))
    cable_tensions(d.qfrc_constraint[None, :], d.ten_J[None, :],
                   np.array(m.ten_J_rowadr[:2], np.int64), np.array(m.ten_J_rownnz[:2], np.int64),
                   np.array(m.ten_J_colind, np.int64), sim._uav_vadr, got)
    return exact, got[0]


def test_tension_from_joint_forces_equals_efc_force_on_simulated_states():
    sim = Simulator(SystemParams())
    rng = np.random.default_rng(0)
    u0 = SystemParams().hover_thrusts_w()
    seen_taut = 0
    for _ in range(300):
        sim.step(u0 + rng.normal(0.0, 3.0, (2, 3)))
        exact, got = _tensions_both_ways(sim)
        assert sim.data.ncon == 0
        np.testing.assert_allclose(got, exact, rtol=1e-12, atol=1e-12)
        seen_taut += int((exact > 0.1).sum())
    assert seen_taut > 100  # mostly taut, as in flight


def test_slack_cable_reads_zero():
    sim = Simulator(SystemParams())
    d = sim.data
    # lift UAV 0 towards the payload: cable 0 slack, cable 1 taut
    a, p = sim._uav_qadr[0], sim._payload_qadr
    d.qpos[a:a + 3] -= 0.3 * (d.qpos[a:a + 3] - d.qpos[p:p + 3])
    mujoco.mj_forward(sim.model, d)
    exact, got = _tensions_both_ways(sim)
    assert exact[0] == 0.0 and got[0] == 0.0
