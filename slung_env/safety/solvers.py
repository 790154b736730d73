"""The QP solvers behind ``SafetyProjector`` (the only module importing piqp and daqp).

Both backends solve the scaled problem ``min 1/2 x'Px + c'x  s.t.  h_l <= G x <= h_u``
(``slung_env.safety.projection`` builds it), are set up once and then only updated each
cycle (dimensions and sparsity never change), and return a ``SolverResult``.

They pickle: the C++ workspaces are not picklable, so a backend keeps references to the
problem arrays it was set up with (the projector's buffers, which always hold the latest
cycle's data) and is set up again from them on unpickle.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import daqp
import numpy as np
import piqp

from slung_env.arrays import float_array
from slung_env.safety.projection_config import ProjectionConfig
from slung_env.safety.qp_kernels import active_set_guess, daqp_bounds

__all__ = ["BACKEND_CLASSES", "DAQP_INF", "DaqpBackend", "PiqpBackend", "SolverResult"]

DAQP_INF = 1e30  # daqp's own infinite bound (DAQP_INF)
# daqp constraint-sense flags (daqp's ACTIVE and LOWER bits): a warm-start working set.
_DAQP_ACTIVE, _DAQP_LOWER = 1, 2


class SolverResult(NamedTuple):
    """One solve of the scaled problem (multipliers of the scaled problem)."""

    x: np.ndarray       # (n,) scaled primal
    z_l: np.ndarray     # (m_s,) multipliers of the lower bounds (>= 0), scaled problem
    z_u: np.ndarray     # (m_s,) multipliers of the upper bounds (>= 0)
    signed: bool        # True: z_u holds one signed multiplier per row (> 0: upper bound)
    ok: bool
    status: str
    iterations: int


class _Rebuildable:
    """Pickle support: drop the C++ workspace, set it up again from the problem data."""

    _data: tuple[np.ndarray, ...]
    _cfg: ProjectionConfig

    def __getstate__(self) -> dict[str, Any]:
        return {"data": self._data, "cfg": self._cfg, "extra": self._extra_state()}

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__init__(*state["data"], state["cfg"])  # type: ignore[misc]
        self._restore_extra(state["extra"])

    def _extra_state(self) -> Any:
        return None

    def _restore_extra(self, extra: Any) -> None:
        pass


class _DaqpModel:
    """A daqp.Model on the scaled problem, with its working set readable and settable."""

    def __init__(self, p: np.ndarray, c: np.ndarray, g: np.ndarray, h_l: np.ndarray,
                 h_u: np.ndarray, cfg: ProjectionConfig,
                 sense: np.ndarray | None = None) -> None:
        self.m = h_u.size
        self._bu, self._bl = np.empty(self.m), np.empty(self.m)
        self._lam = np.zeros(self.m)
        self.model = daqp.Model()
        self.model.settings = {"primal_tol": cfg.eps_abs, "iter_limit": cfg.max_iter}
        if sense is None:
            sense = np.zeros(self.m, dtype=np.int32)
        flag, _ = self.model.setup(np.ascontiguousarray(p), c, np.ascontiguousarray(g),
                                   *self._bounds(h_l, h_u), sense)
        if flag < 0:
            raise RuntimeError(f"daqp setup failed with exit flag {flag}")

    def _bounds(self, h_l: np.ndarray, h_u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(upper, lower) bounds with +-inf replaced by daqp's infinity."""
        daqp_bounds(h_l, h_u, DAQP_INF, self._bl, self._bu)
        return self._bu, self._bl

    @property
    def sense(self) -> np.ndarray:
        """(m,) daqp working-set flags of the last solve (its warm start for the next)."""
        return np.where(self._lam > 0, _DAQP_ACTIVE,
                        np.where(self._lam < 0, _DAQP_ACTIVE | _DAQP_LOWER, 0)).astype(np.int32)

    def solve(self, p: np.ndarray | None, c: np.ndarray, g: np.ndarray, h_l: np.ndarray,
              h_u: np.ndarray, sense: np.ndarray | None = None) -> SolverResult:
        """Update (``p`` None: keep P; ``sense`` None: warm start from the last working
        set) and solve; multipliers are signed (> 0 upper bound active)."""
        bu, bl = self._bounds(h_l, h_u)
        flag = self.model.update(H=None if p is None else np.ascontiguousarray(p), f=c,
                                 A=float_array(g), bupper=bu, blower=bl,
                                 sense=sense)
        if flag < 0:
            zero = np.zeros(self.m)
            return SolverResult(np.full(c.size, np.nan), zero, zero, True, False,
                                f"DAQP_UPDATE_{flag}", 0)
        x, _, exitflag, info = self.model.solve()
        self._lam = lam = info["lam"]
        return SolverResult(x, lam, lam, True, exitflag == 1, f"DAQP_EXITFLAG_{exitflag}",
                            int(info["iterations"]))


class PiqpBackend(_Rebuildable):
    """piqp.DenseSolver: set up once, then ``update`` (P only when H changed) + ``solve``.

    ``cfg.refine``: ``"none"`` returns piqp's interior-point answer; ``"daqp"`` hands the
    active set piqp identified to daqp as its starting working set and returns daqp's exact
    active-set solution (primal and signed duals) when it solves, else piqp's answer.
    An interior point approaches a face only as sqrt(duality gap); the refinement makes
    the answer a vertex/face solution with exact duals (``benchmarks/bench_qp.py
    --accuracy``; docs/safety.md). Iterations reported are piqp's plus daqp's.

    ``cfg.daqp_first``: before piqp, daqp from an empty working set. The scaled QP is
    strictly convex (P positive definite), so its optimum is unique: when daqp reports
    it, it is the answer piqp + refinement would return (to the solver tolerance), and
    piqp is not called; otherwise piqp (+ refine) answers as above, its iterations added
    to daqp's. Starting empty rather than from the previous cycle's working set keeps
    each answer a function of its cycle's data alone (no dependence on earlier cycles or
    episodes, as with piqp); on random-action steps it also took fewer daqp iterations
    (2.3 against 3.2 mean), since consecutive problems share few active rows.
    """

    inf = np.inf
    # G is laid out row-major, as daqp (asked first) takes it; piqp's dense interface takes
    # column-major and gets a copy on the cycles it runs.
    order = "C"

    def __init__(self, p: np.ndarray, c: np.ndarray, g: np.ndarray, h_l: np.ndarray,
                 h_u: np.ndarray, cfg: ProjectionConfig) -> None:
        self._data, self._cfg = (p, c, g, h_l, h_u), cfg
        self._s = piqp.DenseSolver()
        st = self._s.settings
        st.verbose = False
        st.compute_timings = False
        st.eps_abs = cfg.eps_abs
        st.eps_rel = cfg.eps_abs
        st.eps_duality_gap_abs = cfg.eps_gap
        st.eps_duality_gap_rel = cfg.eps_gap
        st.max_iter = cfg.max_iter
        st.preconditioner_iter = 0  # rows are scaled by us (docs/safety.md)
        # Fraction-to-boundary: piqp's default 0.99. With 0.999 the iterates can jam
        # against a row that is inactive at the optimum but close to it (d_step ~0.03,
        # a 6-iteration cycle until max_iter), even for a strictly feasible u_nom
        # (docs/safety.md; tests/safety/test_solver_regressions.py).
        st.tau = 0.99
        self._sense = np.zeros(h_u.size, dtype=np.int32)
        self._zero_sense = np.zeros(h_u.size, dtype=np.int32)
        self._first = cfg.daqp_first
        self._refine = cfg.refine == "daqp"
        self._daqp = (_DaqpModel(p, c, g, h_l, h_u, cfg) if self._refine or self._first
                      else None)
        self._piqp_p_stale = False  # P changed while only daqp ran: piqp needs it next time
        self._s.setup(np.asfortranarray(p), c, None, None, np.asfortranarray(g), h_l, h_u)

    def solve(self, p: np.ndarray, p_changed: bool, c: np.ndarray, g: np.ndarray,
              h_l: np.ndarray, h_u: np.ndarray) -> SolverResult:
        daqp_iters = 0
        if self._first:
            first = self._daqp.solve(p if p_changed else None, c, g, h_l, h_u,
                                     self._zero_sense)
            if first.ok:
                self._piqp_p_stale |= p_changed
                return first
            daqp_iters = first.iterations
        g_f = np.asfortranarray(g)
        if p_changed or self._piqp_p_stale:
            self._s.update(P=np.asfortranarray(p), c=c, G=g_f, h_l=h_l, h_u=h_u)
            self._piqp_p_stale = False
        else:
            self._s.update(c=c, G=g_f, h_l=h_l, h_u=h_u)
        status = self._s.solve()
        r = self._s.result
        ok = status == piqp.PIQP_SOLVED
        x, z_l, z_u = r.x, r.z_l, r.z_u
        iters = daqp_iters + int(r.info.iter)
        if ok and self._refine:
            active_set_guess(g, h_l, h_u, x, z_l, z_u, self._sense)
            ref = self._daqp.solve(p if p_changed else None, c, g, h_l, h_u, self._sense)
            if ref.ok:
                return ref._replace(status=status.name, iterations=iters + ref.iterations)
        return SolverResult(x, z_l, z_u, False, ok, status.name, iters)


class DaqpBackend(_Rebuildable):
    """daqp.Model: set up once; each cycle is warm-started from the last working set
    (restored too when a pickled backend is rebuilt)."""

    inf = DAQP_INF
    order = "C"

    def __init__(self, p: np.ndarray, c: np.ndarray, g: np.ndarray, h_l: np.ndarray,
                 h_u: np.ndarray, cfg: ProjectionConfig) -> None:
        self._data, self._cfg = (p, c, g, h_l, h_u), cfg
        self._model = _DaqpModel(p, c, g, h_l, h_u, cfg)

    def solve(self, p: np.ndarray, p_changed: bool, c: np.ndarray, g: np.ndarray,
              h_l: np.ndarray, h_u: np.ndarray) -> SolverResult:
        return self._model.solve(p if p_changed else None, c, g, h_l, h_u)

    def _extra_state(self) -> Any:
        return self._model.sense.copy()

    def _restore_extra(self, extra: Any) -> None:
        self._model = _DaqpModel(*self._data, self._cfg, sense=extra)


BACKEND_CLASSES = {"piqp": PiqpBackend, "daqp": DaqpBackend}
