"""The QP solvers behind ``SafetyProjector`` (the only module importing piqp and daqp).

Both backends solve the scaled problem ``min 1/2 x'Px + c'x  s.t.  h_l <= G x <= h_u``
(``slung_env.safety.projection`` builds it), are set up once and then only updated each
cycle (dimensions and sparsity never change), and return a ``SolverResult``.
"""

from __future__ import annotations

from typing import NamedTuple

import daqp
import numpy as np
import piqp

from slung_env.safety.projection_config import ProjectionConfig
from slung_env.safety.qp_kernels import polish_active_set

__all__ = ["BACKEND_CLASSES", "DAQP_INF", "DaqpBackend", "PiqpBackend", "SolverResult"]

DAQP_INF = 1e30  # daqp's own infinite bound (DAQP_INF)


class SolverResult(NamedTuple):
    """One solve of the scaled problem (multipliers of the scaled problem)."""

    x: np.ndarray       # (n,) scaled primal
    z_l: np.ndarray     # (m_s,) multipliers of the lower bounds (>= 0), scaled problem
    z_u: np.ndarray     # (m_s,) multipliers of the upper bounds (>= 0)
    signed: bool        # True: z_u holds one signed multiplier per row (> 0: upper bound)
    ok: bool
    status: str
    iterations: int


class PiqpBackend:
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
              h_l: np.ndarray, h_u: np.ndarray) -> SolverResult:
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
                polished = polish_active_set(p, c, g, h_l, h_u, x, z_l, z_u, 8, self._x_p, self._lam)
            except Exception:  # singular KKT system: keep the interior-point answer
                polished = False
            if polished:  # (the buffers are only read before the next solve)
                return SolverResult(self._x_p, self._lam, self._lam, True, True, status.name,
                               int(r.info.iter))
        return SolverResult(x, z_l, z_u, False, ok, status.name, int(r.info.iter))


class DaqpBackend:
    """daqp.Model: set up once; ``update`` without ``sense`` keeps the previous working set,
    so each cycle is warm-started from the last active set."""

    inf = DAQP_INF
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
              h_l: np.ndarray, h_u: np.ndarray) -> SolverResult:
        if not p_changed:
            flag = self._model.update(f=c, A=g, bupper=h_u, blower=h_l)
        else:
            flag = self._model.update(H=np.ascontiguousarray(p), f=c, A=g, bupper=h_u,
                                      blower=h_l)
        if flag < 0:
            zero = np.zeros(self._m)
            return SolverResult(np.full(c.size, np.nan), zero, zero, True, False,
                           f"DAQP_UPDATE_{flag}", 0)
        x, _, exitflag, info = self._model.solve()
        lam = info["lam"]
        return SolverResult(x, lam, lam, True, exitflag == 1, f"DAQP_EXITFLAG_{exitflag}",
                       int(info["iterations"]))


BACKEND_CLASSES = {"piqp": PiqpBackend, "daqp": DaqpBackend}
