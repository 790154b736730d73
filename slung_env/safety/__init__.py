"""Safety layer: constraint rows and the QP projection (the only package using piqp/daqp).

``SafetyProjector(params, config).project(state, u_proposed, H=None) -> (u_safe, info)``
projects a proposed thrust command (a controller's or a learned policy's) onto the
payload layer's safe set; see ``slung_env.safety.projection`` for the QP, the solver
scaling and the fallback chain, and ``slung_env.safety.constraints`` for the rows and the
polyhedral thrust approximation. ``ProjectionConfig()`` is the one safety configuration
(``configs/controllers/safety.yaml``, ``load_safety_config``) that the fusion controllers
and the ``SafetyProjection`` wrapper share. ``BatchedProjector`` checks the commands of N
projectors in one call (the native vector env's shield).
"""

from slung_env.safety.batch import BatchedProjector
from slung_env.safety.constraints import (
    ConstraintGroup,
    ConstraintRow,
    PayloadConstraints,
    ThrustPolyhedron,
)
from slung_env.safety.projection import (
    ProjectionConfig,
    ProjectionInfo,
    ProjectionStatus,
    SafetyProjector,
)
from slung_env.safety.projection_config import load_safety_config

__all__ = [
    "BatchedProjector",
    "ConstraintGroup",
    "ConstraintRow",
    "PayloadConstraints",
    "ThrustPolyhedron",
    "ProjectionConfig",
    "ProjectionInfo",
    "ProjectionStatus",
    "SafetyProjector",
    "load_safety_config",
]
