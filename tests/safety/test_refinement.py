"""piqp + daqp refinement returns daqp's exact active-set answer; the default (daqp warm
first, piqp + refinement when daqp fails) returns the same optimum."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st
from safety_reference import commands, taut_states

from slung_env.model import LimitParams, SystemParams
from slung_env.safety import ProjectionConfig, SafetyProjector
from slung_env.safety.qp_workloads import make_workload

PARAMS = SystemParams()


def test_refined_piqp_is_the_exact_active_set_solution():
    refined = SafetyProjector(PARAMS, ProjectionConfig(daqp_first=False))  # piqp + daqp
    plain = SafetyProjector(PARAMS, ProjectionConfig(refine="none", daqp_first=False))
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


class _FailEvery:
    """Wraps a ``_DaqpModel``: every k-th of the solves that come before piqp (those started
    from the backend's empty working set ``first_sense``) reports a failure."""

    def __init__(self, model, first_sense, k: int) -> None:
        self.model, self.first_sense, self.k = model, first_sense, k
        self.calls = self.failed = 0

    def __getattr__(self, name):
        return getattr(self.model, name)

    def solve(self, p, c, g, h_l, h_u, sense=None):
        res = self.model.solve(p, c, g, h_l, h_u, sense)
        if sense is self.first_sense:
            self.calls += 1
            if self.calls % self.k == 0:
                self.failed += 1
                return res._replace(ok=False, status="DAQP_EXITFLAG_-4")
        return res


@pytest.mark.parametrize("refine", ["daqp", "none"])
def test_daqp_first_is_the_refined_optimum_and_falls_back_to_piqp(refine):
    """The default answers with daqp (before piqp); where daqp fails
    piqp (+ refinement) answers, with the cost weight H of that cycle even when H changed
    on cycles only daqp solved. With the refinement every answer is the refined piqp
    answer to 1e-8 N; without it a fallback cycle is piqp's own answer (same data, same
    result) and a daqp cycle lies within piqp's tolerance of it."""
    first = SafetyProjector(PARAMS, ProjectionConfig(refine=refine))
    other = SafetyProjector(PARAMS, ProjectionConfig(refine=refine, daqp_first=False))
    assert first.config.backend == "piqp" and first.config.daqp_first
    spy = _FailEvery(first._backend._daqp, first._backend._zero_sense, 3)
    first._backend._daqp = spy
    rng = np.random.default_rng(5)
    statuses = set()
    worst = {"DAQP_EXITFLAG_1": 0.0, "PIQP_SOLVED": 0.0}
    for k, (q, w, u) in enumerate(make_workload("perturbed", 300, PARAMS, rng)):
        h = np.diag(rng.uniform(0.5, 2.0, 6)) if k % 7 == 0 else None
        u_f, i_f = first.project((q, w), u, H=h)
        u_o, i_o = other.project((q, w), u, H=h)
        assert i_f.status is i_o.status
        if i_f.solver_status == "skipped":
            continue
        statuses.add(i_f.solver_status)
        worst[i_f.solver_status] = max(worst[i_f.solver_status], float(np.abs(u_f - u_o).max()))
    assert spy.failed > 10 and statuses == {"DAQP_EXITFLAG_1", "PIQP_SOLVED"}
    if refine == "daqp":
        assert max(worst.values()) <= 1e-8
    else:
        assert worst["PIQP_SOLVED"] <= 1e-12
        assert worst["DAQP_EXITFLAG_1"] <= 0.1


_PAIRS: dict = {}


@pytest.mark.parametrize("case", ["default", "cheap-slack", "low-tmax"])
@settings(max_examples=150, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(data=st.data())
def test_daqp_first_equals_piqp_refinement(case, data):
    """Property: the default (daqp first) and piqp + refinement on every solve give the same
    command, slacks, constraint values and stage of the fallback chain, to 1e-8 N, on
    states and commands drawn as in the projection's property tests (each pair of
    projectors reused across examples, as in a control loop)."""
    params = SystemParams(limits=LimitParams(tension_max_n=4.0)) if case == "low-tmax" \
        else PARAMS
    cfg = {} if case == "default" else {"rho": 0.01}
    if case not in _PAIRS:
        _PAIRS[case] = (SafetyProjector(params, ProjectionConfig(**cfg)),
                        SafetyProjector(params, ProjectionConfig(daqp_first=False, **cfg)))
    first, refined = _PAIRS[case]
    q, w = data.draw(taut_states())
    u_nom = data.draw(commands(params))
    h = np.diag(data.draw(st.lists(st.floats(0.1, 20.0), min_size=6, max_size=6)))
    h = h if data.draw(st.booleans()) else None
    u_f, i_f = first.project((q, w), u_nom, H=h)
    u_r, i_r = refined.project((q, w), u_nom, H=h)
    event(f"{i_f.status.value}, {i_f.solver_status}")
    assert i_f.status is i_r.status and i_f.fallback == i_r.fallback
    np.testing.assert_allclose(u_f, u_r, rtol=0, atol=1e-8)
    np.testing.assert_allclose(i_f.slack_n, i_r.slack_n, rtol=0, atol=1e-8)
    np.testing.assert_allclose(i_f.constraint_values_n, i_r.constraint_values_n, rtol=0,
                               atol=1e-8)
