"""Independent reference for the safety-QP tests.

Everything state-dependent is rebuilt here from ``PayloadLayerModel`` (tension_affine, and
the forward functions payload_acceleration / cable_angular_acceleration /
cable_direction_acceleration for the CBF rows), never from the projector's numba kernel.
Only the constant thrust polyhedron is shared; its geometry is tested on its own.
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import strategies as st
from scipy.optimize import linprog, nnls

from slung_env.model import PayloadLayerModel, SystemParams
from slung_env.safety import ProjectionConfig, ThrustPolyhedron

E3 = np.array([0.0, 0.0, 1.0])


def unit_from_angles(theta_deg: float, phi_deg: float) -> np.ndarray:
    """Unit vector at polar angle theta from +z and azimuth phi (deg)."""
    th, ph = math.radians(theta_deg), math.radians(phi_deg)
    return np.array([math.sin(th) * math.cos(ph), math.sin(th) * math.sin(ph), math.cos(th)])


def perpendicular(q: np.ndarray, psi_deg: float, magnitude: float) -> np.ndarray:
    """A vector of the given magnitude perpendicular to unit q, at angle psi in its plane."""
    ref = np.array([1.0, 0.0, 0.0]) if abs(q[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e1 = np.cross(q, ref)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(q, e1)
    psi = math.radians(psi_deg)
    return magnitude * (math.cos(psi) * e1 + math.sin(psi) * e2)


@st.composite
def taut_states(draw, theta_range=(10.0, 80.0), w_max=2.0):
    """(q (2, 3), w (2, 3)): cable angles in and around the [20, 70] deg band, |w_i| <= w_max."""
    q = np.empty((2, 3))
    w = np.empty((2, 3))
    phi0 = draw(st.floats(0.0, 360.0))
    opposite = draw(st.booleans())  # formation-like (cables on opposite sides) or anything
    for i in range(2):
        theta = draw(st.floats(*theta_range))
        phi = (phi0 + 180.0 * i + draw(st.floats(-40.0, 40.0)) if opposite
               else draw(st.floats(0.0, 360.0)))
        q[i] = unit_from_angles(theta, phi)
        w[i] = perpendicular(q[i], draw(st.floats(0.0, 360.0)), draw(st.floats(0.0, w_max)))
    return q, w


@st.composite
def commands(draw, params: SystemParams):
    """(6,) proposed thrusts of all sizes: hover plus perturbations from 1e-2 to ~3e2 N."""
    hover = params.hover_thrusts_w().ravel()
    direction = np.array(draw(st.lists(st.floats(-1.0, 1.0), min_size=6, max_size=6)))
    scale = 10.0 ** draw(st.floats(-2.0, 2.5))
    if draw(st.integers(0, 4)) == 0:  # raw random vector, e.g. an untrained policy
        return direction * 60.0
    return hover + scale * direction


def tension_map(params: SystemParams, q, w):
    """(A_T (2, 6), b_T (2,)) with T = A_T u + b_T, from the model."""
    return PayloadLayerModel(params).tension_affine(q, w)


def tensions(params: SystemParams, q, w, u) -> np.ndarray:
    """(2,) tensions (N) through the model's forward functions (not the affine map)."""
    model = PayloadLayerModel(params)
    u = np.asarray(u, dtype=float).reshape(2, 3)
    return model.tensions(q, w, u, model.payload_acceleration(q, w, u))


def cable_z_acc_map(params: SystemParams, q, w):
    """(C (2, 6), d (2,)) with ddq_i.e3 = C u + d, extracted from the model's forward maps."""
    model = PayloadLayerModel(params)

    def ddqz(u6):
        u = u6.reshape(2, 3)
        acc = model.payload_acceleration(q, w, u)
        dw = model.cable_angular_acceleration(q, w, u, acc)
        return model.cable_direction_acceleration(q, w, dw)[:, 2]

    d = ddqz(np.zeros(6))
    c = np.stack([ddqz(e) - d for e in np.eye(6)], axis=1)
    return c, d


def reference_rows(params: SystemParams, cfg: ProjectionConfig, q, w):
    """List of (name, a (6,), b, hard) force-scaled rows, same order as the projector.

    Tension rows in N of tension; ECBF rows times m_i L_i (the projector's documented scaling).
    """
    lim = params.limits
    poly = ThrustPolyhedron(lim, cfg.facets, cfg.cap_rings, cfg.cap_facets)
    rows = []
    for i in range(2):
        for k in range(poly.n_rows):
            a = np.zeros(6)
            a[3 * i:3 * i + 3] = poly.A[k]
            rows.append((f"uav{i}/{k}", a, float(poly.b[k]), True))
    at, bt = tension_map(params, q, w)
    for i in range(2):
        rows.append((f"cable{i}/tension_nonneg", -at[i], bt[i], True))
    for i in range(2):
        rows.append((f"cable{i}/tension_max", at[i], lim.tension_max_n - bt[i],
                     cfg.tension_max_hard))
    for i in range(2):
        rows.append((f"cable{i}/tension_min", -at[i], bt[i] - lim.tension_min_n, False))
    if cfg.cbf:
        c, d = cable_z_acc_map(params, q, w)
        dqz = np.cross(w, q)[:, 2]
        k0, k1 = cfg.cbf_k0_per_s2, cfg.cbf_k1_per_s
        cmax = math.cos(math.radians(lim.cable_angle_max_deg))
        cmin = math.cos(math.radians(lim.cable_angle_min_deg))
        ml = params.uav_mass_kg * params.cable_length_m
        for i in range(2):  # h = q_z - cos(theta_max): ddh + k1 dh + k0 h >= 0
            rows.append((f"cable{i}/angle_max_cbf", -c[i] * ml[i],
                         (d[i] + k1 * dqz[i] + k0 * (q[i, 2] - cmax)) * ml[i], False))
        for i in range(2):  # h = cos(theta_min) - q_z
            rows.append((f"cable{i}/angle_min_cbf", c[i] * ml[i],
                         (-d[i] - k1 * dqz[i] + k0 * (cmin - q[i, 2])) * ml[i], False))
    return rows


def stack(rows, which=None):
    sel = [r for r in rows if which is None or r[3] == which]
    a = np.array([r[1] for r in sel]).reshape(-1, 6)
    b = np.array([r[2] for r in sel])
    return a, b


def chebyshev_margin(a: np.ndarray, b: np.ndarray) -> tuple[float, np.ndarray | None]:
    """max t s.t. a_r u + t |a_r| <= b_r (t: distance in u-space, N), t capped at 1.

    Rows with no u-dependence must hold on their own (0 <= b_r). Returns (-inf, None) if
    infeasible.
    """
    nrm = np.linalg.norm(a, axis=1)
    if (b[nrm < 1e-12] < 0).any():
        return -np.inf, None
    keep = nrm >= 1e-12
    a, b, nrm = a[keep], b[keep], nrm[keep]
    c = np.zeros(7)
    c[6] = -1.0
    res = linprog(c, A_ub=np.hstack([a, nrm[:, None]]), b_ub=b,
                  bounds=[(None, None)] * 6 + [(None, 1.0)], method="highs")
    if res.status == 0:
        return -res.fun, res.x[:6]
    return -np.inf, None


def reference_qp(rows, u_nom: np.ndarray, h: np.ndarray, rho: float):
    """Solve the same QP by another algorithm: least-distance programming via NNLS.

    QP in z = [u; s] (s >= 0 imposed explicitly here): min 1/2 z'Qz + c'z s.t. G z <= g.
    With Q = L L', y = L'z + L^-1 c turns it into min |y|^2 s.t. E y <= f (E = G L^-T,
    f = g + G Q^-1 c), which Lawson & Hanson solve exactly by one NNLS. Returns
    (u (6,), s (n_soft,), objective, feasible).
    """
    ah, bh = stack(rows, True)
    as_, bs = stack(rows, False)
    ns = bs.size
    n = 6 + ns
    q = np.zeros((n, n))
    q[:6, :6] = h
    q[6:, 6:] = rho * np.eye(ns)
    c = np.concatenate([-h @ u_nom, np.zeros(ns)])
    g = np.vstack([
        np.hstack([ah, np.zeros((ah.shape[0], ns))]),
        np.hstack([as_, -np.eye(ns)]),
        np.hstack([np.zeros((ns, 6)), -np.eye(ns)]),
    ])
    gv = np.concatenate([bh, bs, np.zeros(ns)])
    # Unit-norm rows: the LDP's NNLS is only as accurate as its worst-scaled row.
    nrm = np.linalg.norm(g, axis=1)
    g, gv = g / nrm[:, None], gv / nrm
    el = np.linalg.cholesky(q)
    linv_c = np.linalg.solve(el, c)
    e = np.linalg.solve(el, g.T).T  # G L^-T
    f = gv + e @ linv_c
    # LDP  min |y|^2  s.t.  (-E) y >= -f :  NNLS on M = [(-E)^T; (-f)^T], target e_{n+1}.
    m = np.vstack([-e.T, -f[None, :]])
    rhs = np.zeros(n + 1)
    rhs[-1] = 1.0
    sol, _ = nnls(m, rhs, maxiter=50 * m.shape[1])
    r = m @ sol - rhs
    if abs(r[-1]) < 1e-12:
        return None, None, np.inf, False
    y = -r[:n] / r[-1]
    z = np.linalg.solve(el.T, y - linv_c)
    u, s = z[:6], z[6:]
    feas = bool(((g @ z - gv) * nrm).max() <= 1e-7)
    du = u - u_nom
    return u, s, float(0.5 * du @ h @ du + 0.5 * rho * s @ s), feas


def qp_objective(u, s, u_nom, h, rho) -> float:
    du = np.asarray(u).ravel() - u_nom
    return float(0.5 * du @ h @ du + 0.5 * rho * np.asarray(s) @ np.asarray(s))


def true_limit_violation(params: SystemParams, u) -> float:
    """Max violation of the *true* thrust limits (|u_i| bounds in N, tilt in rad x f_max)."""
    lim = params.limits
    u = np.asarray(u, dtype=float).reshape(2, 3)
    worst = -np.inf
    for ui in u:
        mag = float(np.linalg.norm(ui))
        tilt = math.atan2(math.hypot(ui[0], ui[1]), ui[2])
        worst = max(worst, mag - lim.thrust_max_n, lim.thrust_min_n - mag,
                    lim.thrust_min_n - ui[2],
                    (tilt - math.radians(lim.tilt_max_deg)) * lim.thrust_max_n)
    return worst
