"""``action.thrust_gain_compensation`` against its definition (``slung_env.envs.
thrust_compensation``): the command is ``u / eta_hat`` with ``eta_hat`` the vehicle-level
least-squares estimate, which converges to the true rotor efficiency; its rows are the
single estimator's."""

from __future__ import annotations

import gymnasium
import numpy as np

import slung_env  # noqa: F401  (registers the envs)
from slung_env.control.thrust_estimation import ThrustGainEstimator
from slung_env.envs.thrust_compensation import ThrustCompensation
from slung_env.model.params import SystemParams
from slung_env.sim.state import SystemState

#: one UAV at 80 %, nothing else drawn (hover reference, no offset)
_WEAK = {"payload_mass_kg": None, "cable_length_scale": None, "wind_speed_m_s": None,
         "gust_std_m_s": None, "noise_scale": None, "rotor_efficiency": [0.8, 0.8],
         "initial_offset_m": [0.0, 0.0, 0.0]}


def _hover_env(compensation: bool):
    return gymnasium.make("SlungLoadTracking-v0", tracking=False, domain_randomization=_WEAK,
                          command_rate="reference", thrust_gain_compensation=compensation,
                          thrust_scale_n=8.0, episode_length_s=3.0)


def test_command_is_the_feedforward_over_the_estimate_which_finds_the_true_efficiency():
    env = _hover_env(True)
    _, info = env.reset(seed=0)
    adapter = env.unwrapped.v1
    comp = env.unwrapped.core._compensation
    efficiency = np.asarray(info["domain_rotor_efficiency"])
    assert sorted(efficiency.tolist()) == [0.8, 1.0]
    for _ in range(300):
        gain = comp.gain[0].copy()
        u_ff = adapter.base_command_w()
        _, _, term, _, info = env.step(np.zeros(6, np.float32))  # the command is u_ff
        np.testing.assert_allclose(info["thrust_w"], u_ff / gain[:, None], rtol=1e-12)
        assert not term
    # noise-free hover: the least squares recovers the rotor efficiency of each UAV
    np.testing.assert_allclose(comp.gain[0], efficiency, atol=0.01)


def test_compensated_weak_vehicle_holds_the_payload_up():
    """A zero action on the feed-forward (no feedback at all) for 2 s: the uncompensated
    UAV at 80 % drops the payload by more than a metre; compensated, the open loop drifts
    (0.17 m: the estimate's first cycles, the inner loop's nominal torques) but holds."""
    sag = {}
    for compensation in (False, True):
        env = _hover_env(compensation)
        env.reset(seed=0)
        for _ in range(400):
            _, _, _, _, info = env.step(np.zeros(6, np.float32))
        sag[compensation] = info["position_error_m"]
    assert sag[False] > 0.3
    assert sag[True] < 0.2 * sag[False]


def _random_state(rng: np.random.Generator) -> SystemState:
    rot = np.stack([np.linalg.qr(rng.normal(size=(3, 3)))[0] for _ in range(2)])
    rot *= np.sign(np.linalg.det(rot))[:, None, None]
    q = rng.normal(size=(2, 3))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    fields = {name: None for name in SystemState._fields}
    fields.update(uav_specific_force_b=rng.normal(9.8, 1.0, (2, 3)), uav_rot_w=rot,
                  cable_dir=q, tension_n=rng.uniform(0.5, 3.0, 2),
                  rotor_thrust_n=rng.uniform(1.0, 6.0, (2, 4)))
    return SystemState(**fields)


def test_rows_are_the_single_estimator_each():
    """N = 3 rows, one skipped per step, against three ``ThrustGainEstimator``s."""
    rng = np.random.default_rng(1)
    params = SystemParams()
    dt = params.rates.control_dt_s
    batch = ThrustCompensation(params, dt, 3)
    singles = [ThrustGainEstimator(params, dt_s=dt) for _ in range(3)]
    for step in range(40):
        states = [_random_state(rng) for _ in range(3)]
        skip = np.arange(3) == step % 3
        batch.update(skip, *(np.stack([getattr(s, f) for s in states]) for f in (
            "uav_specific_force_b", "uav_rot_w", "cable_dir", "tension_n", "rotor_thrust_n")))
        for k in np.flatnonzero(~skip):
            singles[k].update(states[k])
        np.testing.assert_array_equal(batch.gain, np.stack([s.gain for s in singles]))
    assert np.ptp(batch.gain) > 0.05  # the estimates moved apart
    u = rng.normal(size=(3, 2, 3))
    du = rng.normal(size=(3, 2, 3))
    u0, du0 = u.copy(), du.copy()
    batch.apply(u, du, np.array([False, True, False]))
    np.testing.assert_allclose(u[[0, 2]], u0[[0, 2]] / batch.gain[[0, 2], :, None], rtol=1e-15)
    np.testing.assert_allclose(du[[0, 2]], du0[[0, 2]] / batch.gain[[0, 2], :, None],
                               rtol=1e-15)
    np.testing.assert_array_equal(u[1], u0[1])
