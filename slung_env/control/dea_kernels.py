"""Compiled (numba) kernels of the DEA nominal controller (SPEC.md section 5).

Everything here is closed-form: the Lie derivatives of the outputs along the
extended state (P_L, dP_L, q_i, w_i, mu_i, dmu_i) are obtained by differentiating
``S h = sum_i mu_i q_i`` (``h = ddP_L + g e3``) twice in time, reusing ``S^-1``:

    dq_i   = w_i x q_i
    h      = S^-1 b,                 b  = sum_i mu_i q_i
    dP_L^(3) = dh = S^-1 (db - dS h),  db = sum_i (dmu_i q_i + mu_i dq_i)
    ddq_i  = ddq0_i + u_perp_i / (m_i L_i),
             ddq0_i = -(I - q_i q_i^T) h / L_i - |dq_i|^2 q_i
    dP_L^(4) = ddh = S^-1 (ddb - ddS h - 2 dS dh)
           = snap0 + S^-1 sum_i [q_i nu_i + T_i delta_i - m_i q_i (h . delta_i)],
             delta_i = u_perp_i / (m_i L_i),  T_i = mu_i - m_i q_i . h  (model tension)

so the decoupling matrix is exact and needs no symbolic expansion (tests check
it against sympy and against numerical derivatives of the model). With the outputs
(P_L, q_2x, q_2y, q_1x) it is block triangular and ``_solve_square`` inverts it by
elimination: u_perp_2 from the two q_2 rows, the x part of u_perp_1 from the q_1x row,
then (nu_1, nu_2, the remaining u_perp_1 component) from a 3x3 system with columns
(q_1, q_2, n_1) solved by cross products. The formation
reference (SPEC 5.4: hover formation rotated by the minimal rotation taking e3
to F_ref / |F_ref|) and its first two derivatives are also closed form.

The kernels take flat float arrays (layout constants below) and return a status
code instead of raising, so the caller can map codes to typed errors/messages.
``error_model="numpy"`` makes a division by zero produce inf/nan (flagged by the
status) instead of raising inside the control loop.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = [
    "STATUS_OK",
    "STATUS_NONFINITE_POS",
    "STATUS_NONFINITE_VEL",
    "STATUS_NONFINITE_Q",
    "STATUS_NONFINITE_W",
    "STATUS_NONFINITE_REF",
    "STATUS_NONFINITE_EXT",
    "STATUS_ZERO_Q",
    "STATUS_NONFINITE_ROT",
    "STATUS_NONFINITE_ROTOR",
    "STATUS_CABLE1_HORIZONTAL",
    "STATUS_CABLE2_HORIZONTAL",
    "STATUS_COLLINEAR",
    "STATUS_DECOUPLING",
    "STATUS_TENSION1",
    "STATUS_FORMATION",
    "STATUS_NONFINITE_RESULT",
    "CONST",
    "CONST_SIZE",
    "OUT",
    "OUT_SIZE",
    "pack_constants",
    "dea_law",
    "dea_law_pinv",
    "decoupling_system",
    "lie_derivatives",
    "formation",
    "static_extension",
]

# Status codes. 1..7: invalid input (the caller raises ValueError); >= 20: singular
# configuration (the caller falls back, ok=False).
STATUS_OK = 0
STATUS_NONFINITE_POS = 1
STATUS_NONFINITE_VEL = 2
STATUS_NONFINITE_Q = 3
STATUS_NONFINITE_W = 4
STATUS_NONFINITE_REF = 5
STATUS_NONFINITE_EXT = 6
STATUS_ZERO_Q = 7
STATUS_NONFINITE_ROT = 8
STATUS_NONFINITE_ROTOR = 9
STATUS_CABLE1_HORIZONTAL = 20
STATUS_CABLE2_HORIZONTAL = 21
STATUS_COLLINEAR = 22
STATUS_DECOUPLING = 23
STATUS_TENSION1 = 24
STATUS_FORMATION = 25
STATUS_NONFINITE_RESULT = 26

class _Layout:
    """Named slices of a flat float64 vector."""

    def __init__(self, fields: list[tuple[str, int]]) -> None:
        start = 0
        self.slices: dict[str, slice] = {}
        for name, n in fields:
            self.slices[name] = slice(start, start + n)
            setattr(self, name, start)
            start += n
        self.size = start


# The kernel output vector (a fresh array per call).
OUT = _Layout([
    ("u", 6),            # (2,3) thrust vectors u_i (N)
    ("ext_next", 7),     # [mu_1, mu_2, dmu_1, dmu_2, ie_x, ie_y, ie_z] after one period
    ("ext", 7),          # the controller state used in this evaluation
    ("nu", 2),           # virtual inputs ddmu_i (N/s^2)
    ("u_perp", 6),       # (2,3) perpendicular thrust components (N)
    ("thrust_rate", 6),  # (2,3) d u_i / dt along the closed-loop model flow (N/s), see dea_law
    ("z", 18),           # error chain: x, y, z (4 derivatives each), q2x, q2y, q1x (2 each)
    ("ie", 3),           # integral of the payload position error (m s); right after z
    ("tension", 2),      # model tensions T_i = mu_i - m_i q_i.h (N)
    ("margins", 5),      # [q1z, q2z, |q1 x q2|, |det[q1,q2,n1]|, T1]
    ("q_ref", 6),        # (2,3) formation reference and its derivatives
    ("dq_ref", 6),
    ("ddq_ref", 6),
])
OUT_SIZE = OUT.size

# The constant vector: physics, singularity thresholds, hover formation, gains.
#   phys = [m_1, m_2, m_L, L_1, L_2, g]
#   lim  = [min q_i.e3, min |q_1 x q_2|, min |det[q_1, q_2, n_1]|, min T_1 (N), min |h_ref|]
#   kp   = (3,5) payload gains [k_I, k_0..k_3] per axis (k_I = 0: no integral action)
#   kq   = (3,2) [c_0, c_1] for q_2x, q_2y, q_1x
CONST = _Layout([("phys", 6), ("lim", 5), ("q_hover", 6), ("kp", 15), ("kq", 6)])
CONST_SIZE = CONST.size
_PH = CONST.phys
_LI = CONST.lim
_QH = CONST.q_hover
_KP = CONST.kp
_KQ = CONST.kq

_U = OUT.u
_EXTN = OUT.ext_next
_EXT = OUT.ext
_NU = OUT.nu
_UP = OUT.u_perp
_DU = OUT.thrust_rate
_Z = OUT.z
_IE = OUT.ie
_T = OUT.tension
_MG = OUT.margins
_QR = OUT.q_ref
_DQR = OUT.dq_ref
_DDQR = OUT.ddq_ref


def pack_constants(phys, lim, q_hover, kp, kq) -> np.ndarray:
    """The constant vector of the kernels (layout ``CONST``)."""
    parts = [np.asarray(x, dtype=np.float64).ravel() for x in (phys, lim, q_hover, kp, kq)]
    c = np.ascontiguousarray(np.concatenate(parts))
    if c.size != CONST_SIZE:
        raise ValueError(f"constant vector must have {CONST_SIZE} entries; got {c.size}")
    return c


# ---------------------------------------------------------------------------- small linear algebra
@njit(cache=True, inline="always")
def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@njit(cache=True)
def _cross(a, b):
    out = np.empty(3)
    out[0] = a[1] * b[2] - a[2] * b[1]
    out[1] = a[2] * b[0] - a[0] * b[2]
    out[2] = a[0] * b[1] - a[1] * b[0]
    return out


@njit(cache=True)
def _matvec(m, v):
    out = np.empty(3)
    for r in range(3):
        out[r] = m[r, 0] * v[0] + m[r, 1] * v[1] + m[r, 2] * v[2]
    return out


@njit(cache=True, error_model="numpy")
def _inv_sym3(s):
    """Inverse of a symmetric 3x3 matrix by its adjugate."""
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


@njit(cache=True)
def _all_finite(x):
    for v in x.flat:
        if not math.isfinite(v):
            return False
    return True


# ---------------------------------------------------------------------------- formation reference
@njit(cache=True, error_model="numpy")
def formation(acc, jerk, snap, q_hover, g, min_h):
    """Quasi-static formation (SPEC 5.4) and its first two time derivatives.

    The hover formation ``q_hover`` (2,3) is rotated by the minimal rotation taking
    e3 to ``b = h/|h|``, ``h = a_ref + g e3`` (F_ref / m_L); ``dh``, ``ddh`` are the
    reference jerk and snap.

    Returns:
        (ok, q_ref (2,3), dq_ref (2,3), ddq_ref (2,3)); ok is False when |h| < min_h
        or b is within 1e-6 of -e3 (rotation undefined).
    """
    h = np.empty(3)
    h[0] = acc[0]
    h[1] = acc[1]
    h[2] = acc[2] + g
    n = math.sqrt(_dot(h, h))
    q_ref = np.empty((2, 3))
    dq_ref = np.empty((2, 3))
    ddq_ref = np.empty((2, 3))
    if not n >= min_h:
        return False, q_ref, dq_ref, ddq_ref
    b = h / n
    dn = _dot(b, jerk)
    db = (jerk - dn * b) / n
    ddn = _dot(db, jerk) + _dot(b, snap)
    ddb = (snap - ddn * b - 2.0 * dn * db) / n
    c = b[2]
    if not 1.0 + c > 1e-6:
        return False, q_ref, dq_ref, ddq_ref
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
        s = _dot(k, qs)
        ds = _dot(dk, qs)
        dds = _dot(ddk, qs)
        kxq = _cross(k, qs)
        dkxq = _cross(dk, qs)
        ddkxq = _cross(ddk, qs)
        sr = s * r
        dsr = ds * r + s * dr
        ddsr = dds * r + 2.0 * ds * dr + s * ddr
        for j in range(3):
            q_ref[i, j] = c * qs[j] + kxq[j] + sr * k[j]
            dq_ref[i, j] = dc * qs[j] + dkxq[j] + dsr * k[j] + sr * dk[j]
            ddq_ref[i, j] = (ddc * qs[j] + ddkxq[j] + ddsr * k[j] + 2.0 * dsr * dk[j]
                             + sr * ddk[j])
    return True, q_ref, dq_ref, ddq_ref


# ---------------------------------------------------------------------------- model terms
@njit(cache=True, error_model="numpy")
def _model_terms(q, dq, mu, dmu, phys):
    """Drift terms along the extended state.

    Returns (S, S^-1, h, dh, ddq0 (2,3), T (2,), snap0).
    """
    m_l = phys[2]
    s_mat = np.zeros((3, 3))
    for r in range(3):
        s_mat[r, r] = m_l
    for i in range(2):
        m = phys[i]
        for r in range(3):
            for c in range(3):
                s_mat[r, c] += m * q[i, r] * q[i, c]
    s_inv = _inv_sym3(s_mat)
    bvec = mu[0] * q[0] + mu[1] * q[1]
    h = _matvec(s_inv, bvec)
    qh = np.empty(2)
    dqh = np.empty(2)
    tension = np.empty(2)
    ds_h = np.zeros(3)
    db = np.zeros(3)
    for i in range(2):
        m = phys[i]
        qh[i] = _dot(q[i], h)
        dqh[i] = _dot(dq[i], h)
        tension[i] = mu[i] - m * qh[i]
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
    s_mat, s_inv, h, dh, ddq0, tension, snap0 = _model_terms(q, dq, mu, dmu, phys)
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


# ---------------------------------------------------------------------------- the control law
@njit(cache=True, error_model="numpy")
def _prepare(pos, vel, q_in, w_in, ext, ref, form, use_form, consts, out):
    """Validate inputs, build the formation, model terms, errors and virtual outputs.

    Writes ext, z, tension, margins and the formation into ``out``. Returns (status, q, w, dq,
    S, h, ddq0, T, snap0, v (6,)) with v = [v_P (3); v_q2x; v_q2y; v_q1x] the commanded
    highest output derivatives (y_ref^(r) + K_e z), and the status of the first problem found
    (the returned terms are still computed where possible).
    """
    q = np.empty((2, 3))
    w = np.empty((2, 3))
    dq = np.empty((2, 3))
    v = np.empty(6)
    status = STATUS_OK
    if not _all_finite(pos):
        status = STATUS_NONFINITE_POS
    elif not _all_finite(vel):
        status = STATUS_NONFINITE_VEL
    elif not _all_finite(q_in):
        status = STATUS_NONFINITE_Q
    elif not _all_finite(w_in):
        status = STATUS_NONFINITE_W
    elif not _all_finite(ref):
        status = STATUS_NONFINITE_REF
    elif ext.shape[0] != 7 or not _all_finite(ext):
        status = STATUS_NONFINITE_EXT
    if status == STATUS_OK:
        for i in range(2):
            nq = math.sqrt(_dot(q_in[i], q_in[i]))
            if not nq > 1e-9:
                status = STATUS_ZERO_Q
                break
            q[i] = q_in[i] / nq
    if status != STATUS_OK:
        return (status, q, w, dq, np.zeros((3, 3)), np.zeros(3), np.zeros((2, 3)), np.zeros(2),
                np.zeros(3), v)
    for i in range(2):
        # keep only the tangent part of w (w . q = 0 on the cable manifold)
        w[i] = w_in[i] - _dot(w_in[i], q[i]) * q[i]
        dq[i] = _cross(w[i], q[i])
    phys = consts[_PH:_PH + 6]
    lim = consts[_LI:_LI + 5]
    kp = consts[_KP:_KP + 15].reshape(3, 5)
    kq = consts[_KQ:_KQ + 6].reshape(3, 2)
    mu = ext[0:2]
    dmu = ext[2:4]
    for j in range(7):
        out[_EXT + j] = ext[j]

    # formation reference (computed here unless given in ``form``)
    if use_form:
        f_ok = _all_finite(form)
        q_ref = form[0].copy()
        dq_ref = form[1].copy()
        ddq_ref = form[2].copy()
    else:
        f_ok, q_ref, dq_ref, ddq_ref = formation(
            ref[2], ref[3], ref[4], consts[_QH:_QH + 6].reshape(2, 3), phys[5], lim[4])
    if not f_ok:
        status = STATUS_FORMATION
        q_ref[:] = consts[_QH:_QH + 6].reshape(2, 3)
        dq_ref[:] = 0.0
        ddq_ref[:] = 0.0
    for i in range(2):
        for j in range(3):
            out[_QR + 3 * i + j] = q_ref[i, j]
            out[_DQR + 3 * i + j] = dq_ref[i, j]
            out[_DDQR + 3 * i + j] = ddq_ref[i, j]

    s_mat, s_inv, h, dh, ddq0, tension, snap0 = _model_terms(q, dq, mu, dmu, phys)
    out[_T] = tension[0]
    out[_T + 1] = tension[1]

    # singularity margins
    c12 = _cross(q[0], q[1])
    sep = math.sqrt(_dot(c12, c12))
    sigma = math.sqrt(q[0, 1] * q[0, 1] + q[0, 2] * q[0, 2])  # |e_x x q_1|
    det = (-q[0, 2] * c12[1] + q[0, 1] * c12[2]) / sigma  # n_1 . (q_1 x q_2)
    out[_MG] = q[0, 2]
    out[_MG + 1] = q[1, 2]
    out[_MG + 2] = sep
    out[_MG + 3] = abs(det)
    out[_MG + 4] = tension[0]
    if status == STATUS_OK:
        if not q[0, 2] >= lim[0]:
            status = STATUS_CABLE1_HORIZONTAL
        elif not q[1, 2] >= lim[0]:
            status = STATUS_CABLE2_HORIZONTAL
        elif not sep >= lim[1]:
            status = STATUS_COLLINEAR
        elif not abs(det) >= lim[2]:
            status = STATUS_DECOUPLING
        elif not tension[0] >= lim[3]:
            status = STATUS_TENSION1

    # errors e = y_ref - y and their derivatives; v = y_ref^(r) + K_e z
    g = phys[5]
    for ax in range(3):
        e0 = ref[0, ax] - pos[ax]
        e1 = ref[1, ax] - vel[ax]
        acc = h[ax] - g if ax == 2 else h[ax]
        e2 = ref[2, ax] - acc
        e3 = ref[3, ax] - dh[ax]
        out[_Z + 4 * ax] = e0
        out[_Z + 4 * ax + 1] = e1
        out[_Z + 4 * ax + 2] = e2
        out[_Z + 4 * ax + 3] = e3
        out[_IE + ax] = ext[4 + ax]
        v[ax] = (ref[4, ax] + kp[ax, 0] * ext[4 + ax] + kp[ax, 1] * e0 + kp[ax, 2] * e1
                 + kp[ax, 3] * e2 + kp[ax, 4] * e3)
    # cable outputs: (cable index, component) = (1, x), (1, y), (0, x)
    for k in range(3):
        ci = 1 if k < 2 else 0
        comp = k if k < 2 else 0
        e0 = q_ref[ci, comp] - q[ci, comp]
        e1 = dq_ref[ci, comp] - dq[ci, comp]
        out[_Z + 12 + 2 * k] = e0
        out[_Z + 12 + 2 * k + 1] = e1
        v[3 + k] = ddq_ref[ci, comp] + kq[k, 0] * e0 + kq[k, 1] * e1
    return status, q, w, dq, s_mat, h, ddq0, tension, snap0, v


@njit(cache=True, error_model="numpy")
def _finish(q, w, ext, nu, u_perp, phys, dt, out):
    """Write u_i = (mu_i - m_i L_i |w_i|^2) q_i + u_perp_i, nu, u_perp and the advanced
    extension state (exact for nu held over dt) into ``out``."""
    for i in range(2):
        ml = phys[i] * phys[3 + i]
        mu = ext[i]
        dmu = ext[2 + i]
        u_par = mu - ml * _dot(w[i], w[i])
        for j in range(3):
            out[_U + 3 * i + j] = u_par * q[i, j] + u_perp[i, j]
            out[_UP + 3 * i + j] = u_perp[i, j]
        out[_NU + i] = nu[i]
        out[_EXTN + i] = mu + dt * dmu + 0.5 * dt * dt * nu[i]
        out[_EXTN + 2 + i] = dmu + dt * nu[i]
    for ax in range(3):
        out[_EXTN + 4 + ax] = ext[4 + ax] + dt * out[_Z + 4 * ax]
    if not _all_finite(out[:_DU]):
        return STATUS_NONFINITE_RESULT
    return STATUS_OK


@njit(cache=True, error_model="numpy")
def _solve_square(q, s_mat, h, ddq0, tension, snap0, v, phys):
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
def _tangent_basis(qi):
    """Orthonormal tangent basis (t1, t2) of the unit vector qi: t1 = unit(e_x x qi)."""
    sigma = math.sqrt(qi[1] * qi[1] + qi[2] * qi[2])
    t1 = np.array([0.0, -qi[2] / sigma, qi[1] / sigma])
    t2 = _cross(qi, t1)
    return t1, t2


@njit(cache=True, error_model="numpy")
def decoupling_system(q, w, mu, dmu, phys):
    """The full 6x6 decoupling system of the outputs (P_L, q_2x, q_2y, q_1x).

    ``[d4P_L; ddq_2x; ddq_2y; ddq_1x] = A @ [nu_1, nu_2, a_1, b_1, a_2, b_2] + b`` with
    ``u_perp_i = a_i t1_i + b_i t2_i`` in the orthonormal tangent basis of ``_tangent_basis``.

    Returns:
        (A (6,6), b (6,), basis (2,2,3)) where basis[i] = (t1_i, t2_i).
    """
    dq = np.empty((2, 3))
    for i in range(2):
        dq[i] = _cross(w[i], q[i])
    s_mat, s_inv, h, dh, ddq0, tension, snap0 = _model_terms(q, dq, mu, dmu, phys)
    a_mat = np.zeros((6, 6))
    bvec = np.empty(6)
    basis = np.empty((2, 2, 3))
    for i in range(2):
        t1, t2 = _tangent_basis(q[i])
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
def _solve_pinv(q, w, ext, phys, v):
    """(nu, u_perp) from the plain pseudo-inverse of the first 5 rows (no q_1x output)."""
    a_mat, bvec, basis = decoupling_system(q, w, ext[0:2], ext[2:4], phys)
    sol = np.linalg.pinv(a_mat[:5]) @ (v[:5] - bvec[:5])
    nu = sol[:2].copy()
    u_perp = np.empty((2, 3))
    for i in range(2):
        for j in range(3):
            u_perp[i, j] = sol[2 + 2 * i] * basis[i, 0, j] + sol[3 + 2 * i] * basis[i, 1, j]
    return nu, u_perp


@njit(cache=True, error_model="numpy")
def _evaluate_square(pos, vel, q_in, w_in, ext, ref, form, use_form, consts, dt, out):
    """One evaluation of the square law into ``out``; (status, q, w, dq, h, u_perp, nu)."""
    status, q, w, dq, s_mat, h, ddq0, tension, snap0, v = _prepare(
        pos, vel, q_in, w_in, ext, ref, form, use_form, consts, out)
    if 0 < status < 20:
        return status, q, w, dq, h, np.zeros((2, 3)), np.zeros(2)
    phys = consts[_PH:_PH + 6]
    nu, u_perp = _solve_square(q, s_mat, h, ddq0, tension, snap0, v, phys)
    st2 = _finish(q, w, ext, nu, u_perp, phys, dt, out)
    return (status if status != STATUS_OK else st2), q, w, dq, h, u_perp, nu


@njit(cache=True, error_model="numpy")
def _evaluate_pinv(pos, vel, q_in, w_in, ext, ref, form, use_form, consts, dt, out):
    """As ``_evaluate_square`` with the 5x6 pseudo-inverse (compiled only when used)."""
    status, q, w, dq, s_mat, h, ddq0, tension, snap0, v = _prepare(
        pos, vel, q_in, w_in, ext, ref, form, use_form, consts, out)
    if 0 < status < 20:
        return status, q, w, dq, h, np.zeros((2, 3)), np.zeros(2)
    phys = consts[_PH:_PH + 6]
    nu, u_perp = _solve_pinv(q, w, ext, phys, v)
    st2 = _finish(q, w, ext, nu, u_perp, phys, dt, out)
    return (status if status != STATUS_OK else st2), q, w, dq, h, u_perp, nu


@njit(cache=True, error_model="numpy")
def _flow(pos, vel, q, w, ext, nu, out, rot, rotor_thrust, use_measured, phys, eps):
    """Model-predicted (pos, vel, q, w, ext) after eps (explicit Euler), driven by the
    measured thrust R_i e3 sum(rotor thrusts) when ``use_measured``, else by the command."""
    u = np.empty((2, 3))
    for i in range(2):
        if use_measured:
            f = rotor_thrust[i, 0] + rotor_thrust[i, 1] + rotor_thrust[i, 2] + rotor_thrust[i, 3]
            for j in range(3):
                u[i, j] = rot[i, j, 2] * f
        else:
            for j in range(3):
                u[i, j] = out[_U + 3 * i + j]
    dq = np.empty((2, 3))
    for i in range(2):
        dq[i] = _cross(w[i], q[i])
    s_mat = np.zeros((3, 3))
    for r in range(3):
        s_mat[r, r] = phys[2]
    bvec = np.zeros(3)
    for i in range(2):
        m = phys[i]
        mu = _dot(q[i], u[i]) + m * phys[3 + i] * _dot(w[i], w[i])
        for r in range(3):
            bvec[r] += mu * q[i, r]
            for c in range(3):
                s_mat[r, c] += m * q[i, r] * q[i, c]
    h = _matvec(_inv_sym3(s_mat), bvec)
    pos2 = pos + eps * vel
    vel2 = vel + eps * h
    vel2[2] -= eps * phys[5]
    q2 = np.empty((2, 3))
    w2 = np.empty((2, 3))
    for i in range(2):
        ml = phys[i] * phys[3 + i]
        dw = _cross(q[i], u[i] - phys[i] * h) / ml
        for j in range(3):
            q2[i, j] = q[i, j] + eps * dq[i, j]
            w2[i, j] = w[i, j] + eps * dw[j]
    ext2 = np.empty(7)
    for i in range(2):
        ext2[i] = ext[i] + eps * ext[2 + i]
        ext2[2 + i] = ext[2 + i] + eps * nu[i]
    for ax in range(3):
        ext2[4 + ax] = ext[4 + ax] + eps * out[_Z + 4 * ax]
    return pos2, vel2, q2, w2, ext2




@njit(cache=True)
def _measured_thrust_status(rot, rotor_thrust, use_measured):
    """STATUS_OK, or why the measured attitude / rotor thrusts cannot drive the rate flow."""
    if use_measured:
        if not _all_finite(rot):
            return STATUS_NONFINITE_ROT
        if not _all_finite(rotor_thrust):
            return STATUS_NONFINITE_ROTOR
    return STATUS_OK


@njit(cache=True)
def _store_thrust_rate(out, out_eps, status_eps, eps):
    """thrust_rate = (u(x + eps f) - u(x)) / eps into ``out`` (left 0 if the step failed)."""
    if status_eps == STATUS_OK:
        for j in range(6):
            out[_DU + j] = (out_eps[_U + j] - out[_U + j]) / eps


@njit(cache=True, error_model="numpy")
def dea_law(pos, vel, q_in, w_in, ext, ref, ref_eps, form, form_eps, use_form, consts, eps, dt,
            rot, rotor_thrust, use_measured):
    """One DEA evaluation.

    ``dea_law`` uses the square (6x6) decoupling with outputs P_L, q_2x, q_2y, q_1x;
    ``dea_law_pinv`` the paper's plain pseudo-inverse of the 5x6 decoupling (no q_1x: the
    load split is left to the minimum-norm solution, an unstable internal mode).

    Args:
        pos, vel: (3,) measured payload position (m) and velocity (m/s).
        q_in, w_in: (2,3) measured cable directions and angular velocities.
        ext: (7,) controller state [mu_1, mu_2, dmu_1, dmu_2] (N, N/s) and the integral of
            the payload position error [ie_x, ie_y, ie_z] (m s).
        ref, ref_eps: (5,3) payload reference (position .. snap) at t and at t + eps.
        form, form_eps: (3,2,3) [q_ref, dq_ref, ddq_ref] at t and t + eps, used instead of the
            SPEC 5.4 formation when ``use_form`` (else ignored).
        consts: constant vector (layout ``CONST``, see ``pack_constants``).
        eps: step (s) of the thrust-rate evaluation; <= 0 skips it (rate 0).
        dt: integration step (s) of the controller state; 0 gives ext_next = ext.
        rot, rotor_thrust: (2,3,3) UAV attitudes and (2,4) rotor thrusts (N); when
            ``use_measured`` the measured thrust ``R_i e3 sum(rotor thrusts)`` drives the model
            flow of the rate evaluation, else the commanded thrust does.

    Returns:
        (status, out) with ``out`` laid out as ``OUT``. ``thrust_rate`` is the derivative of
        the commanded thrust along the model flow: the law is evaluated again at the
        model-predicted state (x + eps f(x, u), ext + eps ext') and the reference at t + eps
        (a directional derivative of the model-based law; no measured signal is differenced).
    """
    out = np.zeros(OUT_SIZE)
    status = _measured_thrust_status(rot, rotor_thrust, use_measured)
    if status != STATUS_OK:
        return status, out
    status, q, w, dq, h, u_perp, nu = _evaluate_square(pos, vel, q_in, w_in, ext, ref, form,
                                                       use_form, consts, dt, out)
    if status != STATUS_OK or not eps > 0.0:
        return status, out
    pos2, vel2, q2, w2, ext2 = _flow(pos, vel, q, w, ext, nu, out, rot, rotor_thrust,
                                     use_measured, consts[_PH:_PH + 6], eps)
    out2 = np.zeros(OUT_SIZE)
    st2 = _evaluate_square(pos2, vel2, q2, w2, ext2, ref_eps, form_eps, use_form, consts, 0.0,
                           out2)[0]
    _store_thrust_rate(out, out2, st2, eps)
    return status, out


# The body repeats dea_law's with _evaluate_pinv on purpose: passing the evaluation as a
# jitted function argument was measured to stop numba caching dea_law ("uses dynamic
# globals": cached load 0.4 s -> 4.1 s), and a flag would compile both variants for everyone.
@njit(cache=True, error_model="numpy")
def dea_law_pinv(pos, vel, q_in, w_in, ext, ref, ref_eps, form, form_eps, use_form, consts,
                 eps, dt, rot, rotor_thrust, use_measured):
    """The 5x6 pseudo-inverse variant of ``dea_law`` (same arguments and output)."""
    out = np.zeros(OUT_SIZE)
    status = _measured_thrust_status(rot, rotor_thrust, use_measured)
    if status != STATUS_OK:
        return status, out
    status, q, w, dq, h, u_perp, nu = _evaluate_pinv(pos, vel, q_in, w_in, ext, ref, form,
                                                     use_form, consts, dt, out)
    if status != STATUS_OK or not eps > 0.0:
        return status, out
    pos2, vel2, q2, w2, ext2 = _flow(pos, vel, q, w, ext, nu, out, rot, rotor_thrust,
                                     use_measured, consts[_PH:_PH + 6], eps)
    out2 = np.zeros(OUT_SIZE)
    st2 = _evaluate_pinv(pos2, vel2, q2, w2, ext2, ref_eps, form_eps, use_form, consts, 0.0,
                         out2)[0]
    _store_thrust_rate(out, out2, st2, eps)
    return status, out
