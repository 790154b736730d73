"""The QP safety projection of the payload layer (SPEC.md section 6).

Each control cycle, for the measured state ``x = (q, w)`` and a proposed command
``u_nom`` (the DEA's output or an RL action, (2, 3) world-frame thrusts in N):

    min_{u, s}  1/2 (u - u_nom)^T H (u - u_nom) + rho/2 |s|^2
    s.t.        A_r u <= b_r              for every hard row r
                A_r u - s_r <= b_r        for every soft row r,   s >= 0

over the named, force-scaled rows of ``slung_env.safety.constraints`` (g and slacks in N).
This is the only module that imports the QP solvers.

How the solver sees it (internal layout, same for both backends):

* Variables ``x = [u; s] / f_max``; the cost is divided by ``f_max^2 mean(diag H)``. With
  force-scaled rows (norms <= ~1) every matrix entry and right-hand side is O(1), so piqp's
  own Ruiz equilibration is switched off (it cost ~15 us per update and did not save
  iterations).
* Rows that share a normal become one two-sided row ``l <= G x <= u``: ``0 <= T_i <= T_max``
  is one row, and the two cable-angle ECBFs of cable i bound the same scalar
  ``c_i . u`` from both sides (the band is never empty: its width is
  ``k0 (cos theta_min - cos theta_max)``), so they share one row and one *signed* slack:
  a positive value is the slack of ``angle_min_cbf``, a negative one that of
  ``angle_max_cbf`` (only one side can be violated at a time, so this is exactly the
  two-slack problem). At the defaults: 10 variables and 32 rows instead of 12 and 36.
* ``s >= 0`` is not passed to the solver: for a one-sided soft row, minimising
  ``rho/2 s^2`` subject to ``s >= g(u)`` gives ``s = max(g(u), 0) >= 0`` anyway, so the bound
  never binds and would only add rows. Reported slacks are ``>= 0`` by construction.
* The solver is set up once at construction and only updated each cycle (dimensions and
  sparsity never change); piqp gets ``P`` again only when ``H`` changed.

Fast path. If ``u_nom`` already satisfies every row with zero slack it is the unconstrained
minimiser, hence the QP's solution: it is returned unchanged (bit for bit) without calling
the solver (``solver_status == "skipped"``, ``iterations == 0``). Disable with
``ProjectionConfig(skip_if_feasible=False)``.

Fallback chain (the status is checked after every solve, and an answer reported solved must
also pass an independent check: finite, and every hard row met to ``feasibility_tol_n``):

0. ``status="solved"``: the full QP.
1. ``status="relaxed"``, ``fallback="relaxed_qp"``: the same solver re-run with only the
   thrust polyhedron and ``T_i >= 0`` (soft rows and ``T_i <= T_max`` dropped). The full QP
   can only be infeasible through its hard rows (a soft row always admits a slack), in
   practice ``T_max`` under a high centripetal load; ``T_i >= 0`` keeps the cables taut and is
   the last tension row to give up.
2. ``status="clipped"``, ``fallback="actuator_clip"``: closed-form clip of ``u_nom`` into the
   thrust polyhedron (``ThrustPolyhedron.clip``): no solver, always finite. Tension rows may
   then be violated; ``hard_violation_n`` says by how much.

No exception leaves ``project`` for finite inputs of the right shape; a solver exception
counts as a failed stage.

Invalid input. Non-finite values and zero cable directions are a caller bug (a NaN policy
output, a broken estimator). With ``invalid_input="raise"`` (default) ``project`` raises
``ValueError`` naming the field (``u_proposed``, ``state.cable_dir``,
``state.cable_omega_w``, ``H``) *before* any solving, so the caller sees it at once rather
than flying on a silently substituted command. With ``invalid_input="fallback"`` it never
raises on values: a non-finite ``u_proposed`` is replaced by the hover thrust and projected
(``fallback="hover_command"``); an unusable state gives the actuator clip; both report
``status="invalid_input"`` and name the field in ``message``. Wrong shapes always raise.
"""

from __future__ import annotations

import dataclasses
import enum
import math
import time
from collections.abc import Mapping
from itertools import compress
from typing import Any, NamedTuple

import daqp
import numba
import numpy as np
import piqp

from slung_env.config import dataclass_from_mapping
from slung_env.model.params import SystemParams
from slung_env.safety.constraints import ConstraintGroup, PayloadConstraints, _state_rows
from slung_env.sim.state import SystemState

__all__ = ["ProjectionConfig", "ProjectionInfo", "ProjectionStatus", "SafetyProjector"]

_BACKENDS = ("piqp", "daqp")
_DAQP_INF = 1e30  # daqp's own infinite bound (DAQP_INF)
_CORE_GROUPS = (ConstraintGroup.TILT, ConstraintGroup.THRUST_MAX, ConstraintGroup.THRUST_MIN,
                ConstraintGroup.TENSION_NONNEG)


class ProjectionStatus(enum.StrEnum):
    """Which stage of the fallback chain produced the command."""

    SOLVED = "solved"
    RELAXED = "relaxed"
    CLIPPED = "clipped"
    INVALID_INPUT = "invalid_input"


def _check(cond: bool, field: str, allowed: str, value: Any) -> None:
    if not cond:
        raise ValueError(f"ProjectionConfig.{field} must be {allowed}; got {value!r}")


def _pos(x: Any) -> bool:
    return (isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)
            and x > 0)


@dataclasses.dataclass(frozen=True)
class ProjectionConfig:
    """Settings of the safety projection (validated; ``from_dict`` rejects unknown keys).

    Attributes:
        backend: ``"piqp"`` (interior point, default) or ``"daqp"`` (dual active set,
            warm-started from the previous cycle's working set).
        facets: tilt-cone facet count N of the thrust polyhedron (>= 3).
        cap_rings: vertex rings of the polyhedral thrust cap (>= 1).
        cap_facets: facets K per cap ring (>= 3; None: = facets). The cap (|u_i| <= f_max)
            binds only near full thrust, so it gets fewer facets than the tilt cone: with
            K = 4 the worst-direction thrust limit is 0.889 f_max (0.930 with K = 8; vertical
            thrust keeps f_max either way) and piqp solves ~10 % faster (8 rows fewer).
        rho: slack weight; under ``H = I`` one N of slack costs as much as sqrt(rho) N of
            correction. Large = soft rows nearly hard.
        weights: default diagonal of H: 3 values (x, y, z, shared by both UAVs) or 6.
        cbf: include the cable-angle ECBF rows.
        cbf_k0_per_s2, cbf_k1_per_s: ECBF gains in ``ddh + k1 dh + k0 h >= 0``; real negative
            poles required (``k1^2 >= 4 k0``), the exponential-CBF condition. The defaults
            put a double pole at 5 rad/s, above the 3 rad/s cable pendulum mode.
        tension_max_hard: ``T_i <= T_max`` hard (default, SPEC 6) or soft.
        skip_if_feasible: return an already-feasible ``u_nom`` without calling the solver.
        eps_abs: solver tolerance on the scaled problem (piqp ``eps_abs`` and ``eps_rel``,
            daqp ``primal_tol``); 1e-9 scaled is 3.4e-8 N at the default f_max.
        eps_gap: piqp's duality-gap tolerance (abs and rel, scaled), piqp's default. The
            polish step makes the answer exact anyway; without it use 1e-10: at 1e-8
            corrections were up to 8e-4 N off the optimum when an active soft row was nearly
            degenerate, at 1e-10 < 3e-6 N, for ~0.6 more iterations.
        polish: after a piqp solve, re-solve the KKT system of the active set the interior
            point identified (a few primal-dual active-set rounds) for an exact vertex/face
            solution and exact duals; kept only if primal and dual feasible, else the
            interior-point answer is used. Interior points approach a face only as
            sqrt(duality gap): a 1e-4 N overshoot was left at a 4e-11 gap.
        max_iter: solver iteration limit per stage.
        feasibility_tol_n: an answer violating a hard row by more than this (N) is rejected
            and the fallback chain continues.
        active_tol_n: a row is reported active when ``g_r - s_r >= -active_tol_n`` (N).
        invalid_input: ``"raise"`` (ValueError naming the field) or ``"fallback"``.
    """

    backend: str = "piqp"
    facets: int = 8
    cap_rings: int = 1
    cap_facets: int | None = 4
    rho: float = 1.0e3
    weights: tuple[float, ...] = (1.0, 1.0, 1.0)
    cbf: bool = True
    cbf_k0_per_s2: float = 25.0
    cbf_k1_per_s: float = 10.0
    tension_max_hard: bool = True
    skip_if_feasible: bool = True
    eps_abs: float = 1.0e-9
    eps_gap: float = 1.0e-8
    polish: bool = True
    max_iter: int = 100
    feasibility_tol_n: float = 1.0e-6
    active_tol_n: float = 1.0e-6
    invalid_input: str = "raise"

    def __post_init__(self) -> None:
        _check(self.backend in _BACKENDS, "backend", f"one of {_BACKENDS}", self.backend)
        for name, low in (("facets", 3), ("cap_rings", 1), ("max_iter", 1)):
            v = getattr(self, name)
            _check(isinstance(v, int) and not isinstance(v, bool) and v >= low, name,
                   f"an integer >= {low}", v)
        _check(self.cap_facets is None or (isinstance(self.cap_facets, int)
                                           and not isinstance(self.cap_facets, bool)
                                           and self.cap_facets >= 3),
               "cap_facets", "None or an integer >= 3", self.cap_facets)
        for name in ("rho", "cbf_k0_per_s2", "cbf_k1_per_s", "eps_abs", "eps_gap",
                     "feasibility_tol_n", "active_tol_n"):
            _check(_pos(getattr(self, name)), name, "a finite number > 0", getattr(self, name))
        _check(self.cbf_k1_per_s ** 2 >= 4.0 * self.cbf_k0_per_s2, "cbf_k1_per_s",
               f">= 2 sqrt(cbf_k0_per_s2) = {2 * math.sqrt(self.cbf_k0_per_s2):.4g} "
               "(real negative ECBF poles)", self.cbf_k1_per_s)
        try:
            w = tuple(self.weights)
        except TypeError:
            w = ()
        _check(len(w) in (3, 6) and all(_pos(x) for x in w), "weights",
               "3 or 6 finite numbers > 0", self.weights)
        object.__setattr__(self, "weights", tuple(float(x) for x in w))
        for name in ("cbf", "tension_max_hard", "skip_if_feasible", "polish"):
            _check(isinstance(getattr(self, name), bool), name, "a bool", getattr(self, name))
        _check(self.invalid_input in ("raise", "fallback"), "invalid_input",
               "'raise' or 'fallback'", self.invalid_input)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> ProjectionConfig:
        """Build from a mapping (e.g. parsed YAML); unknown keys raise ``ValueError``."""
        return dataclass_from_mapping(cls, data, "ProjectionConfig")

    def default_hessian(self) -> np.ndarray:
        """(6, 6) default H = diag(weights) (weights on N^2)."""
        w = self.weights if len(self.weights) == 6 else self.weights * 2
        return np.diag(np.asarray(w, dtype=float))


class ProjectionInfo(NamedTuple):
    """Per-cycle report of the projection.

    Row-indexed arrays follow ``SafetyProjector.names`` (m named rows); ``slack_n``
    follows ``SafetyProjector.soft_names``. All arrays are fresh (safe to keep).

    Attributes:
        status: which stage produced the command (``ProjectionStatus``).
        solved: True iff the full QP's optimum was returned (incl. the feasible fast path).
        fallback: None, ``"relaxed_qp"``, ``"actuator_clip"`` or ``"hover_command"``.
        solver_status: raw status of the full-QP attempt: ``"PIQP_SOLVED"``,
            ``"PIQP_MAX_ITER_REACHED"``, ``"DAQP_EXITFLAG_1"``, ...; ``"skipped"`` on the
            fast path, ``"not_run"`` when the state was unusable.
        backend: ``"piqp"`` or ``"daqp"``.
        iterations: solver iterations summed over the stages run.
        solve_time_s: wall time (s) in solver update + solve calls, all stages.
        active: (m,) bool, rows with ``g_r(u*) - s_r >= -active_tol_n`` (a soft row counts
            its slack).
        active_names: names of the active rows.
        duals: (m,) multipliers mu_r >= 0 of the rows (N), with
            ``H (u* - u_nom) + A^T mu = 0`` and ``mu_r = rho s_r`` on soft rows at a QP
            optimum; zero on the fast path, the clip and for rows a stage dropped.
        slack_n: (n_soft,) slacks s >= 0 (N, thrust-equivalent violation).
        correction_norm: |u* - u_nom| (N).
        hard_violation_n: max over hard rows of max(A_r u* - b_r, 0) (N).
        constraint_values_n: (m,) g(x, u*) = A u* - b (N); the ``g <= 0`` convention.
        a_ineq: (m, 6) rows A of this cycle (for Upsilon = A^T diag(mu) A).
        b_ineq: (m,) right-hand sides b (N).
        message: empty, or why a fallback ran / which input field was invalid.
    """

    status: ProjectionStatus
    solved: bool
    fallback: str | None
    solver_status: str
    backend: str
    iterations: int
    solve_time_s: float
    active: np.ndarray
    active_names: tuple[str, ...]
    duals: np.ndarray
    slack_n: np.ndarray
    correction_norm: float
    hard_violation_n: float
    constraint_values_n: np.ndarray
    a_ineq: np.ndarray
    b_ineq: np.ndarray
    message: str = ""


class _Result(NamedTuple):
    x: np.ndarray       # (n,) scaled primal
    z_l: np.ndarray     # (m_s,) multipliers of the lower bounds (>= 0), scaled problem
    z_u: np.ndarray     # (m_s,) multipliers of the upper bounds (>= 0)
    signed: bool        # True: z_u holds one signed multiplier per row (> 0: upper bound)
    ok: bool
    status: str
    iterations: int


class _Eval(NamedTuple):
    u: np.ndarray       # (6,) candidate command (N)
    g: np.ndarray       # (m,) A u - b (N)
    mu: np.ndarray      # (m,) named-row duals (N)
    active: np.ndarray  # (m,) bool
    slack: np.ndarray   # (n_soft,) slacks (N)
    viol_rows: float    # max hard violation over the rows of the stage (N), inf if invalid
    viol_all: float     # max(0, max hard violation over all rows) (N)
    corr: float         # |u - u_nom| (N)


class _PiqpBackend:
    """piqp.DenseSolver: set up once, then ``update`` (P only when H changed) + ``solve``."""

    inf = np.inf
    order = "F"  # piqp's dense interface takes column-major G

    def __init__(self, p: np.ndarray, c: np.ndarray, g: np.ndarray, h_l: np.ndarray,
                 h_u: np.ndarray, cfg: ProjectionConfig) -> None:
        self._s = piqp.DenseSolver()
        st = self._s.settings
        st.verbose = False
        st.compute_timings = False
        st.eps_abs = cfg.eps_abs
        st.eps_rel = cfg.eps_abs
        st.eps_duality_gap_abs = cfg.eps_gap
        st.eps_duality_gap_rel = cfg.eps_gap
        st.max_iter = cfg.max_iter
        st.preconditioner_iter = 0  # rows are scaled by us (module docstring)
        # Fraction-to-boundary 0.999 instead of 0.99: 6.8 instead of 7.7 iterations on this
        # small, well-scaled QP (measured over 1260 random projections, no failures).
        st.tau = 0.999
        self._polish = cfg.polish
        self._x_p = np.empty(c.size)
        self._lam = np.empty(h_u.size)
        self._s.setup(np.asfortranarray(p), c, None, None, g, h_l, h_u)

    def solve(self, p: np.ndarray, p_changed: bool, c: np.ndarray, g: np.ndarray,
              h_l: np.ndarray, h_u: np.ndarray) -> _Result:
        if p_changed:
            self._s.update(P=np.asfortranarray(p), c=c, G=g, h_l=h_l, h_u=h_u)
        else:
            self._s.update(c=c, G=g, h_l=h_l, h_u=h_u)
        status = self._s.solve()
        r = self._s.result
        ok = status == piqp.PIQP_SOLVED
        x, z_l, z_u = r.x, r.z_l, r.z_u
        if ok and self._polish:
            try:
                polished = _polish(p, c, g, h_l, h_u, x, z_l, z_u, 8, self._x_p, self._lam)
            except Exception:  # singular KKT system: keep the interior-point answer
                polished = False
            if polished:  # (the buffers are only read before the next solve)
                return _Result(self._x_p, self._lam, self._lam, True, True, status.name,
                               int(r.info.iter))
        return _Result(x, z_l, z_u, False, ok, status.name, int(r.info.iter))


class _DaqpBackend:
    """daqp.Model: set up once; ``update`` without ``sense`` keeps the previous working set,
    so each cycle is warm-started from the last active set."""

    inf = _DAQP_INF
    order = "C"

    def __init__(self, p: np.ndarray, c: np.ndarray, g: np.ndarray, h_l: np.ndarray,
                 h_u: np.ndarray, cfg: ProjectionConfig) -> None:
        self._m = h_u.size
        self._model = daqp.Model()
        self._model.settings = {"primal_tol": cfg.eps_abs, "iter_limit": cfg.max_iter}
        flag, _ = self._model.setup(np.ascontiguousarray(p), c, g, h_u, h_l)
        if flag < 0:
            raise RuntimeError(f"daqp setup failed with exit flag {flag}")

    def solve(self, p: np.ndarray, p_changed: bool, c: np.ndarray, g: np.ndarray,
              h_l: np.ndarray, h_u: np.ndarray) -> _Result:
        if not p_changed:
            flag = self._model.update(f=c, A=g, bupper=h_u, blower=h_l)
        else:
            flag = self._model.update(H=np.ascontiguousarray(p), f=c, A=g, bupper=h_u,
                                      blower=h_l)
        if flag < 0:
            zero = np.zeros(self._m)
            return _Result(np.full(c.size, np.nan), zero, zero, True, False,
                           f"DAQP_UPDATE_{flag}", 0)
        x, _, exitflag, info = self._model.solve()
        lam = info["lam"]
        return _Result(x, lam, lam, True, exitflag == 1, f"DAQP_EXITFLAG_{exitflag}",
                       int(info["iterations"]))


class SafetyProjector:
    """Projects proposed thrust commands onto the payload layer's safe set (SPEC 6).

    Args:
        params: system parameters (model and limits).
        config: projection settings; ``ProjectionConfig()`` if None.

    Attributes:
        params, config: as given.
        constraints: the ``PayloadConstraints`` row builder.
        names: (m) named rows; ``hard``: (m,) bool; ``soft_names``: names of the slack rows.

    One projector per control loop: it keeps the solver workspace (and, for daqp, the
    previous active set) between calls and is not thread-safe.

    Example:
        >>> proj = SafetyProjector(SystemParams())
        >>> u_safe, info = proj.project(state, u_proposed)   # (2, 3) N each
        >>> info.status, info.active_names, info.correction_norm
    """

    def __init__(self, params: SystemParams, config: ProjectionConfig | None = None) -> None:
        if not isinstance(params, SystemParams):
            raise ValueError(f"params must be a SystemParams; got {type(params).__name__}")
        cfg = ProjectionConfig() if config is None else config
        if not isinstance(cfg, ProjectionConfig):
            raise ValueError(f"config must be a ProjectionConfig; got {type(cfg).__name__}")
        self.params = params
        self.config = cfg
        con = PayloadConstraints(params, facets=cfg.facets, cap_rings=cfg.cap_rings,
                                 cap_facets=cfg.cap_facets, cbf_k0=cfg.cbf_k0_per_s2,
                                 cbf_k1=cfg.cbf_k1_per_s,
                                 cbf=cfg.cbf, tension_max_hard=cfg.tension_max_hard)
        self.constraints = con
        self.names = con.names
        self.hard = con.hard
        self.soft_rows = con.soft_rows
        self.soft_names = tuple(con.names[r] for r in con.soft_rows)
        self._scale = float(params.limits.thrust_max_n)  # N per unit of scaled x
        self._hover = np.ascontiguousarray(params.hover_thrusts_w().ravel())
        self._build_layout()

        m, ms, n = con.n_rows, self._ms, self._n
        backend_cls = _PiqpBackend if cfg.backend == "piqp" else _DaqpBackend
        self._inf = backend_cls.inf
        self._a = np.empty((m, 6))
        self._b = np.empty(m)
        self._q = np.empty((2, 3))  # this cycle's normalised q and perpendicular w
        self._w = np.empty((2, 3))
        self._g = np.zeros((ms, n), order=backend_cls.order)
        self._g[self._s_slack_rows, self._s_slack_vars] = -1.0
        self._hl = np.empty(ms)
        self._hu = np.empty(ms)
        self._c = np.zeros(n)
        self._p = np.zeros((n, n))
        self._h_default = cfg.default_hessian()
        self._set_cost(self._h_default)

        # Set the solver up once, on hover data; every cycle only updates it.
        con.build(params.hover_cable_dirs, np.zeros((2, 3)), self._a, self._b)
        _fill_qp(self._a, self._b, self._hover, 1.0 / self._scale, self._p, self._s_up,
                 self._s_lo, self._inf, False, self._g, self._hl, self._hu, self._c)
        self._backend = backend_cls(self._p, self._c, self._g, self._hl, self._hu, cfg)
        self._p_dirty = False
        # Run every kernel once now (numba loads/compiles on first call, ~0.1-2 s), so that
        # the first control cycle is as fast as the others.
        hover = params.hover_thrusts_w()
        self.project((params.hover_cable_dirs, np.zeros((2, 3))), hover)
        self.project((params.hover_cable_dirs, np.zeros((2, 3))),
                     hover + np.array([[30.0, 0.0, 0.0], [0.0, 0.0, 30.0]]))

    def _build_layout(self) -> None:
        """Map the m named one-sided rows to the solver's two-sided rows (module docstring)."""
        con = self.constraints
        k = con.n_actuator_rows
        nn, tmax, tmin, amax, amin = (k + np.arange(2), k + 2 + np.arange(2),
                                      k + 4 + np.arange(2), k + 6 + np.arange(2),
                                      k + 8 + np.arange(2))
        rows: list[tuple[int, int, int]] = [(r, -1, -1) for r in range(k)]  # (up, lo, slack)
        for i in range(2):
            if con.tension_max_hard:  # 0 <= T <= T_max, then T >= T_min - s
                rows.append((tmax[i], nn[i], -1))
            else:
                rows.append((nn[i], -1, -1))
        for i in range(2):
            if con.tension_max_hard:
                rows.append((tmin[i], -1, 6 + i))
            else:  # T_min <= T - s <= T_max, signed slack
                rows.append((tmax[i], tmin[i], 6 + i))
        if con.cbf:  # -b_amax <= c.u - s <= b_amin, signed slack
            for i in range(2):
                rows.append((amin[i], amax[i], 8 + i))
        self._ms = len(rows)
        self._n = 6 + (4 if con.cbf else 2)
        self._s_up = np.array([r[0] for r in rows], dtype=np.int64)
        self._s_lo = np.array([r[1] for r in rows], dtype=np.int64)
        s_slack = np.array([r[2] for r in rows], dtype=np.int64)
        self._s_slack_rows = np.flatnonzero(s_slack >= 0)
        self._s_slack_vars = s_slack[self._s_slack_rows]

        m = con.n_rows
        self._n_row = np.full(m, -1, dtype=np.int64)   # named row -> solver row
        self._n_side = np.zeros(m, dtype=np.int64)     # +1 upper bound, -1 lower bound
        self._n_slack = np.full(m, -1, dtype=np.int64)  # named row -> slack variable
        for j, (up, lo, sv) in enumerate(rows):
            for r, side in ((up, 1), (lo, -1)):
                if r >= 0:
                    self._n_row[r], self._n_side[r] = j, side
                    if sv >= 0:
                        self._n_slack[r] = sv
        assert (self._n_row >= 0).all(), "every named row must map to a solver row"
        self._nmap = np.ascontiguousarray(np.stack([self._n_row, self._n_side, self._n_slack]))
        self._zeros_x = np.zeros(self._n)
        self._zeros_ms = np.zeros(self._ms)

        core = np.array([g in _CORE_GROUPS for g in con.groups])
        self._core = core
        self._all_rows = np.ones(m, dtype=bool)
        up_core = np.array([r >= 0 and core[r] for r in self._s_up])
        lo_core = np.array([r >= 0 and core[r] for r in self._s_lo])
        has_up, has_lo = self._s_up >= 0, self._s_lo >= 0
        self._relax_drop_row = ~(up_core | lo_core)
        self._relax_drop_up = has_up & ~up_core & lo_core
        self._relax_drop_lo = has_lo & ~lo_core & up_core

    # --- public helpers ---------------------------------------------------------
    @property
    def n_rows(self) -> int:
        """Number m of named inequality rows."""
        return self.constraints.n_rows

    @property
    def A_ineq(self) -> np.ndarray:  # noqa: N802 - the paper's symbol
        """(m, 6) rows A of the last projection (copy), ``A u <= b``."""
        return self._a.copy()

    @property
    def b_ineq(self) -> np.ndarray:
        """(m,) right-hand sides of the last projection (N, copy)."""
        return self._b.copy()

    @staticmethod
    def upsilon(info: ProjectionInfo) -> np.ndarray:
        """(6, 6) constraint-activity matrix ``A^T diag(mu) A`` of one projection (SPEC 7)."""
        return info.a_ineq.T @ (info.duals[:, None] * info.a_ineq)

    # --- the projection -----------------------------------------------------------
    def project(self, state: SystemState | tuple[np.ndarray, np.ndarray],
                u_proposed: np.ndarray, H: np.ndarray | None = None,  # noqa: N803
                ) -> tuple[np.ndarray, ProjectionInfo]:
        """Project a proposed command onto the safe set of the current state.

        Args:
            state: a ``SystemState`` (its ``cable_dir`` and ``cable_omega_w`` are used) or a
                tuple ``(q (2, 3), w (2, 3))``: unit cable directions (payload -> UAV i) and
                cable angular velocities (rad/s). ``q`` rows are normalised and the part of
                ``w_i`` along ``q_i`` is dropped (``w_i = q_i x dq_i`` is perpendicular).
            u_proposed: (2, 3) or (6,) proposed world-frame thrusts u_i (N), from a
                controller or a learned policy alike.
            H: optional (6, 6) symmetric positive definite correction weight (e.g. from the
                adaptive tuner); ``diag(config.weights)`` if None.

        Returns:
            ``(u_safe (2, 3) N, ProjectionInfo)``; ``u_safe`` is always finite.

        Raises:
            ValueError: wrong shapes, an invalid H, or (``invalid_input="raise"``) non-finite
                values / zero cable directions, naming the field.
        """
        u_nom, q_raw, w_raw, names = self._read_inputs(state, u_proposed)
        h_new = self._read_hessian(H)
        if h_new is not None:
            self._set_cost(h_new)
        code, gmax = self._prepare(u_nom, q_raw, w_raw)
        message = ""
        invalid = code != 0
        if invalid:
            bad = self._describe(code, u_nom, q_raw, w_raw, names)
            if self.config.invalid_input == "raise":
                raise ValueError(bad[0])
            message = "; ".join(bad)
            if code & 1:
                u_nom = self._hover.copy()
            if code & (2 | 4 | 8):  # the state itself is unusable
                return self._clip(None, u_nom, "not_run", 0, 0.0, message, True)
            code, gmax = self._prepare(u_nom, q_raw, w_raw)
        q = self._q
        status_ok = ProjectionStatus.INVALID_INPUT if invalid else ProjectionStatus.SOLVED
        fb_ok = "hover_command" if invalid else None
        if self.config.skip_if_feasible and gmax <= 0.0:
            ev = self._evaluate(u_nom.copy(), u_nom, None, self._all_rows)  # never alias input
            return self._report(ev, status_ok, not invalid, fb_ok, "skipped", 0, 0.0, message)

        # Stage 0: the full QP.
        res, dt = self._run()
        first, iters, solve_time = res.status, res.iterations, dt
        if res.ok:
            ev = self._evaluate(res.x[:6] * self._scale, u_nom, res, self._all_rows)
            if ev.viol_rows <= self.config.feasibility_tol_n:
                return self._report(ev, status_ok, not invalid, fb_ok, first, iters,
                                    solve_time, message)
            why = f"full QP: {res.status} but hard rows violated by {ev.viol_rows:.3g} N"
        else:
            why = f"full QP: {res.status}"

        # Stage 1: relaxed QP (thrust polyhedron and T_i >= 0 only).
        g, hl, hu = self._g, self._hl, self._hu
        g[self._relax_drop_row, :] = 0.0
        hl[self._relax_drop_row] = -1.0  # -1 <= 0 <= 1: the row cannot bind
        hu[self._relax_drop_row] = 1.0
        hu[self._relax_drop_up] = self._inf
        hl[self._relax_drop_lo] = -self._inf
        res, dt = self._run()
        g[self._s_slack_rows, self._s_slack_vars] = -1.0  # restore the slack columns
        iters += res.iterations
        solve_time += dt
        message = f"{message}; {why}" if message else why
        if res.ok:
            ev = self._evaluate(res.x[:6] * self._scale, u_nom, res, self._core,
                                zero_slack=True)
            if ev.viol_rows <= self.config.feasibility_tol_n:
                return self._report(ev, ProjectionStatus.INVALID_INPUT if invalid
                                    else ProjectionStatus.RELAXED, False, "relaxed_qp", first,
                                    iters, solve_time, message)
            message += f"; relaxed QP: {res.status} but violated by {ev.viol_rows:.3g} N"
        else:
            message += f"; relaxed QP: {res.status}"

        # Stage 2: closed-form actuator clip.
        return self._clip(q, u_nom, first, iters, solve_time, message, invalid)

    # --- internals ----------------------------------------------------------------
    def _read_inputs(self, state: Any, u_proposed: Any,
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray, tuple[str, str]]:
        """Shape-checked float arrays (u (6,), q (2, 3), w (2, 3)) and the state field names."""
        u = np.ascontiguousarray(u_proposed, dtype=float)
        if u.shape not in ((2, 3), (6,)):
            raise ValueError(f"u_proposed must have shape (2, 3) or (6,); got {u.shape}")
        u = u.reshape(6)
        if isinstance(state, SystemState):
            q_raw, w_raw = state.cable_dir, state.cable_omega_w
            names = ("state.cable_dir", "state.cable_omega_w")
        else:
            try:
                q_raw, w_raw = state
            except (TypeError, ValueError):
                raise ValueError("state must be a SystemState or a tuple (q (2, 3), w (2, 3)); "
                                 f"got {type(state).__name__}") from None
            names = ("state.cable_dir (q)", "state.cable_omega_w (w)")
        q_raw = np.ascontiguousarray(q_raw, dtype=float)
        w_raw = np.ascontiguousarray(w_raw, dtype=float)
        for arr, name in zip((q_raw, w_raw), names, strict=True):
            if arr.shape != (2, 3):
                raise ValueError(f"{name} must have shape (2, 3); got {arr.shape}")
        return u, q_raw, w_raw, names

    def _prepare(self, u: np.ndarray, q_raw: np.ndarray, w_raw: np.ndarray,
                 ) -> tuple[int, float]:
        """Sanitise the inputs, build this cycle's rows and the solver data (one kernel).

        Returns (problem bit mask, 0 if the inputs are usable; max_r g_r(u) in N).
        """
        con = self.constraints
        return _prepare(u, q_raw, w_raw, self._q, self._w, con._m_uav, con._length,
                        con._consts, self._a, self._b, con.n_actuator_rows, 1.0 / self._scale,
                        self._p, self._s_up, self._s_lo, self._inf,
                        self.config.skip_if_feasible, self._g, self._hl, self._hu, self._c)

    @staticmethod
    def _describe(code: int, u: np.ndarray, q_raw: np.ndarray, w_raw: np.ndarray,
                  names: tuple[str, str]) -> list[str]:
        """Messages naming the invalid input fields of a ``_prepare`` bit mask."""
        qn, wn = names
        bad = []
        if code & 1:
            bad.append("u_proposed must be finite; got "
                       f"{np.array2string(u.reshape(2, 3), precision=4)}")
        if code & 2:
            bad.append(f"{qn} must be finite; got {np.array2string(q_raw, precision=4)}")
        if code & 4:
            bad.append(f"{wn} must be finite; got {np.array2string(w_raw, precision=4)}")
        if code & 8:
            bad.append(f"{qn} rows must be non-zero unit directions; got "
                       f"{np.array2string(q_raw, precision=4)}")
        return bad

    def _read_hessian(self, h: Any) -> np.ndarray | None:
        """The validated H if the cost must change this cycle, else None."""
        if h is None:
            return None if self._h_last is self._h_default else self._h_default
        h = np.asarray(h, dtype=float)
        if h.shape != (6, 6):
            raise ValueError(f"H must have shape (6, 6); got {h.shape}")
        if np.array_equal(h, self._h_last):
            return None
        if not np.isfinite(h).all():
            raise ValueError("H must be finite")
        if np.abs(h - h.T).max() > 1e-9 * max(float(np.abs(h).max()), 1.0):
            raise ValueError("H must be symmetric")
        try:
            np.linalg.cholesky(h)
        except np.linalg.LinAlgError:
            raise ValueError("H must be positive definite") from None
        return h.copy()

    def _set_cost(self, h: np.ndarray) -> None:
        # Dividing the cost by mean(diag H) keeps P's entries O(1) whatever the tuner does;
        # the duals are scaled back in _report.
        lam = float(np.trace(h)) / 6.0
        self._lam = lam
        self._h_last = h
        self._p[:] = 0.0
        self._p[:6, :6] = h / lam
        idx = np.arange(6, self._n)
        self._p[idx, idx] = self.config.rho / lam
        self._p_dirty = True
        self._cst = np.array([self._scale, self._scale * lam, self.config.active_tol_n])

    def _run(self) -> tuple[_Result, float]:
        t = time.perf_counter()
        try:
            res = self._backend.solve(self._p, self._p_dirty, self._c, self._g, self._hl,
                                      self._hu)
            self._p_dirty = False
        except Exception as exc:  # a safety filter must not raise inside the control loop
            zero = np.zeros(self._ms)
            res = _Result(np.full(self._n, np.nan), zero, zero, False, False,
                          f"solver error: {type(exc).__name__}: {exc}", 0)
        return res, time.perf_counter() - t

    def _evaluate(self, u: np.ndarray, u_nom: np.ndarray, res: _Result | None,
                  rows: np.ndarray, zero_slack: bool = False) -> _Eval:
        """Named-row evaluation of a candidate ``u`` (6,) N (and the solver's duals)."""
        m = self._a.shape[0]
        g = np.empty(m)
        mu = np.empty(m)
        active = np.empty(m, dtype=np.bool_)
        slack = np.empty(self.soft_rows.size)
        if res is None:  # fast path or clip: no solver data, no duals
            x = self._zeros_x
            zl = zu = self._zeros_ms
            signed = False
        else:
            x = np.asarray(res.x, dtype=float)
            zl = np.asarray(res.z_l, dtype=float)
            zu = np.asarray(res.z_u, dtype=float)
            signed = res.signed
            if x.shape != (self._n,) or zl.shape != zu.shape or zu.shape != (self._ms,):
                return _Eval(u, g, mu, active, slack, np.inf, np.inf, np.inf)
        viol_rows, viol_all, corr = _evaluate(
            self._a, self._b, u, u_nom, x, zl, zu, signed, not zero_slack, rows, self.hard,
            self._nmap, self.soft_rows, self._cst, g, mu, active, slack)
        return _Eval(u, g, mu, active, slack, viol_rows, viol_all, corr)

    def _clip(self, q: np.ndarray | None, u_nom: np.ndarray, first: str, iters: int,
              solve_time: float, message: str, invalid: bool,
              ) -> tuple[np.ndarray, ProjectionInfo]:
        poly = self.constraints.polyhedron
        u = np.concatenate([poly.clip(u_nom[:3]), poly.clip(u_nom[3:])])
        if q is None:
            # No usable state: only the actuator rows are evaluated; the state rows read
            # 0 <= 1 and are reported neither active nor violated (see message).
            k = self.constraints.n_actuator_rows
            self._a[k:] = 0.0
            self._b[k:] = 1.0
            message += "; tension and cable-angle rows not evaluated"
        ev = self._evaluate(u, u_nom, None, self._all_rows)
        status = ProjectionStatus.INVALID_INPUT if invalid else ProjectionStatus.CLIPPED
        return self._report(ev, status, False, "actuator_clip", first, iters, solve_time,
                            message)

    def _report(self, ev: _Eval, status: ProjectionStatus, solved: bool,
                fallback: str | None, solver_status: str, iters: int, solve_time: float,
                message: str) -> tuple[np.ndarray, ProjectionInfo]:
        info = ProjectionInfo(
            status=status, solved=solved, fallback=fallback, solver_status=solver_status,
            backend=self.config.backend, iterations=iters, solve_time_s=solve_time,
            active=ev.active, active_names=tuple(compress(self.names, ev.active.tolist())),
            duals=ev.mu, slack_n=ev.slack, correction_norm=ev.corr,
            hard_violation_n=ev.viol_all, constraint_values_n=ev.g, a_ineq=self._a.copy(),
            b_ineq=self._b.copy(), message=message)
        return ev.u.reshape(2, 3), info


# --- numba kernels (the per-cycle glue; numpy's per-call overhead was ~30 us) -------------

@numba.njit(cache=True)
def _prepare(u, q_raw, w_raw, q, w, m_uav, length, consts, a, b, k_act, inv_scale, p, s_up,
             s_lo, inf, skip, g, hl, hu, c):  # pragma: no cover - numba
    """``_sanitize``, then (if the inputs are usable) the state rows and ``_fill_qp``."""
    code = _sanitize(u, q_raw, w_raw, q, w)
    if code != 0:
        return code, np.inf
    _state_rows(q, w, m_uav, length, consts, a, b, k_act)
    return 0, _fill_qp(a, b, u, inv_scale, p, s_up, s_lo, inf, skip, g, hl, hu, c)


@numba.njit(cache=True)
def _sanitize(u, q_raw, w_raw, q, w):  # pragma: no cover - numba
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
def _fill_qp(a, b, u_nom, inv_scale, p, s_up, s_lo, inf, skip, g, hl, hu, c):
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
def _evaluate(a, b, u, u_nom, x, z_l, z_u, signed, use_slack, rows, hard, nmap, soft_rows,
              cst, g, mu, active, slack):  # pragma: no cover - numba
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
def _polish(p, c, g, hl, hu, x0, z_l, z_u, rounds, x_out, lam_out):  # pragma: no cover - numba
    """Exact solution on the active set identified from an interior-point answer.

    Scaled problem ``min 1/2 x'Px + c'x, hl <= Gx <= hu``. A bound is guessed active when
    its multiplier exceeds its slack (the usual interior-point indicator: z -> z* > 0 and
    slack -> 0 on active rows, the reverse on inactive ones). The equality-constrained KKT
    system is solved; while the answer has a wrong-sign multiplier (the most negative is
    dropped) or violates a row (the most violated is added), repeat, for up to ``rounds``
    rounds. On success write x (n,) and one signed multiplier per row (> 0 upper, < 0
    lower), which satisfy every row to 1e-11 and stationarity exactly, and return True.
    """
    ms, n = g.shape
    side = np.zeros(ms, dtype=np.int64)
    for j in range(ms):
        gx = 0.0
        for k in range(n):
            gx += g[j, k] * x0[k]
        if np.isfinite(hu[j]) and z_u[j] > hu[j] - gx:
            side[j] = 1
        elif np.isfinite(hl[j]) and z_l[j] > gx - hl[j]:
            side[j] = -1
    ptol, dtol = 1e-11, 1e-11
    for _ in range(rounds):
        act = np.flatnonzero(side != 0)
        na = act.size
        kkt = np.zeros((n + na, n + na))
        rhs = np.zeros(n + na)
        for i in range(n):
            for k in range(n):
                kkt[i, k] = p[i, k]
            rhs[i] = -c[i]
        for a in range(na):
            j = act[a]
            for k in range(n):
                kkt[n + a, k] = g[j, k]
                kkt[k, n + a] = g[j, k]
            kkt[n + a, n + a] = -1e-14  # quasi-definite even with dependent active rows
            rhs[n + a] = hu[j] if side[j] > 0 else hl[j]
        sol = np.linalg.solve(kkt, rhs)
        worst_dual, drop = -dtol, -1
        for a in range(na):
            v = side[act[a]] * sol[n + a]
            if v < worst_dual:
                worst_dual, drop = v, act[a]
        worst_primal, add, add_side = ptol, -1, 0
        for j in range(ms):
            if side[j] != 0:
                continue
            gx = 0.0
            for k in range(n):
                gx += g[j, k] * sol[k]
            if gx - hu[j] > worst_primal:
                worst_primal, add, add_side = gx - hu[j], j, 1
            if hl[j] - gx > worst_primal:
                worst_primal, add, add_side = hl[j] - gx, j, -1
        if drop < 0 and add < 0:
            for k in range(n):
                x_out[k] = sol[k]
            for j in range(ms):
                lam_out[j] = 0.0
            for a in range(na):
                lam_out[act[a]] = sol[n + a]
            return True
        if drop >= 0:
            side[drop] = 0
        else:
            side[add] = add_side
    return False
