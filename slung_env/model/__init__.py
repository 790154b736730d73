"""Parameters, the MuJoCo model builder and the analytic payload-layer model."""

from slung_env.model.params import (
    CableParams,
    InnerLoopParams,
    LimitParams,
    PayloadParams,
    QuadrotorParams,
    RateParams,
    SystemParams,
    from_dict,
)
from slung_env.model.payload_dynamics import PayloadLayerModel

__all__ = [
    "CableParams",
    "InnerLoopParams",
    "LimitParams",
    "PayloadParams",
    "QuadrotorParams",
    "RateParams",
    "SystemParams",
    "from_dict",
    "PayloadLayerModel",
]
