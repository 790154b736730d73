"""numba kernels of the QP projection: the per-cycle glue between rows and solver.

The same glue in numpy cost ~30 us per cycle in call overhead alone.
Arrays are float64 and C-contiguous unless noted; ``SafetyProjector`` owns the buffers.
"""

import math

import numba
import numpy as np

from slung_env.safety.constraints import state_rows

__all__ = ["active_set_guess", "cycle_rows", "cycle_rows_all", "daqp_bounds", "evaluate_rows",
           "fill_qp", "prepare_cycle", "sanitize_state"]


@numba.njit(cache=True)
def prepare_cycle(u, q_raw, w_raw, q, w, m_uav, length, consts, a, b, k_act, inv_scale, p,
                  s_up, s_lo, inf, skip, g, hl, hu, c, active_tol, g_nom, active_nom
                  ):  # pragma: no cover - numba
    """``cycle_rows``, then (if the inputs are usable), unless ``skip`` and every row
    holds, ``fill_qp``. Returns (code, max_r g_nom_r)."""
    code, gmax = cycle_rows(u, q_raw, w_raw, q, w, m_uav, length, consts, a, b, k_act,
                            active_tol, g_nom, active_nom)
    if code != 0 or (skip and gmax <= 0.0):
        return code, gmax
    fill_qp(a, b, u, inv_scale, p, s_up, s_lo, inf, False, g, hl, hu, c)
    return 0, gmax


@numba.njit(cache=True)
def cycle_rows(u, q_raw, w_raw, q, w, m_uav, length, consts, a, b, k_act, active_tol, g_nom,
               active_nom):  # pragma: no cover - numba
    """``sanitize_state``, then (if the inputs are usable) the state rows and the named
    rows' values at ``u`` (``g_nom`` (m,) = A u - b in N, ``active_nom`` = g_nom >=
    -active_tol: the feasible fast path's report, as ``evaluate_rows`` gives it with zero
    slack). Returns (code, max_r g_nom_r; inf if the inputs are unusable)."""
    code = sanitize_state(u, q_raw, w_raw, q, w)
    if code != 0:
        return code, np.inf
    state_rows(q, w, m_uav, length, consts, a, b, k_act)
    gmax = -np.inf
    for r in range(a.shape[0]):
        acc = -b[r]
        for k in range(6):
            acc += a[r, k] * u[k]
        g_nom[r] = acc
        active_nom[r] = acc >= -active_tol
        if acc > gmax:
            gmax = acc
    return 0, gmax


@numba.njit(cache=True)
def cycle_rows_all(u, q_raw, w_raw, run, q, w, m_uav, length, consts, a, b, k_act, active_tol,
                   g_nom, active_nom, codes, gmax):  # pragma: no cover - numba
    """``cycle_rows`` of every env k with ``run[k]``: u (N, 6), q_raw, w_raw (N, 2, 3),
    a (N, m, 6), b (N, m), g_nom / active_nom (N, m), codes / gmax (N,) out; the
    constants are shared (one nominal model), q, w (2, 3) scratch."""
    for k in range(u.shape[0]):
        if run[k]:
            codes[k], gmax[k] = cycle_rows(u[k], q_raw[k], w_raw[k], q, w, m_uav, length,
                                           consts, a[k], b[k], k_act, active_tol, g_nom[k],
                                           active_nom[k])


@numba.njit(cache=True)
def sanitize_state(u, q_raw, w_raw, q, w):  # pragma: no cover - numba
    """Copy q (normalised) and w (made perpendicular to q) into q, w.

    Returns a bit mask: 1 u non-finite, 2 q non-finite, 4 w non-finite, 8 a zero q row.
    """
    code = 0
    for k in range(6):
        if not np.isfinite(u[k]):
            code |= 1
    for i in range(2):
        for k in range(3):
            if not np.isfinite(q_raw[i, k]):
                code |= 2
            if not np.isfinite(w_raw[i, k]):
                code |= 4
    if code & 2:
        return code
    for i in range(2):
        nrm = math.sqrt(q_raw[i, 0] ** 2 + q_raw[i, 1] ** 2 + q_raw[i, 2] ** 2)
        if nrm < 1e-6:
            code |= 8
            continue
        for k in range(3):
            q[i, k] = q_raw[i, k] / nrm
        if code & 4:
            continue
        d = w_raw[i, 0] * q[i, 0] + w_raw[i, 1] * q[i, 1] + w_raw[i, 2] * q[i, 2]
        for k in range(3):
            w[i, k] = w_raw[i, k] - d * q[i, k]
    return code


@numba.njit(cache=True)
def fill_qp(a, b, u_nom, inv_scale, p, s_up, s_lo, inf, skip, g, hl, hu, c):
    """Max_r (A_r u_nom - b_r) (N); unless it is <= 0 and ``skip``, also fill the solver data.

    Solver row j bounds ``G_j x`` by the named row ``s_up[j]`` from above and ``s_lo[j]``
    from below (-1: none); G_j is the upper row's normal (minus the lower row's if only a
    lower bound exists). Slack columns of ``g`` are left untouched.
    """  # pragma: no cover - numba
    gmax = -np.inf
    for r in range(a.shape[0]):
        acc = -b[r]
        for k in range(6):
            acc += a[r, k] * u_nom[k]
        if acc > gmax:
            gmax = acc
    if skip and gmax <= 0.0:
        return gmax
    for j in range(s_up.size):
        up, lo = s_up[j], s_lo[j]
        if up >= 0:
            for k in range(6):
                g[j, k] = a[up, k]
            hu[j] = b[up] * inv_scale
        else:
            for k in range(6):
                g[j, k] = -a[lo, k]
            hu[j] = inf
        hl[j] = -b[lo] * inv_scale if lo >= 0 else -inf
    for k in range(6):
        acc = 0.0
        for col in range(6):
            acc += p[k, col] * u_nom[col] * inv_scale
        c[k] = -acc
    return gmax


@numba.njit(cache=True)
def evaluate_rows(a, b, u, u_nom, x, z_l, z_u, signed, use_slack, rows, hard, nmap,
                  soft_rows, cst, g, mu, active, slack):  # pragma: no cover - numba
    """Fill g, mu, active (m,) and slack (n_soft,) for the named rows at ``u`` (6,) N.

    ``nmap`` (3, m): solver row, side (+1 upper / -1 lower) and slack variable (-1: none)
    of each named row; ``cst`` = (scale N, dual scale N, active tolerance N). Returns
    (max hard violation over ``rows`` (inf if x is not finite), max hard violation over all
    rows clipped at 0, |u - u_nom|), all in N.
    """
    scale, dual_scale, active_tol = cst[0], cst[1], cst[2]
    for k in range(x.size):
        if not np.isfinite(x[k]):
            return np.inf, np.inf, np.inf
    m = a.shape[0]
    viol_rows = -np.inf
    viol_all = 0.0
    j_soft = 0
    for r in range(m):
        acc = -b[r]
        for k in range(6):
            acc += a[r, k] * u[k]
        g[r] = acc
        j, side, sv = nmap[0, r], nmap[1, r], nmap[2, r]
        s_r = 0.0
        if sv >= 0 and use_slack:
            s_r = max(side * x[sv] * scale, 0.0) + 0.0  # + 0.0 turns -0.0 into 0.0
        if j_soft < soft_rows.size and soft_rows[j_soft] == r:
            slack[j_soft] = s_r
            j_soft += 1
        z = 0.0
        if rows[r]:
            if signed:
                z = side * z_u[j]
            elif side > 0:
                z = z_u[j]
            else:
                z = z_l[j]
        mu[r] = z * dual_scale if (np.isfinite(z) and z > 0.0) else 0.0
        active[r] = acc - s_r >= -active_tol
        if hard[r]:
            if acc > viol_all:
                viol_all = acc
            if rows[r] and acc > viol_rows:
                viol_rows = acc
    d = 0.0
    for k in range(6):
        d += (u[k] - u_nom[k]) ** 2
    return viol_rows, viol_all, math.sqrt(d)


@numba.njit(cache=True)
def active_set_guess(g, hl, hu, x, z_l, z_u, sense):  # pragma: no cover - numba
    """daqp working-set flags (1 upper active, 3 lower active, 0 inactive) from an
    interior-point answer: a bound is guessed active when its multiplier exceeds its slack
    (z -> z* > 0 and slack -> 0 on active rows, the reverse on inactive ones)."""
    ms, n = g.shape
    for j in range(ms):
        gx = 0.0
        for k in range(n):
            gx += g[j, k] * x[k]
        sense[j] = 0
        if np.isfinite(hu[j]) and z_u[j] > hu[j] - gx:
            sense[j] = 1
        elif np.isfinite(hl[j]) and z_l[j] > gx - hl[j]:
            sense[j] = 3


@numba.njit(cache=True)
def daqp_bounds(h_l, h_u, inf, bl, bu):  # pragma: no cover - numba
    """bl, bu = h_l, h_u with infinite entries replaced by +-``inf`` (daqp's infinity);
    two numpy ufunc calls cost ~2 us per cycle, this ~0.4 us."""
    for j in range(h_u.size):
        bu[j] = min(h_u[j], inf)
        bl[j] = max(h_l[j], -inf)
