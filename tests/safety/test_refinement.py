"""piqp + daqp refinement: the default projection returns daqp's exact active-set answer."""

from __future__ import annotations

import math

import numpy as np

from slung_env.model import SystemParams
from slung_env.safety import ProjectionConfig, SafetyProjector
from slung_env.safety.qp_workloads import make_workload

PARAMS = SystemParams()


def test_refined_piqp_is_the_exact_active_set_solution():
    refined = SafetyProjector(PARAMS)                      # safety.yaml: piqp + daqp
    plain = SafetyProjector(PARAMS, ProjectionConfig(refine="none"))
    exact = SafetyProjector(PARAMS, ProjectionConfig(backend="daqp"))
    assert refined.config.backend == "piqp" and refined.config.refine == "daqp"
    worst_plain = worst_refined = 0.0
    for q, w, u in make_workload("perturbed", 300, PARAMS, np.random.default_rng(4)):
        u_r, i_r = refined.project((q, w), u)
        u_p, _ = plain.project((q, w), u)
        u_e, i_e = exact.project((q, w), u)
        if not (i_r.solved and i_e.solved) or i_r.solver_status == "skipped":
            continue
        worst_refined = max(worst_refined, float(np.abs(u_r - u_e).max()))
        worst_plain = max(worst_plain, float(np.abs(u_p - u_e).max()))
        # Exact stationarity of the QP: H (u* - u_nom) + A^T mu = 0 (H = I here). The
        # duals themselves need not match daqp's: at a vertex the active rows can be
        # dependent, and then several multiplier vectors satisfy the KKT conditions.
        assert i_r.duals.min() >= 0.0
        stat = i_r.a_ineq.T @ i_r.duals + (u_r.ravel() - u.ravel())
        assert np.abs(stat).max() <= 1e-8
    assert worst_refined <= 1e-8
    # The refinement is what buys it: piqp alone stops at its interior-point tolerance.
    assert worst_plain > 1e3 * max(worst_refined, 1e-12)
    assert math.isfinite(worst_plain)
