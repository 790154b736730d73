"""Compiled payload-layer model: the one implementation every layer calls (design §2, 5.4, 6).

Module-level ``numba.njit(cache=True)`` functions, called from other compiled code (the DEA
law, the QP rows, the env task, the hard-limit monitor) and from Python. The numpy
``PayloadLayerModel`` is the readable reference; ``tests/model/test_kernels.py`` compares
each function here with it on random states.

Conventions (design §1-2): z up, ``q`` (2, 3) unit cable directions payload -> UAV i, ``w``
(2, 3) cable angular velocities (rad/s), ``u`` (2, 3) thrust vectors (N, world frame),
``m_uav`` (2,) kg, ``length`` (2,) m, ``m_payload`` kg, ``g`` m/s^2.

    S(q)  = m_L I3 + sum_i m_i q_i q_i^T                      (inertia_matrix)
    mu_i  = q_i.u_i + m_i L_i |w_i|^2                         (tension_scalars)
    h     = S^-1 sum_i mu_i q_i = ddP_L + g e3                (specific_cable_force)
    T_i   = mu_i - m_i q_i.h                                  (model_tensions)
    dw_i  = q_i x (u_i - m_i h) / (m_i L_i)                   (cable_angular_acceleration)
    ddP_L = M u + c,  T = A u + b                             (*_affine)

``h`` is returned instead of ``ddP_L`` where callers integrate it (``vel + dt h - dt g e3``
rounds differently from ``vel + dt (h - g e3)``). Numba caveat: a cached caller is not
recompiled when a callee here changes (numba keys its cache on the caller's own file), so
after editing this module clear the ``__pycache__/*.nbi`` / ``*.nbc`` files of its callers.
"""

from __future__ import annotations

import enum
import math

import numpy as np
from numba import njit

__all__ = [
    "FormationStatus",
    "FREE_FALL_TOL",
    "ANTIPODAL_TOL",
    "dot3",
    "cross3",
    "matvec3",
    "all_finite",
    "inertia_matrix",
    "inverse_sym3",
    "tension_scalars",
    "specific_cable_force",
    "payload_acceleration",
    "model_tensions",
    "cable_angular_acceleration",
    "payload_acceleration_affine",
    "tension_affine",
    "formation",
    "formation_directions",
    "thrust_and_tilt",
    "band_violation",
    "angle_from_cos_deg",
]

#: ``|a_ref + g e3|`` below ``FREE_FALL_TOL * g`` is treated as free fall (n undefined).
FREE_FALL_TOL = 1e-6
#: ``1 + n_z`` at or below this is treated as ``n = -e3``, where the minimal rotation is
#: undefined.
ANTIPODAL_TOL = 1e-6


class FormationStatus(enum.IntEnum):
    """Result code of ``formation`` / ``formation_directions`` (the kernels return the int)."""

    OK = 0
    NOT_FINITE = 1  #: acceleration, jerk or snap not finite
    FREE_FALL = 2  #: |a + g e3| below the threshold: F has no direction
    ANTIPODAL = 3  #: F points (almost) straight down: the rotation from e3 is undefined


_F_OK = int(FormationStatus.OK)
_F_NOT_FINITE = int(FormationStatus.NOT_FINITE)
_F_FREE_FALL = int(FormationStatus.FREE_FALL)
_F_ANTIPODAL = int(FormationStatus.ANTIPODAL)


# ---------------------------------------------------------------------------- 3-vector algebra
@njit(cache=True, inline="always")
def dot3(a, b):
    """a . b of two 3-vectors."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@njit(cache=True)
def cross3(a, b):
    """a x b (3,)."""
    out = np.empty(3)
    out[0] = a[1] * b[2] - a[2] * b[1]
    out[1] = a[2] * b[0] - a[0] * b[2]
    out[2] = a[0] * b[1] - a[1] * b[0]
    return out


@njit(cache=True)
def matvec3(m, v):
    """m @ v for m (3, 3), v (3,)."""
    out = np.empty(3)
    for r in range(3):
        out[r] = m[r, 0] * v[0] + m[r, 1] * v[1] + m[r, 2] * v[2]
    return out


@njit(cache=True)
def all_finite(x):
    """True if every entry of the array is finite."""
    for v in x.flat:
        if not math.isfinite(v):
            return False
    return True


# ---------------------------------------------------------------------------- S(q) and its inverse
@njit(cache=True)
def inertia_matrix(q, m_uav, m_payload):
    """S(q) = m_L I3 + sum_i m_i q_i q_i^T (3, 3) kg; symmetric positive definite."""
    s = np.zeros((3, 3))
    for r in range(3):
        s[r, r] = m_payload
    for i in range(2):
        m = m_uav[i]
        for r in range(3):
            for c in range(3):
                s[r, c] += m * q[i, r] * q[i, c]
    return s


@njit(cache=True, error_model="numpy")
def inverse_sym3(s):
    """Inverse of a symmetric 3x3 matrix by its adjugate (inf/nan if singular, no raise)."""
    a, b, c = s[0, 0], s[0, 1], s[0, 2]
    d, e, f = s[1, 1], s[1, 2], s[2, 2]
    c00 = d * f - e * e
    c01 = c * e - b * f
    c02 = b * e - c * d
    c11 = a * f - c * c
    c12 = b * c - a * e
    c22 = a * d - b * b
    det = a * c00 + b * c01 + c * c02
    inv = np.empty((3, 3))
    inv[0, 0] = c00 / det
    inv[0, 1] = c01 / det
    inv[0, 2] = c02 / det
    inv[1, 0] = c01 / det
    inv[1, 1] = c11 / det
    inv[1, 2] = c12 / det
    inv[2, 0] = c02 / det
    inv[2, 1] = c12 / det
    inv[2, 2] = c22 / det
    return inv


# ---------------------------------------------------------------------------- forward dynamics
@njit(cache=True)
def tension_scalars(q, w, u, m_uav, length):
    """mu_i = q_i.u_i + m_i L_i |w_i|^2 (2,) N: the tension-scalar channel of design §5.1."""
    mu = np.empty(2)
    for i in range(2):
        mu[i] = dot3(q[i], u[i]) + m_uav[i] * length[i] * dot3(w[i], w[i])
    return mu


@njit(cache=True, error_model="numpy")
def specific_cable_force(q, mu, m_uav, m_payload):
    """h = S(q)^-1 sum_i mu_i q_i (3,) m/s^2, which equals ddP_L + g e3 (design §2, eq. 6)."""
    s_inv = inverse_sym3(inertia_matrix(q, m_uav, m_payload))
    b = np.empty(3)
    for r in range(3):
        b[r] = mu[0] * q[0, r] + mu[1] * q[1, r]
    return matvec3(s_inv, b)


@njit(cache=True, error_model="numpy")
def payload_acceleration(q, w, u, m_uav, length, m_payload, g):
    """ddP_L (3,) m/s^2 for thrusts u (2, 3) N, no disturbance."""
    acc = specific_cable_force(q, tension_scalars(q, w, u, m_uav, length), m_uav, m_payload)
    acc[2] -= g
    return acc


@njit(cache=True)
def model_tensions(q, mu, h, m_uav):
    """T_i = mu_i - m_i q_i.h (2,) N: paper eq. 5 with ``h = ddP_L + g e3``."""
    t = np.empty(2)
    for i in range(2):
        t[i] = mu[i] - m_uav[i] * dot3(q[i], h)
    return t


@njit(cache=True)
def cable_angular_acceleration(q, u, h, m_uav, length):
    """dw_i = q_i x (u_i - m_i h) / (m_i L_i) (2, 3) rad/s^2, ``h = ddP_L + g e3``."""
    dw = np.empty((2, 3))
    for i in range(2):
        m = m_uav[i]
        ml = m * length[i]
        f0 = u[i, 0] - m * h[0]
        f1 = u[i, 1] - m * h[1]
        f2 = u[i, 2] - m * h[2]
        dw[i, 0] = (q[i, 1] * f2 - q[i, 2] * f1) / ml
        dw[i, 1] = (q[i, 2] * f0 - q[i, 0] * f2) / ml
        dw[i, 2] = (q[i, 0] * f1 - q[i, 1] * f0) / ml
    return dw


# ---------------------------------------------------------------------------- affine maps in u
@njit(cache=True, error_model="numpy")
def payload_acceleration_affine(q, w, m_uav, length, m_payload, g):
    """(M (3, 6), c (3,)) with ddP_L = M @ u.ravel() + c, M = [S^-1 q_1 q_1^T, S^-1 q_2 q_2^T]."""
    si = inverse_sym3(inertia_matrix(q, m_uav, m_payload))
    cent = np.empty(2)
    for i in range(2):
        cent[i] = m_uav[i] * length[i] * (w[i, 0] ** 2 + w[i, 1] ** 2 + w[i, 2] ** 2)
    sq = np.zeros((2, 3))  # S^-1 q_i
    for i in range(2):
        for j in range(3):
            for k in range(3):
                sq[i, j] += si[j, k] * q[i, k]
    mm = np.zeros((3, 6))
    for i in range(2):
        for j in range(3):
            for k in range(3):
                mm[j, 3 * i + k] = sq[i, j] * q[i, k]
    c = np.zeros(3)
    c[2] = -g
    for i in range(2):
        for j in range(3):
            c[j] += sq[i, j] * cent[i]
    return mm, c


@njit(cache=True)
def tension_affine(q, w, acc_m, acc_c, m_uav, length, g):
    """(A (2, 6), b (2,)) with T = A @ u.ravel() + b (N), given ddP_L = acc_m u + acc_c."""
    at = np.zeros((2, 6))
    bt = np.empty(2)
    for i in range(2):
        for k in range(3):
            at[i, 3 * i + k] += q[i, k]
        for col in range(6):
            acc = 0.0
            for j in range(3):
                acc += q[i, j] * acc_m[j, col]
            at[i, col] -= m_uav[i] * acc
        qc = q[i, 0] * acc_c[0] + q[i, 1] * acc_c[1] + q[i, 2] * acc_c[2]
        cent = m_uav[i] * length[i] * (w[i, 0] ** 2 + w[i, 1] ** 2 + w[i, 2] ** 2)
        bt[i] = -m_uav[i] * g * q[i, 2] - m_uav[i] * qc + cent
    return at, bt


# ------------------------------------------------------------------ formation (design §5.4)
@njit(cache=True, inline="always")
def _formation_axis(acc, g, min_force):
    """(status, b = h/|h|, |h|) with h = acc + g e3 (the direction of F_ref = m_L h)."""
    h = np.empty(3)
    h[0] = acc[0]
    h[1] = acc[1]
    h[2] = acc[2] + g
    n = math.sqrt(dot3(h, h))
    if not n >= min_force:
        return _F_FREE_FALL, h, n
    b = h / n
    if not 1.0 + b[2] > ANTIPODAL_TOL:
        return _F_ANTIPODAL, b, n
    return _F_OK, b, n


@njit(cache=True, error_model="numpy")
def formation(acc, jerk, snap, q_hover, g, min_force):
    """Quasi-static formation (design §5.4) and its first two time derivatives.

    The hover formation ``q_hover`` (2, 3) is rotated by the minimal rotation taking e3 to
    ``b = h / |h|``, ``h = acc + g e3`` (F_ref / m_L), by Rodrigues' formula about
    ``k = e3 x b`` (``R v = c v + k x v + (k.v) k / (1 + c)``, ``c = b_z``); ``jerk`` and
    ``snap`` (3,) give the derivatives of ``h`` and, by the quotient rule, of ``b``.

    Args:
        acc, jerk, snap: (3,) payload reference acceleration (m/s^2), jerk, snap.
        q_hover: (2, 3) hover cable directions.
        g: gravity (m/s^2).
        min_force: smallest admissible ``|h|`` (m/s^2); below it ``FREE_FALL``.

    Returns:
        (status (int, ``FormationStatus``), q_ref, dq_ref, ddq_ref (2, 3) each, 1/s^k);
        the arrays are undefined unless status is OK.
    """
    q_ref = np.empty((2, 3))
    dq_ref = np.empty((2, 3))
    ddq_ref = np.empty((2, 3))
    for j in range(3):
        if not (math.isfinite(acc[j]) and math.isfinite(jerk[j]) and math.isfinite(snap[j])):
            return _F_NOT_FINITE, q_ref, dq_ref, ddq_ref
    status, b, n = _formation_axis(acc, g, min_force)
    if status != _F_OK:
        return status, q_ref, dq_ref, ddq_ref
    dn = dot3(b, jerk)
    db = (jerk - dn * b) / n
    ddn = dot3(db, jerk) + dot3(b, snap)
    ddb = (snap - ddn * b - 2.0 * dn * db) / n
    c = b[2]
    dc = db[2]
    ddc = ddb[2]
    r = 1.0 / (1.0 + c)
    dr = -dc * r * r
    ddr = -ddc * r * r + 2.0 * dc * dc * r * r * r
    # k = e3 x b and its derivatives (linear in b)
    k = np.array([-b[1], b[0], 0.0])
    dk = np.array([-db[1], db[0], 0.0])
    ddk = np.array([-ddb[1], ddb[0], 0.0])
    for i in range(2):
        qs = q_hover[i]
        s = dot3(k, qs)
        ds = dot3(dk, qs)
        dds = dot3(ddk, qs)
        kxq = cross3(k, qs)
        dkxq = cross3(dk, qs)
        ddkxq = cross3(ddk, qs)
        sr = s * r
        dsr = ds * r + s * dr
        ddsr = dds * r + 2.0 * ds * dr + s * ddr
        for j in range(3):
            q_ref[i, j] = c * qs[j] + kxq[j] + sr * k[j]
            dq_ref[i, j] = dc * qs[j] + dkxq[j] + dsr * k[j] + sr * dk[j]
            ddq_ref[i, j] = (ddc * qs[j] + ddkxq[j] + ddsr * k[j] + 2.0 * dsr * dk[j]
                             + sr * ddk[j])
    return _F_OK, q_ref, dq_ref, ddq_ref


@njit(cache=True, error_model="numpy")
def formation_directions(acc, q_hover, g, min_force):
    """(status, q_ref (2, 3)): the zeroth order of ``formation`` (same arithmetic)."""
    q_ref = np.empty((2, 3))
    for j in range(3):
        if not math.isfinite(acc[j]):
            return _F_NOT_FINITE, q_ref
    status, b, n = _formation_axis(acc, g, min_force)
    if status != _F_OK:
        return status, q_ref
    c = b[2]
    r = 1.0 / (1.0 + c)
    k = np.array([-b[1], b[0], 0.0])
    for i in range(2):
        qs = q_hover[i]
        kxq = cross3(k, qs)
        sr = dot3(k, qs) * r
        for j in range(3):
            q_ref[i, j] = c * qs[j] + kxq[j] + sr * k[j]
    return _F_OK, q_ref


# ---------------------------------------------------------------------------- limits
@njit(cache=True)
def thrust_and_tilt(u_i):
    """(|u_i| (N), angle(u_i, e3) (deg)) of one thrust vector (3,)."""
    h = math.sqrt(u_i[0] * u_i[0] + u_i[1] * u_i[1])
    mag = math.sqrt(h * h + u_i[2] * u_i[2])
    return mag, math.degrees(math.atan2(h, u_i[2]))


@njit(cache=True, inline="always")
def band_violation(x, lo, hi):
    """Distance of x outside [lo, hi] (>= 0, in x's unit); hi may be inf."""
    return max(lo - x, 0.0) + max(x - hi, 0.0)


@njit(cache=True)
def angle_from_cos_deg(cos_value):
    """acos of a cosine clipped into [-1, 1], in degrees (e.g. angle(q_i, e3) from q_iz)."""
    c = cos_value
    if c > 1.0:
        c = 1.0
    elif c < -1.0:
        c = -1.0
    return math.degrees(math.acos(c))
