"""Payload references with analytic derivatives and the quasi-static cable formation."""

from slung_env.scenarios.formation import (
    ANTIPODAL_TOL,
    FREE_FALL_TOL,
    formation_reference,
    formation_tension_n,
)
from slung_env.scenarios.references import (
    REFERENCE_NAMES,
    Figure8Reference,
    HoverReference,
    PayloadReference,
    StaircaseReference,
    make_reference,
)

__all__ = [
    "ANTIPODAL_TOL",
    "FREE_FALL_TOL",
    "REFERENCE_NAMES",
    "Figure8Reference",
    "HoverReference",
    "PayloadReference",
    "StaircaseReference",
    "formation_reference",
    "formation_tension_n",
    "make_reference",
]
