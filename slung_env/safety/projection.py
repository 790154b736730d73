"""The QP safety projection of the payload layer (design §6).

Each control cycle, for the measured state ``x = (q, w)`` and a proposed command
``u_nom`` (the DEA's output or an RL action, (2, 3) world-frame thrusts in N):

    min_{u, s}  1/2 (u - u_nom)^T H (u - u_nom) + rho/2 |s|^2
    s.t.        A_r u <= b_r              for every hard row r
                A_r u - s_r <= b_r        for every soft row r,   s >= 0

over the named, force-scaled rows of ``slung_env.safety.constraints`` (g and slacks in N).
The solvers live in ``slung_env.safety.solvers`` (the only module importing them), the
per-cycle numba glue in ``slung_env.safety.qp_kernels``, the settings (and the one safety
configuration file they default to) in ``slung_env.safety.projection_config``.

How the solver sees it (internal layout, same for both backends):

* Variables ``x = [u; s] / f_max``; the cost is divided by ``f_max^2 mean(diag H)``. With
  force-scaled rows (norms <= ~1) every matrix entry and right-hand side is O(1), so piqp's
  own Ruiz equilibration is switched off (docs/safety.md).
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

import time
from itertools import compress
from typing import Any, NamedTuple

import numpy as np

from slung_env.arrays import float_array, same_values
from slung_env.model.params import SystemParams
from slung_env.safety.constraints import ConstraintGroup, PayloadConstraints
from slung_env.safety.projection_config import (
    ProjectionConfig,
    ProjectionInfo,
    ProjectionStatus,
    load_safety_config,
)
from slung_env.safety.qp_kernels import evaluate_rows, fill_qp, prepare_cycle
from slung_env.safety.solvers import BACKEND_CLASSES, SolverResult
from slung_env.sim.state import SystemState

__all__ = ["ProjectionConfig", "ProjectionInfo", "ProjectionStatus", "SafetyProjector",
           "load_safety_config"]

_CORE_GROUPS = (ConstraintGroup.TILT, ConstraintGroup.THRUST_MAX, ConstraintGroup.THRUST_MIN,
                ConstraintGroup.TENSION_NONNEG)


class _Eval(NamedTuple):
    u: np.ndarray       # (6,) candidate command (N)
    g: np.ndarray       # (m,) A u - b (N)
    mu: np.ndarray      # (m,) named-row duals (N)
    active: np.ndarray  # (m,) bool
    slack: np.ndarray   # (n_soft,) slacks (N)
    viol_rows: float    # max hard violation over the rows of the stage (N), inf if invalid
    viol_all: float     # max(0, max hard violation over all rows) (N)
    corr: float         # |u - u_nom| (N)



class SafetyProjector:
    """Projects proposed thrust commands onto the payload layer's safe set (design §6).

    Args:
        params: system parameters (model and limits).
        config: projection settings; ``ProjectionConfig()`` if None.

    Attributes:
        params, config: as given.
        constraints: the ``PayloadConstraints`` row builder.
        names: (m) named rows; ``hard``: (m,) bool; ``soft_names``: names of the slack rows.

    One projector per control loop: it keeps the solver workspace (and, for daqp, the
    previous active set) between calls and is not thread-safe. It pickles (and
    ``copy.deepcopy``-s): the solver is set up again in the copy (``solvers``).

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
        backend_cls = BACKEND_CLASSES[cfg.backend]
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
        self._cst = np.empty(3)  # scale (N), dual scale (N), active tolerance (N)
        self._set_cost(self._h_default)

        # Set the solver up once, on hover data; every cycle only updates it.
        con.build(params.hover_cable_dirs, np.zeros((2, 3)), self._a, self._b)
        fill_qp(self._a, self._b, self._hover, 1.0 / self._scale, self._p, self._s_up,
                 self._s_lo, self._inf, False, self._g, self._hl, self._hu, self._c)
        self._backend = backend_cls(self._p, self._c, self._g, self._hl, self._hu, cfg)
        self._p_dirty = False
        # The kernels' per-cycle arguments that are always the same arrays, bound once
        # (the attribute look-ups cost ~1 us per cycle).
        self._prepare_args = (self._q, self._w, con._m_uav, con._length, con._consts,
                              self._a, self._b, con.n_actuator_rows, 1.0 / self._scale,
                              self._p, self._s_up, self._s_lo, self._inf,
                              cfg.skip_if_feasible, self._g, self._hl, self._hu, self._c,
                              cfg.active_tol_n)
        self._rows_args = (self.hard, self._nmap, self.soft_rows, self._cst)
        self._m, self._n_soft = m, self.soft_rows.size
        # Actuator rows are built once, here; set_thrust_cap_scale rescales the cap rows.
        self._cap_rows = tuple(np.array([r for r, n in enumerate(self.names)
                                         if n.startswith(f"uav{i}/thrust_max")]) for i in range(2))
        self._b_cap = tuple(self._b[rows].copy() for rows in self._cap_rows)
        self._cap_scale = (1.0, 1.0)
        # Run every kernel once now (numba loads/compiles on first call, ~0.1-2 s), so that
        # the first control cycle is as fast as the others.
        hover = params.hover_thrusts_w()
        same_values(self._h_default, self._h_default)  # first used when the tuner moves H
        self.project((params.hover_cable_dirs, np.zeros((2, 3))), hover)
        self.project((params.hover_cable_dirs, np.zeros((2, 3))),
                     hover + np.array([[30.0, 0.0, 0.0], [0.0, 0.0, 30.0]]))

    def bind_row_buffers(self, a: np.ndarray, b: np.ndarray) -> None:
        """Keep the rows A (m, 6) and b (m,) in the given arrays from now on (their current
        values are copied in), e.g. row k of a batch's (N, m, 6) and (N, m) arrays, which
        ``BatchedProjector`` fills for N projectors in one kernel call.

        Raises:
            ValueError: not writable float64 C-contiguous arrays of shapes (m, 6), (m,).
        """
        m = self._m
        for arr, shape, name in ((a, (m, 6), "a"), (b, (m,), "b")):
            if (not isinstance(arr, np.ndarray) or arr.shape != shape or arr.dtype != np.float64
                    or not arr.flags.c_contiguous or not arr.flags.writeable):
                raise ValueError(f"{name} must be a writable C-contiguous float64 array of "
                                 f"shape {shape}")
        a[:] = self._a
        b[:] = self._b
        self._a, self._b = a, b
        args = list(self._prepare_args)
        args[5], args[6] = a, b  # the kernels' a, b (see __init__)
        self._prepare_args = tuple(args)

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
        """(6, 6) constraint-activity matrix ``A^T diag(mu) A`` of one projection (design §7)."""
        return info.a_ineq.T @ (info.duals[:, None] * info.a_ineq)

    @property
    def thrust_cap_scale(self) -> tuple[float, float]:
        """Per-UAV factor on the configured thrust cap currently in force (1 = as configured)."""
        return self._cap_scale

    def set_thrust_cap_scale(self, scale: Any) -> None:
        """Cap UAV i's thrust at ``scale[i]`` (in (0, 1]) times the configured cap from the next
        cycle, for a vehicle that delivers only part of its rated thrust. The cap facets'
        right-hand sides scale exactly (their vertices lie on the ball |u_i| = f_max); tilt
        and minimum-thrust rows, and the fallback chain's closed-form clip, are unchanged.

        Raises:
            ValueError: not two factors in (0, 1].
        """
        s = np.asarray(scale, dtype=float)
        if s.shape != (2,) or not np.all((s > 0.0) & (s <= 1.0)):
            raise ValueError(f"thrust cap scale must be two numbers in (0, 1]; got {scale!r}")
        for i in range(2):
            self._b[self._cap_rows[i]] = self._b_cap[i] * s[i]
        self._cap_scale = (float(s[0]), float(s[1]))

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
        g_nom, active_nom = np.empty(self._m), np.empty(self._m, dtype=np.bool_)
        code, gmax = self._prepare(u_nom, q_raw, w_raw, g_nom, active_nom)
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
            code, gmax = self._prepare(u_nom, q_raw, w_raw, g_nom, active_nom)
        q = self._q
        status_ok = ProjectionStatus.INVALID_INPUT if invalid else ProjectionStatus.SOLVED
        fb_ok = "hover_command" if invalid else None
        if self.config.skip_if_feasible and gmax <= 0.0:
            # Every row holds at u_nom: no slack, no duals, no correction, no violation;
            # the row values came with the check (``prepare_cycle``).
            ev = _Eval(u_nom.copy(), g_nom, np.zeros(self._m), active_nom,  # never alias input
                       np.zeros(self._n_soft), 0.0, 0.0, 0.0)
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
        u = float_array(u_proposed)
        if u.shape != (2, 3) and u.shape != (6,):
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
        q_raw = float_array(q_raw)
        w_raw = float_array(w_raw)
        if q_raw.shape != (2, 3) or w_raw.shape != (2, 3):
            for arr, name in zip((q_raw, w_raw), names, strict=True):
                if arr.shape != (2, 3):
                    raise ValueError(f"{name} must have shape (2, 3); got {arr.shape}")
        return u, q_raw, w_raw, names

    def _prepare(self, u: np.ndarray, q_raw: np.ndarray, w_raw: np.ndarray,
                 g_nom: np.ndarray, active_nom: np.ndarray) -> tuple[int, float]:
        """Sanitise the inputs, build this cycle's rows, their values ``g_nom`` (m,) at u
        (N) and ``active_nom``, and the solver data (one kernel).

        Returns (problem bit mask, 0 if the inputs are usable; max_r g_r(u) in N).
        """
        return prepare_cycle(u, q_raw, w_raw, *self._prepare_args, g_nom, active_nom)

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
        h = float_array(h)
        if h.shape != (6, 6):
            raise ValueError(f"H must have shape (6, 6); got {h.shape}")
        if same_values(h, self._h_last):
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
        self._cst[:] = (self._scale, self._scale * lam, self.config.active_tol_n)

    def _run(self) -> tuple[SolverResult, float]:
        t = time.perf_counter()
        try:
            res = self._backend.solve(self._p, self._p_dirty, self._c, self._g, self._hl,
                                      self._hu)
            self._p_dirty = False
        except Exception as exc:  # a safety filter must not raise inside the control loop
            zero = np.zeros(self._ms)
            res = SolverResult(np.full(self._n, np.nan), zero, zero, False, False,
                          f"solver error: {type(exc).__name__}: {exc}", 0)
        return res, time.perf_counter() - t

    def _evaluate(self, u: np.ndarray, u_nom: np.ndarray, res: SolverResult | None,
                  rows: np.ndarray, zero_slack: bool = False) -> _Eval:
        """Named-row evaluation of a candidate ``u`` (6,) N (and the solver's duals)."""
        m = self._m
        g = np.empty(m)
        mu = np.empty(m)
        active = np.empty(m, dtype=np.bool_)
        slack = np.empty(self._n_soft)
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
        viol_rows, viol_all, corr = evaluate_rows(
            self._a, self._b, u, u_nom, x, zl, zu, signed, not zero_slack, rows,
            *self._rows_args, g, mu, active, slack)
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
        info = ProjectionInfo(  # positional, in field order (keywords cost ~1 us per cycle)
            status, solved, fallback, solver_status, self.config.backend, iters, solve_time,
            ev.active, tuple(compress(self.names, ev.active.tolist())), ev.mu, ev.slack,
            ev.corr, ev.viol_all, ev.g, self._a.copy(), self._b.copy(), message)
        return ev.u.reshape(2, 3), info
