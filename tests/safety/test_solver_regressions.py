"""Deterministic regressions of the QP solvers on states hypothesis found.

Each case is a strictly feasible command: every row (soft ones with zero slack) holds with
a margin, so the QP's answer is ``u_nom`` itself. With the feasible fast path off the solver
must still find it. piqp with fraction-to-boundary 0.999 jammed on these states (a row
inactive at the optimum, but only ~0.2 N from it, pulled the iterates against its
boundary; PIQP_MAX_ITER_REACHED after 100 iterations and the answer went to the relaxed
QP). The premise is checked with the independent reference rows, not the projector's.
"""

from __future__ import annotations

import numpy as np
import pytest
from safety_reference import reference_rows, stack

from slung_env.model import SystemParams
from slung_env.safety import ProjectionConfig, ProjectionStatus, SafetyProjector

PARAMS = SystemParams()

CASES = {
    # test_strictly_feasible_command_is_unchanged[False-piqp] at the shield's former CBF
    # gains (25, 10): q, w as reported (8 digits), u_nom = Chebyshev centre + margin/2 e3.
    "former-gains": (
        {"cbf_k0_per_s2": 25.0, "cbf_k1_per_s": 10.0},
        [[-0.12062616, 0.12491205, 0.98480775], [0.45679494, -0.62872429, 0.62932039]],
        [[0.0, 0.49602585, -0.06291543], [-0.0, 0.0, 0.0]],
        [-10.433522861616643, 10.433522861616648, 19.716761269905685, 0.0, 0.0,
         19.423218906871124],
    ),
    # The same property at the default gains (225, 30), found by the property test's own
    # strategies (seed 12345, 1500 examples; 3 of them jammed, all on this state).
    "default-gains": (
        {},
        [[0.7973230632180083, 1.3915912655241283e-07, 0.6035527589702765],
         [0.7970984504787649, 0.5436977677415039, 0.2627295141343232]],
        [[-0.0005642878333511418, 1.071366259172217, 0.0007452051320230835],
         [-3.337855866022399e-151, 7.096401717835581e-152, 8.658220104904135e-151]],
        [3.515291452155827, 2.737050295268527e-125, 5.788979552237089,
         -0.41953163312078556, 3.904341934109108e-151, 31.738127987389227],
    ),
}


def _case(name: str):
    cfg, q, w, u_nom = CASES[name]
    return cfg, np.array(q), np.array(w), np.array(u_nom)


@pytest.mark.parametrize("daqp_first", [False, True])
@pytest.mark.parametrize("refine", ["daqp", "none"])
@pytest.mark.parametrize("name", list(CASES))
def test_piqp_finds_a_strictly_feasible_command(name, refine, daqp_first):
    cfg, q, w, u_nom = _case(name)
    proj = SafetyProjector(PARAMS, ProjectionConfig(backend="piqp", skip_if_feasible=False,
                                                    refine=refine, daqp_first=daqp_first,
                                                    **cfg))
    a, b = stack(reference_rows(PARAMS, proj.config, q, w))
    assert (a @ u_nom - b).max() < -1e-3  # premise: strictly inside every row
    u, info = proj.project((q, w), u_nom)
    assert info.status is ProjectionStatus.SOLVED, info.message
    # daqp_first: daqp answers these (piqp is not called); else piqp must.
    assert info.solver_status == ("DAQP_EXITFLAG_1" if daqp_first else "PIQP_SOLVED")
    # The jam ran to max_iter (100); a healthy solve of this 10-variable QP takes ~10.
    assert info.iterations <= 30, info.iterations
    np.testing.assert_allclose(u.ravel(), u_nom, atol=1e-6 if refine == "daqp" else 1e-5)
