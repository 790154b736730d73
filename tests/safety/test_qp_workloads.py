"""The QP workloads: unit cable directions, angular velocities perpendicular to them,
reproducible from the generator, and an unknown name refused."""

import numpy as np
import pytest

from slung_env.model import SystemParams
from slung_env.safety.qp_workloads import WORKLOAD_NAMES, make_workload

PARAMS = SystemParams()


@pytest.mark.parametrize("name", WORKLOAD_NAMES)
def test_states_are_cable_states(name):
    cases = make_workload(name, 50, PARAMS, np.random.default_rng(0))
    assert len(cases) == 50
    for q, w, u in cases:
        assert q.shape == w.shape == u.shape == (2, 3)
        np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-12)
        np.testing.assert_allclose(np.einsum("ij,ij->i", q, w), 0.0, atol=1e-12)
    again = make_workload(name, 50, PARAMS, np.random.default_rng(0))
    assert all(np.array_equal(a[2], b[2]) for a, b in zip(cases, again, strict=True))


def test_unknown_workload_is_named():
    with pytest.raises(ValueError, match="'hoover'.*hover, perturbed, sequence"):
        make_workload("hoover", 1, PARAMS, np.random.default_rng(0))
