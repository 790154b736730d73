"""The analytic payload-layer model (design §2) against MuJoCo on states reached by simulation."""

import mujoco
import numpy as np
import pytest

from slung_env.control.hover_pd import HoverPD
from slung_env.model.params import SystemParams
from slung_env.model.payload_dynamics import PayloadLayerModel
from slung_env.sim.simulator import Simulator


def applied_thrust_w(sim: Simulator) -> np.ndarray:
    """(2, 3) thrust vectors MuJoCo applies now: sum of rotor forces along body z."""
    d = sim.data
    force = d.actuator_force.reshape(2, 4).sum(axis=1)
    rot = np.stack([d.body(f"uav{i}").xmat.reshape(3, 3) for i in range(2)])
    return force[:, None] * rot[:, :, 2]


def sampled_states(n_samples: int, seed: int):
    """Yield (sim, state) at random taut states reached under random thrust commands."""
    params = SystemParams()
    sim = Simulator(params)
    ctrl = HoverPD(params)
    rng = np.random.default_rng(seed)
    state = sim.reset(rng=rng)
    count = 0
    while count < n_samples:
        # Random bounded perturbation of the stabilising law, held for 0.1 s.
        delta = rng.uniform(-6.0, 6.0, (2, 3))
        min_tension = np.inf
        for _ in range(20):
            u = ctrl.compute(state.time_s, state).thrust_w + delta
            state = sim.step(u)
            min_tension = min(min_tension, state.tension_n.min())
        assert sim.warning is None
        # Taut throughout the hold: a cable that just re-tightened is in a constraint
        # transient the (inextensible) model does not describe.
        if min_tension > 0.3:
            mujoco.mj_forward(sim.model, sim.data)
            yield sim, sim.state()
            count += 1


def test_payload_acceleration_and_tension_match_mujoco():
    params = SystemParams()
    model = PayloadLayerModel(params)
    acc_err, ten_err, omega = [], [], []
    for sim, s in sampled_states(150, seed=3):
        u = applied_thrust_w(sim)
        acc_mj = sim.data.qacc[sim._payload_vadr:sim._payload_vadr + 3].copy()
        acc_model = model.payload_acceleration(s.cable_dir, s.cable_omega_w, u)
        specific_force = np.linalg.norm(acc_model + [0, 0, params.gravity_m_s2])
        acc_err.append(np.linalg.norm(acc_mj - acc_model) / specific_force)
        t_model = model.tensions(s.cable_dir, s.cable_omega_w, u, acc_model)
        ten_err.append(np.abs(s.tension_n - t_model) / np.maximum(t_model, 2.5))
        omega.append(np.linalg.norm(s.cable_omega_w, axis=1).max())
    acc_err, ten_err = np.array(acc_err), np.array(ten_err)
    # The samples must be dynamic, not just hover.
    assert np.median(omega) > 0.2
    # Relative acceleration error, normalised by the cable-produced specific force |a + g e3|.
    assert acc_err.max() <= 0.02, acc_err.max()
    # Tension: 2 % relative, or 0.05 N absolute (the 2.5 N floor makes 2 % = 0.05 N).
    assert ten_err.max() <= 0.02, ten_err.max()


def test_tension_affine_map_matches_reconstruction():
    params = SystemParams()
    model = PayloadLayerModel(params)
    rng = np.random.default_rng(0)
    for _ in range(50):
        q = rng.normal(size=(2, 3)) + [0, 0, 2]
        q /= np.linalg.norm(q, axis=1, keepdims=True)
        w = np.cross(q, rng.normal(size=(2, 3)))
        u = rng.uniform(-10, 25, (2, 3))
        a, b = model.tension_affine(q, w)
        acc = model.payload_acceleration(q, w, u)
        np.testing.assert_allclose(a @ u.ravel() + b, model.tensions(q, w, u, acc), atol=1e-10)
        m_mat, c = model.payload_acceleration_affine(q, w)
        np.testing.assert_allclose(m_mat @ u.ravel() + c, acc, atol=1e-10)


def test_reduced_model_satisfies_newton_for_uavs():
    """Cable-direction dynamics and tensions are consistent with each UAV's Newton law."""
    params = SystemParams()
    model = PayloadLayerModel(params)
    rng = np.random.default_rng(1)
    q = rng.normal(size=(2, 3)) + [0, 0, 2]
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    w = np.cross(q, rng.normal(size=(2, 3)))
    u = rng.uniform(0, 20, (2, 3))
    acc = model.payload_acceleration(q, w, u)
    ten = model.tensions(q, w, u, acc)
    dw = model.cable_angular_acceleration(q, w, u, acc)
    ddq = model.cable_direction_acceleration(q, w, dw)
    for i in range(2):
        m = params.uav_mass_kg[i]
        uav_acc = acc + params.cable_length_m[i] * ddq[i]
        np.testing.assert_allclose(m * uav_acc, u[i] - ten[i] * q[i] - m * 9.81 * np.eye(3)[2],
                                   atol=1e-9)
    np.testing.assert_allclose(params.payload.mass_kg * (acc + [0, 0, 9.81]),
                               ten @ q, atol=1e-9)


@pytest.mark.parametrize("bad", [{"mass_kg": -1.0}, {"mass_kg": float("nan")}])
def test_invalid_payload_mass_names_field(bad):
    from slung_env.model.params import PayloadParams
    with pytest.raises(ValueError, match="PayloadParams.mass_kg"):
        PayloadParams(**bad)
