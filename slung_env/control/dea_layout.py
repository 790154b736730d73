"""Flat-array layouts and status codes of the DEA kernels (``dea_kernels``).

The compiled law takes and returns flat float64 vectors; ``CONST`` and ``OUT`` name their
slices once. The kernels return ``DEAStatus`` values as plain ints (numba), the Python side
wraps them: 1..9 invalid input (the caller raises ValueError), >= 20 a singular
configuration (the caller falls back, ok=False).
"""

from __future__ import annotations

import enum

import numpy as np

__all__ = [
    "DEAStatus",
    "STATUS_OK",
    "STATUS_NONFINITE_POS",
    "STATUS_NONFINITE_VEL",
    "STATUS_NONFINITE_Q",
    "STATUS_NONFINITE_W",
    "STATUS_NONFINITE_REF",
    "STATUS_NONFINITE_EXT",
    "STATUS_ZERO_Q",
    "STATUS_NONFINITE_ROT",
    "STATUS_NONFINITE_ROTOR",
    "STATUS_CABLE1_HORIZONTAL",
    "STATUS_CABLE2_HORIZONTAL",
    "STATUS_COLLINEAR",
    "STATUS_DECOUPLING",
    "STATUS_TENSION1",
    "STATUS_FORMATION",
    "STATUS_NONFINITE_RESULT",
    "CONST",
    "CONST_SIZE",
    "OUT",
    "OUT_SIZE",
    "pack_constants",
]


class DEAStatus(enum.IntEnum):
    """Result of one DEA kernel evaluation."""

    OK = 0
    NONFINITE_POS = 1
    NONFINITE_VEL = 2
    NONFINITE_Q = 3
    NONFINITE_W = 4
    NONFINITE_REF = 5
    NONFINITE_EXT = 6
    ZERO_Q = 7
    NONFINITE_ROT = 8
    NONFINITE_ROTOR = 9
    CABLE1_HORIZONTAL = 20
    CABLE2_HORIZONTAL = 21
    COLLINEAR = 22
    DECOUPLING = 23
    TENSION1 = 24
    FORMATION = 25
    NONFINITE_RESULT = 26

    @property
    def is_input_error(self) -> bool:
        """True for invalid input (1..19), False for OK and singular configurations."""
        return 0 < self < 20


# Plain ints for the compiled code (numba treats module globals as compile-time constants).
STATUS_OK = int(DEAStatus.OK)
STATUS_NONFINITE_POS = int(DEAStatus.NONFINITE_POS)
STATUS_NONFINITE_VEL = int(DEAStatus.NONFINITE_VEL)
STATUS_NONFINITE_Q = int(DEAStatus.NONFINITE_Q)
STATUS_NONFINITE_W = int(DEAStatus.NONFINITE_W)
STATUS_NONFINITE_REF = int(DEAStatus.NONFINITE_REF)
STATUS_NONFINITE_EXT = int(DEAStatus.NONFINITE_EXT)
STATUS_ZERO_Q = int(DEAStatus.ZERO_Q)
STATUS_NONFINITE_ROT = int(DEAStatus.NONFINITE_ROT)
STATUS_NONFINITE_ROTOR = int(DEAStatus.NONFINITE_ROTOR)
STATUS_CABLE1_HORIZONTAL = int(DEAStatus.CABLE1_HORIZONTAL)
STATUS_CABLE2_HORIZONTAL = int(DEAStatus.CABLE2_HORIZONTAL)
STATUS_COLLINEAR = int(DEAStatus.COLLINEAR)
STATUS_DECOUPLING = int(DEAStatus.DECOUPLING)
STATUS_TENSION1 = int(DEAStatus.TENSION1)
STATUS_FORMATION = int(DEAStatus.FORMATION)
STATUS_NONFINITE_RESULT = int(DEAStatus.NONFINITE_RESULT)

class _Layout:
    """Named slices of a flat float64 vector."""

    def __init__(self, fields: list[tuple[str, int]]) -> None:
        start = 0
        self.slices: dict[str, slice] = {}
        for name, n in fields:
            self.slices[name] = slice(start, start + n)
            setattr(self, name, start)
            start += n
        self.size = start


# The kernel output vector (a fresh array per call).
OUT = _Layout([
    ("u", 6),            # (2,3) thrust vectors u_i (N)
    ("ext_next", 7),     # [mu_1, mu_2, dmu_1, dmu_2, ie_x, ie_y, ie_z] after one period
    ("ext", 7),          # the controller state used in this evaluation
    ("nu", 2),           # virtual inputs ddmu_i (N/s^2)
    ("u_perp", 6),       # (2,3) perpendicular thrust components (N)
    ("thrust_rate", 6),  # (2,3) d u_i / dt along the closed-loop model flow (N/s), see dea_law
    ("z", 18),           # error chain: x, y, z (4 derivatives each), q2x, q2y, q1x (2 each)
    ("ie", 3),           # integral of the payload position error (m s); right after z
    ("tension", 2),      # model tensions T_i = mu_i - m_i q_i.h (N)
    ("margins", 5),      # [q1z, q2z, |q1 x q2|, |det[q1,q2,n1]|, T1]
    ("q_ref", 6),        # (2,3) formation reference and its derivatives
    ("dq_ref", 6),
    ("ddq_ref", 6),
])
OUT_SIZE = OUT.size

# The constant vector: physics, singularity thresholds, hover formation, gains.
#   phys = [m_1, m_2, m_L, L_1, L_2, g]
#   lim  = [min q_i.e3, min |q_1 x q_2|, min |det[q_1, q_2, n_1]|, min T_1 (N), min |h_ref|]
#   kp   = (3,5) payload gains [k_I, k_0..k_3] per axis (k_I = 0: no integral action)
#   kq   = (3,2) [c_0, c_1] for q_2x, q_2y, q_1x
CONST = _Layout([("phys", 6), ("lim", 5), ("q_hover", 6), ("kp", 15), ("kq", 6)])
CONST_SIZE = CONST.size


def pack_constants(phys, lim, q_hover, kp, kq) -> np.ndarray:
    """The constant vector of the kernels (layout ``CONST``)."""
    parts = [np.asarray(x, dtype=np.float64).ravel() for x in (phys, lim, q_hover, kp, kq)]
    c = np.ascontiguousarray(np.concatenate(parts))
    if c.size != CONST_SIZE:
        raise ValueError(f"constant vector must have {CONST_SIZE} entries; got {c.size}")
    return c

