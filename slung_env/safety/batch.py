"""``BatchedProjector``: N ``SafetyProjector``s whose feasibility check is one kernel call.

A projector's cycle first builds its rows at the measured state and checks whether the
proposed command already satisfies all of them (the feasible fast path,
``ProjectionConfig.skip_if_feasible``); only then does a QP run. ``check`` does the first
part for N projectors at once (``qp_kernels.cycle_rows_all``, the single projector's
``cycle_rows`` over the rows), writing each projector's rows into its own buffers (bound
with ``SafetyProjector.bind_row_buffers``), so a projector left on the fast path is in the
state its own ``project`` would have left it in. The caller projects the others one by one.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from slung_env.safety.projection import SafetyProjector
from slung_env.safety.qp_kernels import cycle_rows_all

__all__ = ["BatchedProjector"]


class BatchedProjector:
    """The fast-path check of N projectors of one nominal model and one configuration.

    Args:
        projectors: the N projectors (their row buffers are rebound to this batch's).

    Raises:
        ValueError: no projectors, or projectors of different models or settings (their
            rows could not be built by one call).
    """

    def __init__(self, projectors: Sequence[SafetyProjector]) -> None:
        if not projectors:
            raise ValueError("projectors must hold at least one SafetyProjector")
        p0 = projectors[0]
        con0 = p0.constraints
        for j, p in enumerate(projectors[1:], start=1):
            con = p.constraints
            same = (p.config == p0.config and con.n_actuator_rows == con0.n_actuator_rows
                    and p.names == p0.names
                    and all(np.array_equal(x, y) for x, y in (
                        (con._m_uav, con0._m_uav), (con._length, con0._length),
                        (con._consts, con0._consts))))
            if not same:
                raise ValueError(f"projectors[{j}] has another model or configuration than "
                                 "projectors[0]; a batch shares one")
        n, m = len(projectors), p0.n_rows
        self.projectors = list(projectors)
        self.a = np.empty((n, m, 6))
        self.b = np.empty((n, m))
        for k, p in enumerate(self.projectors):
            p.bind_row_buffers(self.a[k], self.b[k])
        self.skip_if_feasible = bool(p0.config.skip_if_feasible)
        self.active_tol_n = float(p0.config.active_tol_n)
        self._consts = (con0._m_uav, con0._length, con0._consts)
        self._k_act = con0.n_actuator_rows
        self._q, self._w = np.empty((2, 3)), np.empty((2, 3))
        #: (N, m) row values A u - b (N) and activity of the last ``check``
        self.g_nom = np.zeros((n, m))
        self.active_nom = np.zeros((n, m), dtype=np.bool_)
        #: (N,) input problem bit masks (``qp_kernels.sanitize_state``; 0: usable)
        self.codes = np.zeros(n, dtype=np.int64)
        self._gmax = np.zeros(n)

    def check(self, thrust_w: np.ndarray, cable_dir: np.ndarray, cable_omega_w: np.ndarray,
              run: np.ndarray) -> np.ndarray:
        """Build the rows of every projector k with ``run[k]`` and check its command.

        Args:
            thrust_w: (N, 2, 3) proposed commands (N); cable_dir, cable_omega_w: (N, 2, 3)
                measured q_i and w_i (rad/s); run: (N,) bool.

        Returns:
            (N,) bool: the projectors that need their full ``project`` (a row violated, an
            unusable input, or no fast path configured); the others' command is feasible
            as proposed, with the row values in ``g_nom`` and ``active_nom``.
        """
        u = np.ascontiguousarray(thrust_w, dtype=np.float64).reshape(-1, 6)
        m_uav, length, consts = self._consts
        self.codes[:] = 0
        cycle_rows_all(u, np.ascontiguousarray(cable_dir, dtype=np.float64),
                       np.ascontiguousarray(cable_omega_w, dtype=np.float64), run, self._q,
                       self._w, m_uav, length, consts, self.a, self.b, self._k_act,
                       self.active_tol_n, self.g_nom, self.active_nom, self.codes, self._gmax)
        if not self.skip_if_feasible:
            return run.copy()
        return run & ((self.codes != 0) | (self._gmax > 0.0))
