"""Compiled (numba) kernels of the DEA nominal controller (design §5).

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
(P_L, q_2x, q_2y, q_1x) it is block triangular and ``solve_square`` inverts it by
elimination: u_perp_2 from the two q_2 rows, the x part of u_perp_1 from the q_1x row,
then (nu_1, nu_2, the remaining u_perp_1 component) from a 3x3 system with columns
(q_1, q_2, n_1) solved by cross products (``dea_decoupling``). The formation
reference (design §5.4) and the model terms S(q), tensions and cable accelerations come from
``slung_env.model.kernels``, the one compiled model.

The kernels take flat float arrays (layouts ``CONST`` / ``OUT`` in ``dea_layout``) and
return a ``DEAStatus`` code (as an int) instead of raising, so the caller can map codes to
typed errors/messages. ``error_model="numpy"`` makes a division by zero produce inf/nan
(flagged by the status) instead of raising inside the control loop.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from slung_env.control import dea_layout as _layout
from slung_env.control.dea_decoupling import (
    decoupling_system,
    lie_derivatives,
    model_terms,
    solve_pinv,
    solve_square,
    static_extension,
)
from slung_env.control.dea_layout import *  # noqa: F403 - the layout API, re-exported
from slung_env.control.dea_layout import (
    CONST,
    OUT,
    OUT_SIZE,
    STATUS_CABLE1_HORIZONTAL,
    STATUS_CABLE2_HORIZONTAL,
    STATUS_COLLINEAR,
    STATUS_DECOUPLING,
    STATUS_FORMATION,
    STATUS_NONFINITE_EXT,
    STATUS_NONFINITE_POS,
    STATUS_NONFINITE_Q,
    STATUS_NONFINITE_REF,
    STATUS_NONFINITE_RESULT,
    STATUS_NONFINITE_ROT,
    STATUS_NONFINITE_ROTOR,
    STATUS_NONFINITE_VEL,
    STATUS_NONFINITE_W,
    STATUS_OK,
    STATUS_TENSION1,
    STATUS_ZERO_Q,
)
from slung_env.model import kernels as _mk
from slung_env.model.kernels import all_finite as _all_finite
from slung_env.model.kernels import cross3 as _cross
from slung_env.model.kernels import dot3 as _dot

__all__ = [
    *_layout.__all__,
    "dea_law",
    "dea_law_pinv",
    "decoupling_system",
    "lie_derivatives",
    "static_extension",
]

# Offsets of the layouts' slices as module-level ints, which numba freezes as constants.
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
        f_status, q_ref, dq_ref, ddq_ref = _mk.formation(
            ref[2], ref[3], ref[4], consts[_QH:_QH + 6].reshape(2, 3), phys[5], lim[4])
        f_ok = f_status == 0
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

    s_mat, s_inv, h, dh, ddq0, tension, snap0 = model_terms(q, dq, mu, dmu, phys)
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
def _evaluate_square(pos, vel, q_in, w_in, ext, ref, form, use_form, consts, dt, out):
    """One evaluation of the square law into ``out``; (status, q, w, dq, h, u_perp, nu)."""
    status, q, w, dq, s_mat, h, ddq0, tension, snap0, v = _prepare(
        pos, vel, q_in, w_in, ext, ref, form, use_form, consts, out)
    if 0 < status < 20:
        return status, q, w, dq, h, np.zeros((2, 3)), np.zeros(2)
    phys = consts[_PH:_PH + 6]
    nu, u_perp = solve_square(q, s_mat, h, ddq0, tension, snap0, v, phys)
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
    nu, u_perp = solve_pinv(q, w, ext, phys, v)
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
    m_uav = phys[0:2]
    length = phys[3:5]
    h = _mk.specific_cable_force(q, _mk.tension_scalars(q, w, u, m_uav, length), m_uav, phys[2])
    dw = _mk.cable_angular_acceleration(q, u, h, m_uav, length)
    pos2 = pos + eps * vel
    vel2 = vel + eps * h
    vel2[2] -= eps * phys[5]
    q2 = np.empty((2, 3))
    w2 = np.empty((2, 3))
    for i in range(2):
        dq = _cross(w[i], q[i])
        for j in range(3):
            q2[i, j] = q[i, j] + eps * dq[j]
            w2[i, j] = w[i, j] + eps * dw[i, j]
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
            design §5.4 formation when ``use_form`` (else ignored).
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
# jitted function argument stops numba caching dea_law ("uses dynamic globals"), and a flag
# would compile the LAPACK pseudo-inverse into every user's kernel (docs/compiled-model.md).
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

