"""Model terms and the decoupling of the DEA (design §5): Lie derivatives along the extended
state, the static extension, and the square / pseudo-inverse solves for the virtual inputs.

Derivation and notation: ``dea_kernels`` (module docstring). ``phys`` is
``[m_1, m_2, m_L, L_1, L_2, g]`` (``CONST.phys``); ``S(q)`` and its inverse come from
``slung_env.model.kernels``.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from slung_env.model.kernels import cross3 as _cross
from slung_env.model.kernels import dot3 as _dot
from slung_env.model.kernels import inertia_matrix, inverse_sym3, model_tensions
from slung_env.model.kernels import matvec3 as _matvec

__all__ = ["model_terms", "lie_derivatives", "static_extension", "solve_square",
           "tangent_basis", "decoupling_system", "solve_pinv"]


# ---------------------------------------------------------------------------- model terms
@njit(cache=True, error_model="numpy")
def model_terms(q, dq, mu, dmu, phys):
    """Drift terms along the extended state.

    Returns (S, S^-1, h, dh, ddq0 (2,3), T (2,), snap0).
    """
    s_mat = inertia_matrix(q, phys[0:2], phys[2])
    s_inv = inverse_sym3(s_mat)
    bvec = mu[0] * q[0] + mu[1] * q[1]
    h = _matvec(s_inv, bvec)
    qh = np.empty(2)
    dqh = np.empty(2)
    tension = model_tensions(q, mu, h, phys[0:2])
    ds_h = np.zeros(3)
    db = np.zeros(3)
    for i in range(2):
        m = phys[i]
        qh[i] = _dot(q[i], h)
        dqh[i] = _dot(dq[i], h)
        for r in range(3):
            ds_h[r] += m * (dq[i, r] * qh[i] + q[i, r] * dqh[i])
            db[r] += dmu[i] * q[i, r] + mu[i] * dq[i, r]
    dh = _matvec(s_inv, db - ds_h)
    ddq0 = np.empty((2, 3))
    pre = np.zeros(3)
    for i in range(2):
        m = phys[i]
        length = phys[3 + i]
        dq2 = _dot(dq[i], dq[i])
        for r in range(3):
            ddq0[i, r] = -(h[r] - q[i, r] * qh[i]) / length - dq2 * q[i, r]
        ddq0h = _dot(ddq0[i], h)
        qdh = _dot(q[i], dh)
        dqdh = _dot(dq[i], dh)
        for r in range(3):
            pre[r] += (2.0 * dmu[i] * dq[i, r] + tension[i] * ddq0[i, r]
                       - m * q[i, r] * ddq0h - 2.0 * m * dq[i, r] * dqh[i]
                       - 2.0 * m * (dq[i, r] * qdh + q[i, r] * dqdh))
    snap0 = _matvec(s_inv, pre)
    return s_mat, s_inv, h, dh, ddq0, tension, snap0


@njit(cache=True, error_model="numpy")
def lie_derivatives(q, w, mu, dmu, nu, u_perp, phys):
    """Exact output derivatives along the extended state for inputs (nu, u_perp).

    Args:
        q, w: (2,3) cable directions (unit) and angular velocities (tangent).
        mu, dmu, nu: (2,) tension-scalar channel, its rate and the virtual input.
        u_perp: (2,3) perpendicular thrust components (tangent to q_i), N.
        phys: [m_1, m_2, m_L, L_1, L_2, g].

    Returns:
        (acc (3,), jerk (3,), snap (3,), ddq (2,3)): d2..d4 P_L and ddq_i.
    """
    dq = np.empty((2, 3))
    for i in range(2):
        dq[i] = _cross(w[i], q[i])
    s_mat, s_inv, h, dh, ddq0, tension, snap0 = model_terms(q, dq, mu, dmu, phys)
    acc = h.copy()
    acc[2] -= phys[5]
    ddq = np.empty((2, 3))
    extra = np.zeros(3)
    for i in range(2):
        ml = phys[i] * phys[3 + i]
        delta = u_perp[i] / ml
        ddq[i] = ddq0[i] + delta
        dh_ = _dot(delta, h)
        for r in range(3):
            extra[r] += q[i, r] * nu[i] + tension[i] * delta[r] - phys[i] * q[i, r] * dh_
    snap = snap0 + _matvec(s_inv, extra)
    return acc, dh, snap, ddq


@njit(cache=True, error_model="numpy")
def static_extension(q, w, acc, phys):
    """Least-squares mu (2,) with S^-1 sum mu_i q_i = acc + g e3 at the given q (dmu = 0)."""
    m_l = phys[2]
    h = acc.copy()
    h[2] += phys[5]
    # S h = m_L h + sum m_i q_i (q_i.h)
    sh = m_l * h
    for i in range(2):
        sh = sh + phys[i] * q[i] * _dot(q[i], h)
    a00 = _dot(q[0], q[0])
    a01 = _dot(q[0], q[1])
    a11 = _dot(q[1], q[1])
    r0 = _dot(q[0], sh)
    r1 = _dot(q[1], sh)
    det = a00 * a11 - a01 * a01
    mu = np.empty(2)
    mu[0] = (a11 * r0 - a01 * r1) / det
    mu[1] = (a00 * r1 - a01 * r0) / det
    return mu


@njit(cache=True, error_model="numpy")
def solve_square(q, s_mat, h, ddq0, tension, snap0, v, phys):
    """(nu (2,), u_perp (2,3)) solving the square decoupling for the commanded v (6,)."""
    m1, m2 = phys[0], phys[1]
    # cable 2: ddq_2 = ddq0_2 + delta_2, delta_2 tangent with prescribed x, y components
    d2 = np.empty(3)
    d2[0] = v[3] - ddq0[1, 0]
    d2[1] = v[4] - ddq0[1, 1]
    d2[2] = -(q[1, 0] * d2[0] + q[1, 1] * d2[1]) / q[1, 2]
    # cable 1: delta_1 = d1x p_1 + c n_1 (p_1 tangent with unit x part, n_1 tangent with none)
    d1x = v[5] - ddq0[0, 0]
    sig2 = q[0, 1] * q[0, 1] + q[0, 2] * q[0, 2]
    sigma = math.sqrt(sig2)
    n1 = np.array([0.0, -q[0, 2] / sigma, q[0, 1] / sigma])
    p1 = np.empty(3)
    for j in range(3):
        p1[j] = -q[0, 0] * q[0, j] / sig2
    p1[0] += 1.0 / sig2
    # payload: S (v_P - snap0) = q1 nu1 + q2 nu2 + T1 delta1 - m1 q1 (h.delta1)
    #                            + T2 delta2 - m2 q2 (h.delta2)
    vp = np.empty(3)
    for j in range(3):
        vp[j] = v[j] - snap0[j]
    rhs = _matvec(s_mat, vp)
    hp1 = _dot(h, p1)
    hd2 = _dot(h, d2)
    for j in range(3):
        rhs[j] += (-tension[0] * d1x * p1[j] + m1 * q[0, j] * d1x * hp1
                   - tension[1] * d2[j] + m2 * q[1, j] * hd2)
    # rhs = q1 alpha + q2 beta + n1 gamma with alpha = nu1 - m1 c (n1.h), gamma = T1 c
    q2xn1 = _cross(q[1], n1)
    n1xq1 = _cross(n1, q[0])
    q1xq2 = _cross(q[0], q[1])
    det = _dot(q[0], q2xn1)
    alpha = _dot(rhs, q2xn1) / det
    beta = _dot(rhs, n1xq1) / det
    gamma = _dot(rhs, q1xq2) / det
    cc = gamma / tension[0]
    nu = np.empty(2)
    nu[0] = alpha + m1 * cc * _dot(n1, h)
    nu[1] = beta
    u_perp = np.empty((2, 3))
    for j in range(3):
        u_perp[0, j] = m1 * phys[3] * (d1x * p1[j] + cc * n1[j])
        u_perp[1, j] = m2 * phys[4] * d2[j]
    return nu, u_perp


@njit(cache=True, error_model="numpy")
def tangent_basis(qi):
    """Orthonormal tangent basis (t1, t2) of the unit vector qi: t1 = unit(e_x x qi)."""
    sigma = math.sqrt(qi[1] * qi[1] + qi[2] * qi[2])
    t1 = np.array([0.0, -qi[2] / sigma, qi[1] / sigma])
    t2 = _cross(qi, t1)
    return t1, t2


@njit(cache=True, error_model="numpy")
def decoupling_system(q, w, mu, dmu, phys):
    """The full 6x6 decoupling system of the outputs (P_L, q_2x, q_2y, q_1x).

    ``[d4P_L; ddq_2x; ddq_2y; ddq_1x] = A @ [nu_1, nu_2, a_1, b_1, a_2, b_2] + b`` with
    ``u_perp_i = a_i t1_i + b_i t2_i`` in the orthonormal tangent basis of ``tangent_basis``.

    Returns:
        (A (6,6), b (6,), basis (2,2,3)) where basis[i] = (t1_i, t2_i).
    """
    dq = np.empty((2, 3))
    for i in range(2):
        dq[i] = _cross(w[i], q[i])
    s_mat, s_inv, h, dh, ddq0, tension, snap0 = model_terms(q, dq, mu, dmu, phys)
    a_mat = np.zeros((6, 6))
    bvec = np.empty(6)
    basis = np.empty((2, 2, 3))
    for i in range(2):
        t1, t2 = tangent_basis(q[i])
        basis[i, 0] = t1
        basis[i, 1] = t2
        col = _matvec(s_inv, q[i])
        for r in range(3):
            a_mat[r, i] = col[r]
    # output rows 3..5 are (cable, component) = (1, x), (1, y), (0, x)
    row_cable = np.array([1, 1, 0])
    row_comp = np.array([0, 1, 0])
    for i in range(2):
        ml = phys[i] * phys[3 + i]
        for k in range(2):
            delta = basis[i, k] / ml
            vec = tension[i] * delta - phys[i] * q[i] * _dot(h, delta)
            col = _matvec(s_inv, vec)
            for r in range(3):
                a_mat[r, 2 + 2 * i + k] = col[r]
            for rr in range(3):
                if row_cable[rr] == i:
                    a_mat[3 + rr, 2 + 2 * i + k] = delta[row_comp[rr]]
    for j in range(3):
        bvec[j] = snap0[j]
    for rr in range(3):
        bvec[3 + rr] = ddq0[row_cable[rr], row_comp[rr]]
    return a_mat, bvec, basis


@njit(cache=True, error_model="numpy")
def solve_pinv(q, w, ext, phys, v):
    """(nu, u_perp) from the plain pseudo-inverse of the first 5 rows (no q_1x output)."""
    a_mat, bvec, basis = decoupling_system(q, w, ext[0:2], ext[2:4], phys)
    sol = np.linalg.pinv(a_mat[:5]) @ (v[:5] - bvec[:5])
    nu = sol[:2].copy()
    u_perp = np.empty((2, 3))
    for i in range(2):
        for j in range(3):
            u_perp[i, j] = sol[2 + 2 * i] * basis[i, 0, j] + sol[3 + 2 * i] * basis[i, 1, j]
    return nu, u_perp


