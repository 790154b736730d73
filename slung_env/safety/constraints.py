"""Constraint rows of the payload-layer safety QP (design §6).

Every constraint is a row of ``A u <= b`` over the stacked thrust vector
``u = [u_1; u_2]`` (6,) in N, world frame, z up; equivalently ``g(x, u) = A u - b <= 0``
for the current state ``x = (q, w)``. Every row is scaled to **force units**, so that
``g_r`` is in N and all rows have norms of order one (what keeps the QP well scaled):

* thrust-polyhedron rows are unit normals: ``g_r`` is the distance (N) outside the facet;
* tension rows are the tension itself, ``T_i = A_T u + b_T`` (N);
* cable-angle ECBF rows are ``m_i L_i`` times the ECBF condition (1/s^2 -> N): a force
  on the cable-normal direction. Their norm is about sin(angle(q_i, e3)) <= 1.

The slack of a soft row is in the same units: ``T_i >= T_min - s`` with ``s`` in N of tension
(as design §6 writes it), and the ECBF slack in N of ``m_i L_i ddh``. A row is deliberately *not*
normalised to unit norm: near q_i = e3 the ECBF on ``q_i.e3`` loses its control authority
(row norm -> 0), and a unit-normalised slack would then demand an unbounded thrust change.

Row layout (fixed for a given configuration; ``k`` indexes facets, ``i`` UAV/cable 0/1):

=========================  ====  =======================================================
name                       kind  meaning
=========================  ====  =======================================================
``uav{i}/tilt{k}``         hard  facet k of the polyhedral tilt cone (N planes, apex 0)
``uav{i}/thrust_max{k}``   hard  facet k of the polyhedral cap of the ball |u_i| <= f_max
``uav{i}/thrust_min``      hard  ``u_i . e3 >= f_min`` (convex stand-in for |u_i| >= f_min)
``cable{i}/tension_nonneg`` hard ``T_i(x, u) >= 0``
``cable{i}/tension_max``   hard  ``T_i(x, u) <= T_max`` (soft if configured)
``cable{i}/tension_min``   soft  ``T_i(x, u) >= T_min - s``
``cable{i}/angle_max_cbf`` soft  ECBF keeping angle(q_i, e3) <= theta_max
``cable{i}/angle_min_cbf`` soft  ECBF keeping angle(q_i, e3) >= theta_min
=========================  ====  =======================================================

Polyhedral inner approximation of the actuator set (per UAV, constant):
    {u : angle(u, e3) <= theta, |u| <= f_max, u . e3 >= f_min}

* **Tilt cone, N facets**: N planes through the apex, ``n_k . u_h <= tan(theta) cos(pi/N)
  u_z`` with ``n_k`` at the azimuths ``(2k + 1) pi / N``: the pyramid over the regular N-gon
  inscribed in the cone's circle. Its edges lie on the true cone, so it is inside it.
  Worst-case loss: tilt ``atan(tan(theta) cos(pi/N))`` (37.8 deg of 40 at N = 8).
* **Cap of the ball |u| <= f_max, K facets per ring, R rings**: the outer faces of the hull of
  the pole ``f_max e3`` and the sphere points at polar angles ``theta j / R`` (j = 1..R) and
  azimuths ``2 pi k / K``: triangles pole-ring 1 and isosceles trapezoids between rings
  (planar by the mirror symmetry about the mid-azimuth). Inside the cone, every direction
  lies in one azimuth sector of the cap, and that sector of the sphere lies inside the
  spherical disk cut off by the sector's plane (the plane's circle passes through the
  sector's corners, and the parallel at theta meets it only there), so along every
  admissible direction the cap plane is reached at |u| <= f_max: inner approximation for
  any N, K (the tests also sample it). Worst-case loss with R = 1: 0.889 f_max at K = 4,
  0.930 at K = 8; the pole is a vertex, so vertical thrust keeps the full f_max.
* ``u . e3 >= f_min`` replaces the non-convex ``|u| >= f_min``: inside the cone it implies
  it (|u| >= u_z), and excludes only thrusts with |u| < f_min / cos(tilt) (<= 0.65 N for
  the defaults) -- no real command lives there.

Tension rows use ``T = A_T u + b_T`` (design §2, eq. 5 with eq. 6 substituted), the same map
as ``PayloadLayerModel.tension_affine``; the cable-angle rows are second-order
(exponential) CBFs on ``h = q_i.e3 - cos(theta_max)`` and ``h = cos(theta_min) - q_i.e3``:
``ddh + k1 dh + k0 h >= 0`` with ``ddh`` affine in ``u`` through
``ddq_i = dw_i x q_i - |w_i|^2 q_i``. Using ``(dw x q).e3 = dw . (q x e3)`` and
``(q x e3) . (q x v) = (e3 - q_z q) . v``:

    ddq_i.e3 = (1/(m_i L_i)) t_i . (u_i - m_i g e3 - m_i ddP_L) - |w_i|^2 q_iz,
    t_i = e3 - q_iz q_i.

The authority of these rows is |t_i| = sin(angle(q_i, e3)): near the vertical, far below the
band, the ``angle_min_cbf`` row asks for a large thrust change per unit of its violation
(with rho = 1e3, hover thrust at a 5 deg cable angle is corrected by ~29 N, into the tilt
limits; at 15 deg by ~3.6 N); at exactly 0 deg it is inert and only its slack moves.

The state-dependent rows are assembled by a numba kernel (the control loop runs them every
5 ms) from the affine maps of ``slung_env.model.kernels``; the tests check them against
``PayloadLayerModel``.
"""

from __future__ import annotations

import enum
import math
from typing import NamedTuple

import numba
import numpy as np

from slung_env.model.kernels import payload_acceleration_affine, tension_affine
from slung_env.model.params import LimitParams, SystemParams

__all__ = [
    "ConstraintGroup",
    "ConstraintRow",
    "ThrustPolyhedron",
    "PayloadConstraints",
]


class ConstraintGroup(enum.StrEnum):
    """Kinds of constraint rows."""

    TILT = "tilt"
    THRUST_MAX = "thrust_max"
    THRUST_MIN = "thrust_min"
    TENSION_NONNEG = "tension_nonneg"
    TENSION_MAX = "tension_max"
    TENSION_MIN = "tension_min"
    ANGLE_MAX_CBF = "angle_max_cbf"
    ANGLE_MIN_CBF = "angle_min_cbf"


class ConstraintRow(NamedTuple):
    """Metadata of one row of ``A u <= b``.

    Attributes:
        name: unique row name, e.g. ``"uav0/tilt3"`` or ``"cable1/tension_min"``.
        group: constraint kind.
        index: UAV / cable index (0 or 1).
        hard: True if the QP must satisfy the row exactly; False if it carries a slack.
    """

    name: str
    group: ConstraintGroup
    index: int
    hard: bool


class ThrustPolyhedron:
    """Polyhedral inner approximation of one UAV's thrust set (see module docstring).

    Args:
        limits: thrust and tilt limits (``thrust_min_n``, ``thrust_max_n``, ``tilt_max_deg``).
        facets: number N of tilt-cone facets (>= 3).
        cap_rings: number R of vertex rings on the sphere cap (>= 1).
        cap_facets: number K of cap facets per ring (>= 3); N if None.

    Attributes:
        A: (N + K R + 1, 3) unit-norm rows, order: N tilt, K R cap, 1 min-thrust.
        b: (N + K R + 1,) right-hand sides (N).
        vertices: (K R + 2, 3) apex, pole and cap ring points (N), all on the true boundary.
        tilt_inscribed_rad: half-angle of the largest circular cone inside the tilt facets.
        radius_inscribed_n: largest |u| guaranteed inside every cap plane within that cone (N).
    """

    def __init__(self, limits: LimitParams, facets: int, cap_rings: int,
                 cap_facets: int | None = None) -> None:
        cap_facets = facets if cap_facets is None else cap_facets
        for name, v in (("facets", facets), ("cap_facets", cap_facets)):
            if not (isinstance(v, (int, np.integer)) and not isinstance(v, bool) and v >= 3):
                raise ValueError(f"{name} must be an integer >= 3; got {v!r}")
        if not (isinstance(cap_rings, (int, np.integer)) and cap_rings >= 1):
            raise ValueError(f"cap_rings must be an integer >= 1; got {cap_rings!r}")
        self.facets = int(facets)
        self.cap_rings = int(cap_rings)
        self.cap_facets = int(cap_facets)
        theta = math.radians(limits.tilt_max_deg)
        f_max = float(limits.thrust_max_n)
        n, r, kc = self.facets, self.cap_rings, self.cap_facets
        phi = 2.0 * np.pi * np.arange(n) / n
        phi_c = 2.0 * np.pi * np.arange(kc) / kc
        polar = theta * np.arange(1, r + 1) / r
        rings = np.stack([  # (R, K, 3)
            f_max * np.sin(polar)[:, None] * np.cos(phi_c)[None, :],
            f_max * np.sin(polar)[:, None] * np.sin(phi_c)[None, :],
            f_max * np.cos(polar)[:, None] * np.ones(kc)[None, :],
        ], axis=-1)
        pole = np.array([0.0, 0.0, f_max])
        self.vertices = np.vstack([np.zeros(3), pole, rings.reshape(-1, 3)])

        rows, rhs = [], []
        # Tilt facets: planes through the apex and two adjacent cone edges at azimuths phi_k.
        half = np.pi / n
        for k in range(n):
            psi = phi[k] + half
            row = np.array([math.cos(psi), math.sin(psi), -math.tan(theta) * math.cos(half)])
            rows.append(row / np.linalg.norm(row))
            rhs.append(0.0)
        # Cap facets: pole fan to ring 1, then trapezoids between consecutive rings.
        for j in range(r):
            for k in range(kc):
                k1 = (k + 1) % kc
                lo_a, lo_b = rings[j, k], rings[j, k1]
                if j == 0:  # triangle (pole, lo_a, lo_b)
                    normal = np.cross(lo_a - pole, lo_b - pole)
                else:  # isosceles trapezoid, planar by the mid-azimuth mirror symmetry
                    normal = np.cross(lo_b - lo_a, rings[j - 1, k] - lo_a)
                normal /= np.linalg.norm(normal)
                if normal @ lo_a < 0:  # outward = away from the apex
                    normal = -normal
                rows.append(normal)
                rhs.append(float(normal @ lo_a))
        rows.append(np.array([0.0, 0.0, -1.0]))
        rhs.append(-float(limits.thrust_min_n))
        self.A = np.array(rows)
        self.b = np.array(rhs)

        self.tilt_inscribed_rad = math.atan(math.tan(theta) * math.cos(half))
        # Largest radius r with {|u| <= r, angle(u, e3) <= tilt_in} inside every cap plane:
        # over that cone, max n.u/|u| = cos(max(angle(n, e3) - tilt_in, 0)).
        cap_n, cap_b = self.A[n:n + kc * r], self.b[n:n + kc * r]
        cap_polar = np.arccos(np.clip(cap_n[:, 2], -1.0, 1.0))
        reach = np.cos(np.maximum(cap_polar - self.tilt_inscribed_rad, 0.0))
        self.radius_inscribed_n = float(np.min(cap_b / reach))
        self._f_min = float(limits.thrust_min_n)
        # Closed-form clip targets, pulled inside by a relative 1e-9 so that the clipped
        # command satisfies the rows exactly despite rounding.
        self._clip_tilt = self.tilt_inscribed_rad * (1.0 - 1e-9)
        self._clip_r_max = self.radius_inscribed_n * (1.0 - 1e-9)
        self._clip_r_min = self._f_min / math.cos(self._clip_tilt) * (1.0 + 1e-9) + 1e-12
        if self._clip_r_min > self._clip_r_max:
            raise ValueError(
                "LimitParams.thrust_min_n is too large for the polyhedral thrust set: need "
                f"thrust_min_n / cos(inscribed tilt) <= inscribed radius ({self._clip_r_max:.4g} "
                f"N); got thrust_min_n = {self._f_min!r}")

    @property
    def n_rows(self) -> int:
        return int(self.A.shape[0])

    def clip(self, u_i: np.ndarray) -> np.ndarray:
        """Closed-form radial/angular clip of one thrust vector into the polyhedron.

        The direction is rotated (in its own vertical plane) into the inscribed circular
        cone, then the magnitude is clipped into ``[f_min / cos(tilt_in), r_in]``. Not the
        Euclidean projection, but always inside the polyhedron and needs no solver; it is the
        last stage of the projector's fallback chain.

        Args:
            u_i: (3,) thrust vector (N), finite.

        Returns:
            (3,) thrust vector (N) satisfying ``A @ u <= b``.
        """
        u_i = np.asarray(u_i, dtype=float)
        horiz = math.hypot(u_i[0], u_i[1])
        mag = math.sqrt(horiz * horiz + u_i[2] * u_i[2])
        tilt = math.atan2(horiz, u_i[2])  # in [0, pi]
        if tilt > self._clip_tilt:
            tilt = self._clip_tilt
        az = math.atan2(u_i[1], u_i[0])  # not u_h / |u_h|: that is not unit for subnormals
        ch, sh = math.cos(az), math.sin(az)
        mag = min(max(mag, self._clip_r_min), self._clip_r_max)
        st, ct = math.sin(tilt), math.cos(tilt)
        return np.array([mag * st * ch, mag * st * sh, mag * ct])


class PayloadConstraints:
    """All rows of the safety QP for the dual-UAV payload layer, ``A u <= b``.

    Args:
        params: system parameters (masses, cable lengths, g, limits).
        facets: tilt-cone facet count N of the thrust polyhedron (>= 3).
        cap_rings: vertex rings R of the thrust cap (>= 1).
        cap_facets: cap facets K per ring (>= 3); N if None.
        cbf_k0: ECBF gain on h (1/s^2), > 0.
        cbf_k1: ECBF gain on dh (1/s), > 0.
        cbf: include the cable-angle ECBF rows.
        tension_max_hard: treat ``T_i <= T_max`` as hard (True) or give it a slack.

    Attributes:
        rows: tuple of ``ConstraintRow``, one per row, in row order.
        names: tuple of row names.
        hard: (m,) bool, True for hard rows.
        soft_rows: (n_soft,) int indices of the soft rows (slack j belongs to soft_rows[j]).
        polyhedron: the per-UAV ``ThrustPolyhedron``.
    """

    def __init__(self, params: SystemParams, *, facets: int = 8, cap_rings: int = 1,
                 cap_facets: int | None = 4,
                 cbf_k0: float = 25.0, cbf_k1: float = 10.0, cbf: bool = True,
                 tension_max_hard: bool = True) -> None:
        lim = params.limits
        self.params = params
        self.polyhedron = ThrustPolyhedron(lim, facets, cap_rings, cap_facets)
        self.cbf = bool(cbf)
        self.cbf_k0 = float(cbf_k0)
        self.cbf_k1 = float(cbf_k1)
        self.tension_max_hard = bool(tension_max_hard)

        rows: list[ConstraintRow] = []
        n = self.polyhedron.facets
        n_cap = self.polyhedron.cap_facets * self.polyhedron.cap_rings
        for i in range(2):
            rows += [ConstraintRow(f"uav{i}/tilt{k}", ConstraintGroup.TILT, i, True)
                     for k in range(n)]
            rows += [ConstraintRow(f"uav{i}/thrust_max{k}", ConstraintGroup.THRUST_MAX, i, True)
                     for k in range(n_cap)]
            rows.append(ConstraintRow(f"uav{i}/thrust_min", ConstraintGroup.THRUST_MIN, i, True))
        self.n_actuator_rows = len(rows)
        groups = [(ConstraintGroup.TENSION_NONNEG, True),
                  (ConstraintGroup.TENSION_MAX, self.tension_max_hard),
                  (ConstraintGroup.TENSION_MIN, False)]
        if self.cbf:
            groups += [(ConstraintGroup.ANGLE_MAX_CBF, False),
                       (ConstraintGroup.ANGLE_MIN_CBF, False)]
        for grp, hard in groups:
            rows += [ConstraintRow(f"cable{i}/{grp.value}", grp, i, hard) for i in range(2)]
        self.rows = tuple(rows)
        self.names = tuple(row.name for row in rows)
        self.hard = np.array([row.hard for row in rows])
        self.soft_rows = np.flatnonzero(~self.hard)
        self.groups = tuple(row.group for row in rows)

        # Constant actuator block (block-diagonal over the two UAVs).
        pa, pb = self.polyhedron.A, self.polyhedron.b
        npu = pa.shape[0]
        self._a_act = np.zeros((2 * npu, 6))
        self._a_act[:npu, :3] = pa
        self._a_act[npu:, 3:] = pa
        self._b_act = np.concatenate([pb, pb])

        self._m_uav = params.uav_mass_kg.astype(float)
        self._length = params.cable_length_m.astype(float)
        self._consts = np.array([
            float(params.payload.mass_kg), float(params.gravity_m_s2),
            float(lim.tension_min_n), float(lim.tension_max_n),
            math.cos(math.radians(lim.cable_angle_max_deg)),
            math.cos(math.radians(lim.cable_angle_min_deg)),
            self.cbf_k0, self.cbf_k1, 1.0 if self.cbf else 0.0,
        ])

    @property
    def n_rows(self) -> int:
        return len(self.rows)

    @property
    def actuator_rows(self) -> tuple[np.ndarray, np.ndarray]:
        """(A (k, 6), b (k,)): the constant thrust-polyhedron rows of both UAVs (copies)."""
        return self._a_act.copy(), self._b_act.copy()

    @property
    def n_soft(self) -> int:
        return int(self.soft_rows.size)

    def build(self, q: np.ndarray, w: np.ndarray, a_out: np.ndarray | None = None,
              b_out: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Force-scaled rows for the state (q, w) (module docstring).

        Args:
            q: (2, 3) unit cable directions (payload -> UAV i).
            w: (2, 3) cable angular velocities (rad/s), perpendicular to q_i.
            a_out, b_out: optional preallocated (m, 6) and (m,) float arrays to fill.

        Returns:
            (A (m, 6), b (m,)) with ``A u.ravel() <= b`` (g = A u - b in N).
        """
        m = self.n_rows
        a = np.empty((m, 6)) if a_out is None else a_out
        b = np.empty(m) if b_out is None else b_out
        k = self.n_actuator_rows
        a[:k] = self._a_act
        b[:k] = self._b_act
        self.build_state_rows(np.ascontiguousarray(q, dtype=float),
                              np.ascontiguousarray(w, dtype=float), a, b)
        return a, b

    def build_state_rows(self, q: np.ndarray, w: np.ndarray, a: np.ndarray,
                         b: np.ndarray) -> None:
        """Refill only the state-dependent rows (from ``n_actuator_rows`` on) of a, b.

        The hot-path variant of ``build`` for callers that keep the constant actuator rows
        in place; ``q``, ``w`` must be C-contiguous float64 (2, 3), ``a`` (m, 6), ``b`` (m,).
        """
        state_rows(q, w, self._m_uav, self._length, self._consts, a, b, self.n_actuator_rows)

    def evaluate(self, q: np.ndarray, w: np.ndarray, u: np.ndarray) -> np.ndarray:
        """``g(x, u) = A u - b`` (m,) in N (thrust-equivalent); <= 0 means satisfied."""
        a, b = self.build(q, w)
        return a @ np.asarray(u, dtype=float).ravel() - b


@numba.njit(cache=True)
def state_rows(q, w, m_uav, length, consts, a, b, r0):  # pragma: no cover - numba
    """Fill the state-dependent rows of ``a`` (m, 6) and ``b`` (m,) from row ``r0`` on.

    Order: tension_nonneg (2), tension_max (2), tension_min (2), then if the CBF is on
    angle_max_cbf (2), angle_min_cbf (2); tension rows in N, ECBF rows times m_i L_i.
    """
    m_l, g, t_min, t_max, cos_amax, cos_amin, k0, k1, cbf_on = (
        consts[0], consts[1], consts[2], consts[3], consts[4], consts[5], consts[6],
        consts[7], consts[8])
    # ddP_L = M u + c and T_i = at[i] . u + bt[i] (design §2), from the one compiled model.
    mm, c = payload_acceleration_affine(q, w, m_uav, length, m_l, g)
    at, bt = tension_affine(q, w, mm, c, m_uav, length, g)

    r = r0
    # T_i >= 0   ->  -at u <= bt
    for i in range(2):
        _put_row(a, b, r, at[i], -1.0, bt[i], 1.0)
        r += 1
    # T_i <= T_max  ->  at u <= T_max - bt
    for i in range(2):
        _put_row(a, b, r, at[i], 1.0, t_max - bt[i], 1.0)
        r += 1
    # T_i >= T_min  ->  -at u <= bt - T_min
    for i in range(2):
        _put_row(a, b, r, at[i], -1.0, bt[i] - t_min, 1.0)
        r += 1
    if cbf_on == 0.0:
        return

    # ddq_iz = ac[i] . u + bc[i];  t_i = e3 - q_iz q_i.
    ac = np.zeros((2, 6))
    bc = np.empty(2)
    dqz = np.empty(2)
    for i in range(2):
        tv = np.empty(3)
        for j in range(3):
            tv[j] = -q[i, 2] * q[i, j]
        tv[2] += 1.0
        inv_ml = 1.0 / (m_uav[i] * length[i])
        for k in range(3):
            ac[i, 3 * i + k] += inv_ml * tv[k]
        for col in range(6):
            acc = 0.0
            for j in range(3):
                acc += tv[j] * mm[j, col]
            ac[i, col] -= acc / length[i]
        tgc = tv[0] * c[0] + tv[1] * c[1] + tv[2] * (c[2] + g)
        w2 = w[i, 0] ** 2 + w[i, 1] ** 2 + w[i, 2] ** 2
        bc[i] = -tgc / length[i] - w2 * q[i, 2]
        dqz[i] = w[i, 0] * q[i, 1] - w[i, 1] * q[i, 0]  # (w x q)_z
    # angle <= theta_max: h = q_z - cos(theta_max);  -ac u <= bc + k1 dqz + k0 h
    for i in range(2):
        h = q[i, 2] - cos_amax
        _put_row(a, b, r, ac[i], -1.0, bc[i] + k1 * dqz[i] + k0 * h,
                 m_uav[i] * length[i])
        r += 1
    # angle >= theta_min: h = cos(theta_min) - q_z;  ac u <= -bc - k1 dqz + k0 h
    for i in range(2):
        h = cos_amin - q[i, 2]
        _put_row(a, b, r, ac[i], 1.0, -bc[i] - k1 * dqz[i] + k0 * h,
                 m_uav[i] * length[i])
        r += 1


@numba.njit(cache=True)
def _put_row(a, b, r, row, sign, rhs, scale):  # pragma: no cover - numba
    """a[r] = sign * scale * row, b[r] = scale * rhs."""
    for k in range(6):
        a[r, k] = sign * scale * row[k]
    b[r] = scale * rhs
