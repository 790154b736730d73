"""Shared helpers of the DEA tests: the reduced-model closed loop and small references."""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp

from slung_env.control.dea import DEAController
from slung_env.model import PayloadLayerModel, SystemParams
from slung_env.sim.state import SystemState

# Closed-loop ODE state: P (3), V (3), q (2,3), w (2,3), mu (2), dmu (2), integral error (3).
N_X = 25


class ConstantReference:
    """A reference with fixed (5, 3) derivatives (hover: only the position row is non-zero)."""

    def __init__(self, derivs: np.ndarray) -> None:
        self.derivs = np.array(derivs, dtype=float)

    def sample(self, t: float) -> np.ndarray:
        return self.derivs.copy()


def hover_reference(position=(0.0, 0.0, 1.5)) -> ConstantReference:
    d = np.zeros((5, 3))
    d[0] = position
    return ConstantReference(d)


def figure8_reference():
    """The scenario figure-eight (design §9), continuing its closed form after its duration."""
    from slung_env.scenarios import make_reference

    return make_reference("figure8")


def rotation(axis, angle_rad: float) -> np.ndarray:
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    k = np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])
    return np.eye(3) + math.sin(angle_rad) * k + (1.0 - math.cos(angle_rad)) * k @ k


def unpack(x: np.ndarray):
    return (x[0:3], x[3:6], x[6:12].reshape(2, 3), x[12:18].reshape(2, 3), x[18:20],
            x[20:22], x[22:25])


def pack(pos, vel, q, w, mu, dmu, ie=None) -> np.ndarray:
    ie = np.zeros(3) if ie is None else ie
    return np.concatenate([pos, vel, np.ravel(q), np.ravel(w), mu, dmu, ie])


def make_state(pos, vel, q, w, params: SystemParams, t: float = 0.0) -> SystemState:
    """A SystemState of the reduced model (no rotor data: rot / rotor thrusts are None)."""
    q = np.asarray(q, dtype=float)
    length = params.cable_length_m[:, None]
    return SystemState(
        time_s=t, payload_pos_w=np.asarray(pos, dtype=float),
        payload_vel_w=np.asarray(vel, dtype=float), cable_dir=q,
        cable_omega_w=np.asarray(w, dtype=float), uav_pos_w=pos + length * q,
        uav_vel_w=np.zeros((2, 3)), uav_rot_w=None, uav_omega_b=np.zeros((2, 3)),
        tension_n=np.zeros(2), slack=np.zeros(2, dtype=bool), rotor_thrust_n=None)


def closed_loop_rhs(ctrl: DEAController, model: PayloadLayerModel, reference):
    """f(t, x) of the reduced model driven by the continuous-time DEA law."""

    def rhs(t: float, x: np.ndarray) -> np.ndarray:
        pos, vel, q, w, mu, dmu, ie = unpack(x)
        law = ctrl.continuous_law(t, pos, vel, q, w, mu, dmu, reference, ie)
        if not law.ok:
            raise RuntimeError(f"t={t:.3f}: {law.message}")
        dpos, acc, dq, dw = model.state_derivative(vel, q, w, law.thrust_w)
        return np.concatenate([dpos, acc, dq.ravel(), dw.ravel(), dmu, law.nu_n_s2,
                               law.position_error_m])

    return rhs


def simulate(ctrl: DEAController, model: PayloadLayerModel, reference, x0: np.ndarray,
             t_end: float, rtol: float, events=None):
    return solve_ivp(closed_loop_rhs(ctrl, model, reference), (0.0, t_end), x0,
                     method="DOP853", rtol=rtol, atol=rtol * 1e-2, dense_output=True,
                     events=events)


def hover_start(ctrl: DEAController, params: SystemParams, offset=(0.0, 0.0, 0.0),
                q=None) -> np.ndarray:
    q = params.hover_cable_dirs.copy() if q is None else np.asarray(q, dtype=float)
    mu = ctrl.static_extension_state(q)
    pos = np.array([0.0, 0.0, 1.5]) + np.asarray(offset, dtype=float)
    return pack(pos, np.zeros(3), q, np.zeros((2, 3)), mu, np.zeros(2))


def error_chain_at(ctrl: DEAController, t: float, x: np.ndarray, reference) -> np.ndarray:
    """The controller's error chain z (18 or 21) at the closed-loop state x."""
    pos, vel, q, w, mu, dmu, ie = unpack(x)
    probe = DEAController(ctrl.params, ctrl.config, warmup=False)
    probe.set_gains(ctrl.gains)
    probe.set_extension_state(mu, dmu, ie)
    out = probe.compute(t, make_state(pos, vel, q, w, ctrl.params, t), reference)
    return np.array(out.diagnostics.error_chain)


def cable_deviation_deg(q: np.ndarray, q_ref: np.ndarray) -> np.ndarray:
    qn = q / np.linalg.norm(q, axis=1, keepdims=True)
    return np.degrees(np.arccos(np.clip(np.sum(qn * q_ref, axis=1), -1.0, 1.0)))
