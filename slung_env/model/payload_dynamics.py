"""Analytic payload-layer model (design §2, z-up).

Massless inextensible taut cables, point-mass payload, thrust vectors
``u_i = f_i R_i e3`` as inputs:

    S(q)   = m_L I3 + sum_i m_i q_i q_i^T
    ddP_L  = -g e3 + S^-1 [ sum_i q_i q_i^T (u_i + d_i) + sum_i m_i L_i |w_i|^2 q_i + d_L ]
    T_i    = q_i.(u_i + d_i) - m_i g (q_i.e3) - m_i q_i.ddP_L + m_i L_i |w_i|^2
    dw_i   = (1 / (m_i L_i)) q_i x (u_i + d_i - m_i g e3 - m_i ddP_L)
    ddq_i  = dw_i x q_i - |w_i|^2 q_i

Shapes: ``q``, ``w``, ``u``, ``d_uav`` are (2, 3) (row i = cable/UAV i), ``d_payload``
is (3,). Units: N, m, s, kg. The same ``SystemParams`` feed the MuJoCo builder.

Because ddP_L is affine in u for a fixed (q, w), so is every T_i: this module
also returns that affine map for the QP (``tension_affine``).
"""

from __future__ import annotations

import numpy as np

from slung_env.model.params import SystemParams

__all__ = ["PayloadLayerModel"]

_E3 = np.array([0.0, 0.0, 1.0])


class PayloadLayerModel:
    """Reduced (payload-layer) dynamics built from ``SystemParams``.

    Args:
        params: system parameters; the model keeps the masses, cable lengths and g.
    """

    def __init__(self, params: SystemParams) -> None:
        self.params = params
        self.m_uav = params.uav_mass_kg  # (2,)
        self.m_payload = float(params.payload.mass_kg)
        self.length = params.cable_length_m  # (2,)
        self.g = float(params.gravity_m_s2)

    # --- building blocks -------------------------------------------------------
    def inertia_matrix(self, q: np.ndarray) -> np.ndarray:
        """S(q) = m_L I + sum m_i q_i q_i^T, (3, 3) kg; positive definite."""
        q = np.asarray(q, dtype=float)
        return self.m_payload * np.eye(3) + np.einsum("i,ij,ik->jk", self.m_uav, q, q)

    def centripetal(self, w: np.ndarray) -> np.ndarray:
        """(2,) m_i L_i |w_i|^2 (N)."""
        w = np.asarray(w, dtype=float)
        return self.m_uav * self.length * np.einsum("ij,ij->i", w, w)

    # --- forward dynamics ------------------------------------------------------
    def payload_acceleration(self, q: np.ndarray, w: np.ndarray, u: np.ndarray,
                             d_uav: np.ndarray | None = None,
                             d_payload: np.ndarray | None = None) -> np.ndarray:
        """ddP_L, (3,) m/s^2, for cable directions q (2,3), rates w (2,3), thrusts u (2,3) N."""
        q = np.asarray(q, dtype=float)
        f = np.asarray(u, dtype=float) if d_uav is None else np.asarray(u) + d_uav
        mu = np.einsum("ij,ij->i", q, f) + self.centripetal(w)  # tension-scalar channel
        rhs = mu @ q
        if d_payload is not None:
            rhs = rhs + d_payload
        return -self.g * _E3 + np.linalg.solve(self.inertia_matrix(q), rhs)

    def tensions(self, q: np.ndarray, w: np.ndarray, u: np.ndarray,
                 payload_acc: np.ndarray, d_uav: np.ndarray | None = None) -> np.ndarray:
        """Reconstructed cable tensions T_i (2,) N (paper eq. 5, z-up)."""
        q = np.asarray(q, dtype=float)
        f = np.asarray(u, dtype=float) if d_uav is None else np.asarray(u) + d_uav
        return (np.einsum("ij,ij->i", q, f) - self.m_uav * self.g * q[:, 2]
                - self.m_uav * (q @ payload_acc) + self.centripetal(w))

    def cable_angular_acceleration(self, q: np.ndarray, w: np.ndarray, u: np.ndarray,
                                   payload_acc: np.ndarray,
                                   d_uav: np.ndarray | None = None) -> np.ndarray:
        """dw_i (2, 3) rad/s^2."""
        q = np.asarray(q, dtype=float)
        f = np.asarray(u, dtype=float) if d_uav is None else np.asarray(u) + d_uav
        m = self.m_uav[:, None]
        force = f - m * self.g * _E3 - m * payload_acc
        return np.cross(q, force) / (m * self.length[:, None])

    def cable_direction_acceleration(self, q: np.ndarray, w: np.ndarray,
                                     dw: np.ndarray) -> np.ndarray:
        """ddq_i = dw_i x q_i - |w_i|^2 q_i, (2, 3) 1/s^2."""
        q = np.asarray(q, dtype=float)
        w = np.asarray(w, dtype=float)
        return np.cross(dw, q) - np.einsum("ij,ij->i", w, w)[:, None] * q

    # --- affine maps for the QP -------------------------------------------------
    def payload_acceleration_affine(self, q: np.ndarray,
                                    w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(M (3, 6), c (3,)) with ddP_L = M @ u.ravel() + c (no disturbance)."""
        q = np.asarray(q, dtype=float)
        s_inv = np.linalg.inv(self.inertia_matrix(q))
        m_mat = np.hstack([s_inv @ np.outer(q[i], q[i]) for i in range(2)])
        c = -self.g * _E3 + s_inv @ (self.centripetal(w) @ q)
        return m_mat, c

    def tension_affine(self, q: np.ndarray, w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(A (2, 6), b (2,)) with T = A @ u.ravel() + b (no disturbance), N."""
        q = np.asarray(q, dtype=float)
        m_mat, c = self.payload_acceleration_affine(q, w)
        a = np.zeros((2, 6))
        for i in range(2):
            a[i, 3 * i:3 * i + 3] += q[i]
            a[i] -= self.m_uav[i] * (q[i] @ m_mat)
        b = (-self.m_uav * self.g * q[:, 2] - self.m_uav * (q @ c) + self.centripetal(w))
        return a, b

    # --- full reduced-state derivative -----------------------------------------
    def state_derivative(self, payload_vel: np.ndarray, q: np.ndarray, w: np.ndarray,
                         u: np.ndarray, d_uav: np.ndarray | None = None,
                         d_payload: np.ndarray | None = None) -> tuple[np.ndarray, ...]:
        """Time derivative of the reduced state (P_L, dP_L, q, w).

        Returns:
            (dP_L (3,), ddP_L (3,), dq (2,3), dw (2,3)).
        """
        q = np.asarray(q, dtype=float)
        w = np.asarray(w, dtype=float)
        acc = self.payload_acceleration(q, w, u, d_uav, d_payload)
        dw = self.cable_angular_acceleration(q, w, u, acc, d_uav)
        dq = np.cross(w, q)
        return np.asarray(payload_vel, dtype=float), acc, dq, dw
