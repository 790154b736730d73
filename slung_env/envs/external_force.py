"""The external-force estimate of ``SlungLoad-v1``'s ``external_force=True`` observation.

A memoryless policy sees a gust, a weak rotor or a heavier load only through the tracking
error it causes, and a manoeuvre causes the same error. What tells them apart is the force
the nominal model does not explain. From the measured state alone (the nominal masses,
the measured tensions and cable directions, each UAV's accelerometer, attitude and motor
state) it is, per body (world frame, N, z up):

==========================  =====  ======  ==============================================
name                        size   kind    raw value (before the filter)
==========================  =====  ======  ==============================================
external_force_payload      3      vector  ``m_L (a_L + g e3) - sum_i T_i q_i``
external_force_uav_0, _1    3 + 3  vector  ``m_i R_i s_i - f_i R_i e3 + T_i q_i``
==========================  =====  ======  ==============================================

with ``a_L = (v_L,k - v_L,k-1) / dt`` the backward difference of the measured payload
velocity (0 at ``reset``: episodes start at rest), ``s_i`` the accelerometer's specific
force (body frame), ``f_i`` the sum of the UAV's four rotor thrusts (the motor state,
``SystemState.rotor_thrust_n``) and ``m``, ``g`` the nominal model's. Since
``m_i ddP_i = eta_i f_i R_i e3 - T_i q_i - m_i g e3 + w_i`` (``eta_i`` the rotor efficiency,
``w_i`` the wind force), the UAV entry is ``w_i - (1 - eta_i) f_i R_i e3``: the wind minus
the thrust a weak rotor fails to deliver. The payload entry is ``w_L + (m_L - m_L,true)
(a_L + g e3)``: its wind plus what a mass mismatch leaves unexplained. Each is passed
through a first-order low-pass, ``y_k = y_k-1 + (1 - exp(-dt / tau)) (raw_k - y_k-1)``,
``tau = FORCE_FILTER_S`` = 0.1 s (``y_0 = raw_0``), against sensor noise and the backward
difference's. A non-finite raw value (a terminal state) holds the last estimate.

The entries follow the rest of the observation, ``/ 1 N`` (``EXTERNAL_FORCE_SCALE_N``);
they are world-frame vectors, so ``uav_1`` sees them mirrored with the UAV blocks swapped.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from slung_env.envs.error_integral import TRACKING_OBS_INTEGRAL, ErrorIntegral
from slung_env.envs.layout import FlatLayout
from slung_env.envs.tracking import TRACKING_OBS
from slung_env.model.params import SystemParams
from slung_env.sim.state import SystemState

__all__ = ["EXTERNAL_FORCE_FIELDS", "EXTERNAL_FORCE_SCALE_N", "FORCE_FILTER_S",
           "ExternalForceEstimate", "HistoryInputs", "raw_external_force_n", "tracking_layout",
           "estimate_forces", "force_constants"]

#: The appended blocks (name, size, mirror kind), in order.
EXTERNAL_FORCE_FIELDS = (("external_force_payload", 3, "vector"),
                         ("external_force_uav_0", 3, "vector"),
                         ("external_force_uav_1", 3, "vector"))
#: N per unit of the appended entries.
EXTERNAL_FORCE_SCALE_N = 1.0
#: Default time constant of the low-pass (s).
FORCE_FILTER_S = 0.1


def tracking_layout(error_integral: bool = False, external_force: bool = False) -> FlatLayout:
    """The v1 observation layout: ``TRACKING_OBS`` (62), then the error integral (3) and
    the external-force estimate (9) when on: 62, 65, 71 or 74 entries."""
    base = TRACKING_OBS_INTEGRAL if error_integral else TRACKING_OBS
    if not external_force:
        return base
    return FlatLayout([*((f.name, f.size, f.kind) for f in base.fields),
                       *EXTERNAL_FORCE_FIELDS])


def raw_external_force_n(state: SystemState, params: SystemParams,
                         payload_acc_w: np.ndarray) -> np.ndarray:
    """(3, 3) the unexplained force on the payload, UAV 0 and UAV 1 (rows; N, world): the
    module docstring's raw values for the measured ``state`` and the payload acceleration
    ``payload_acc_w`` (3,) (m/s^2).

    Raises:
        ValueError: the state has no accelerometer reading (``uav_specific_force_b``).
    """
    if state.uav_specific_force_b is None:
        raise ValueError("state.uav_specific_force_b is None: the external-force estimate "
                         "needs each UAV's accelerometer")
    g = params.gravity_m_s2
    pull = np.asarray(state.tension_n, dtype=float)[:, None] * np.asarray(state.cable_dir)
    rot = np.asarray(state.uav_rot_w, dtype=float)
    out = np.empty((3, 3))
    out[0] = params.payload.mass_kg * np.asarray(payload_acc_w, dtype=float) - pull.sum(axis=0)
    out[0, 2] += params.payload.mass_kg * g
    specific_w = np.einsum("ijk,ik->ij", rot, np.asarray(state.uav_specific_force_b))
    thrust = np.asarray(state.rotor_thrust_n, dtype=float).sum(axis=1)
    out[1:] = params.uav_mass_kg[:, None] * specific_w - thrust[:, None] * rot[:, :, 2] + pull
    return out


def force_constants(params: SystemParams) -> tuple[float, np.ndarray, float]:
    """(payload mass kg, (2,) UAV masses kg, g m/s^2) of the nominal model, as
    ``estimate_forces`` takes them."""
    return (float(params.payload.mass_kg),
            np.ascontiguousarray(params.uav_mass_kg, dtype=np.float64),
            float(params.gravity_m_s2))


@njit(cache=True)
def estimate_forces(skip, first, payload_vel, cable_dir, tension, uav_rot, specific_b,
                    rotor_thrust, payload_mass, uav_mass, g, dt, gain, value, prev_vel, obs,
                    column, scale):  # pragma: no cover - numba
    """One observation of the low-passed estimate for every env not in ``skip`` (module
    docstring; ``raw_external_force_n``'s arithmetic in its order), written into
    ``obs[e, column:column + 9]`` (/ ``scale`` N).

    Args:
        skip, first: (N,) bool; ``first``: an episode's first observation (at rest: the
            estimate is the raw value, non-finite entries 0).
        payload_vel: (N, 3) m/s; cable_dir: (N, 2, 3); tension: (N, 2) N; uav_rot: (N, 2,
            3, 3); specific_b: (N, 2, 3) accelerometer readings (m/s^2, body); rotor_thrust:
            (N, 2, 4) N: the measured state.
        payload_mass, uav_mass, g: ``force_constants``; dt: control period (s); gain: the
            low-pass gain ``1 - exp(-dt / tau)``.
        value: (N, 3, 3) the estimates; prev_vel: (N, 3) the last finite payload velocities
            (both updated in place); obs: (N, size) float32.
    """
    raw = np.empty((3, 3))
    for e in range(skip.shape[0]):
        if skip[e]:
            continue
        for j in range(3):
            acc = 0.0 if first[e] else (payload_vel[e, j] - prev_vel[e, j]) / dt
            pull_sum = tension[e, 0] * cable_dir[e, 0, j] + tension[e, 1] * cable_dir[e, 1, j]
            raw[0, j] = payload_mass * acc - pull_sum
        raw[0, 2] += payload_mass * g
        for i in range(2):
            thrust = ((rotor_thrust[e, i, 0] + rotor_thrust[e, i, 1]) + rotor_thrust[e, i, 2]
                      + rotor_thrust[e, i, 3])
            for j in range(3):
                specific_w = (uav_rot[e, i, j, 0] * specific_b[e, i, 0]
                              + uav_rot[e, i, j, 1] * specific_b[e, i, 1]
                              + uav_rot[e, i, j, 2] * specific_b[e, i, 2])
                raw[1 + i, j] = (uav_mass[i] * specific_w - thrust * uav_rot[e, i, j, 2]
                                 + tension[e, i] * cable_dir[e, i, j])
        if first[e]:
            for b in range(3):
                for j in range(3):
                    value[e, b, j] = raw[b, j] if np.isfinite(raw[b, j]) else 0.0
            for j in range(3):
                prev_vel[e, j] = payload_vel[e, j]
        else:
            for b in range(3):
                for j in range(3):
                    if np.isfinite(raw[b, j]):
                        value[e, b, j] += gain * (raw[b, j] - value[e, b, j])
            if (np.isfinite(payload_vel[e, 0]) and np.isfinite(payload_vel[e, 1])
                    and np.isfinite(payload_vel[e, 2])):
                for j in range(3):
                    prev_vel[e, j] = payload_vel[e, j]
        for b in range(3):
            for j in range(3):
                obs[e, column + 3 * b + j] = value[e, b, j] / scale


class ExternalForceEstimate:
    """The low-passed external-force estimate along an episode's measured states.

    Args:
        params: the nominal model (masses, g).
        dt: control period (s).
        tau: the low-pass time constant (s), > 0.
    """

    def __init__(self, params: SystemParams, dt: float, tau: float = FORCE_FILTER_S) -> None:
        if not (isinstance(tau, (int, float)) and math.isfinite(tau) and tau > 0):
            raise ValueError(f"tau (the force filter's time constant) must be a finite "
                             f"number > 0 (s); got {tau!r}")
        self.params = params
        self.dt = float(dt)
        self.gain = 1.0 - math.exp(-self.dt / tau)
        self.constants = force_constants(params)
        #: (1, 3, 3) the estimate (payload, uav0, uav1) x xyz (N) and (1, 3) the last
        #: finite payload velocity (m/s): the rows of ``estimate_forces`` with N = 1
        self.values = np.zeros((1, 3, 3))
        self.velocities = np.zeros((1, 3))
        self.value = self.values[0]
        self._skip = np.zeros(1, dtype=np.bool_)
        self._first = np.zeros(1, dtype=np.bool_)
        self._out = np.zeros((1, 9), dtype=np.float32)

    def _run(self, state: SystemState, first: bool) -> np.ndarray:
        if state.uav_specific_force_b is None:
            raise ValueError("state.uav_specific_force_b is None: the external-force estimate "
                             "needs each UAV's accelerometer")
        self._first[0] = first
        f = np.float64
        estimate_forces(self._skip, self._first,
                        np.asarray(state.payload_vel_w, f).reshape(1, 3),
                        np.asarray(state.cable_dir, f).reshape(1, 2, 3),
                        np.asarray(state.tension_n, f).reshape(1, 2),
                        np.asarray(state.uav_rot_w, f).reshape(1, 2, 3, 3),
                        np.asarray(state.uav_specific_force_b, f).reshape(1, 2, 3),
                        np.asarray(state.rotor_thrust_n, f).reshape(1, 2, 4),
                        *self.constants, self.dt, self.gain, self.values, self.velocities,
                        self._out, 0, EXTERNAL_FORCE_SCALE_N)
        return self.value

    def reset(self, state: SystemState) -> np.ndarray:
        """Start at ``state`` (at rest); returns the (3, 3) estimate (its raw value)."""
        return self._run(state, True)

    def advance(self, state: SystemState) -> np.ndarray:
        """One control step to ``state``; returns the (3, 3) estimate (N)."""
        return self._run(state, False)


class HistoryInputs:
    """The v1 observation's optional entries that depend on the episode so far: the error
    integral, then the external-force estimate (the order of ``tracking_layout``). The env
    and ``PolicyController`` each keep one (in their ``TrackingObserver``), so both build
    the observation the same way.

    Args:
        params: the nominal model.
        dt: control period (s).
        error_integral, external_force: which of the two to append.

    Attributes:
        layout: the full observation's ``FlatLayout``.
    """

    def __init__(self, params: SystemParams, dt: float, error_integral: bool = False,
                 external_force: bool = False) -> None:
        self.integral = ErrorIntegral(dt) if error_integral else None
        self.force = ExternalForceEstimate(params, dt) if external_force else None
        self.layout = tracking_layout(error_integral, external_force)
