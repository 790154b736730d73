"""Parameters, the MuJoCo model builder and the analytic payload-layer model.

``kernels`` is the compiled model every layer calls; ``PayloadLayerModel`` its numpy
reference (the tests compare them).
"""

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
