"""The rest-to-rest C4 blending polynomial and its use as a time warp.

``sigma(tau)`` on ``tau in [0, 1]`` is the unique degree-9 polynomial with
``sigma(0) = 0``, ``sigma(1) = 1`` and its first four derivatives zero at both
ends; its derivative is ``sigma'(tau) = 630 tau^4 (1 - tau)^4``. A move
``p(t) = p0 + (p1 - p0) sigma((t - t0) / T)`` therefore starts and ends at rest
with zero velocity, acceleration, jerk and snap, so gluing moves and holds gives
a reference whose position and first four derivatives are continuous.

The same polynomial ramps the figure-eight's phase rate (``Figure8Reference``):
``phi'(t) = sigma(t / T_r)`` and ``phi(t) = T_r * Sigma(t / T_r)``, where
``Sigma`` is the antiderivative of ``sigma`` with ``Sigma(0) = 0``,
``Sigma(1) = 1/2``.

The kernels are numba-compiled with explicit signatures, so compilation (or
loading from numba's on-disk cache) happens at import, never inside the first
control cycle.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = [
    "SIGMA_COEFS",
    "SIGMA_INTEGRAL_COEFS",
    "sigma_derivatives",
    "sigma_integral",
]

#: Ascending coefficients of sigma(tau) = 126 t^5 - 420 t^6 + 540 t^7 - 315 t^8 + 70 t^9.
SIGMA_COEFS: np.ndarray = np.array(
    [0.0, 0.0, 0.0, 0.0, 0.0, 126.0, -420.0, 540.0, -315.0, 70.0]
)
SIGMA_COEFS.setflags(write=False)

#: Ascending coefficients of Sigma(tau) = int_0^tau sigma = 21 t^6 - 60 t^7 + 67.5 t^8 ...
SIGMA_INTEGRAL_COEFS: np.ndarray = np.polynomial.polynomial.polyint(SIGMA_COEFS)
SIGMA_INTEGRAL_COEFS.setflags(write=False)


def _derivative_table(coefs: np.ndarray, orders: int) -> np.ndarray:
    """(orders, len(coefs)) ascending coefficients of the 0..orders-1 derivatives, zero-padded."""
    table = np.zeros((orders, coefs.size))
    c = coefs.copy()
    for k in range(orders):
        table[k, : c.size] = c
        c = np.polynomial.polynomial.polyder(c) if c.size > 1 else np.zeros(1)
    return table


# Rows k = 0..4: coefficients of sigma^(k). A module-level constant is frozen into
# the compiled kernel, so the hot path reads no Python objects.
_SIGMA_TABLE = _derivative_table(SIGMA_COEFS, 5)
_SIGMA_INT = np.array(SIGMA_INTEGRAL_COEFS)


@njit("UniTuple(float64, 5)(float64)", cache=True)
def sigma_derivatives(tau: float) -> tuple[float, float, float, float, float]:
    """sigma and its first four derivatives with respect to tau.

    Args:
        tau: normalised time; clipped to [0, 1] (sigma is 0 before, 1 after, at rest).

    Returns:
        (sigma, d sigma/d tau, ..., d^4 sigma/d tau^4) at tau (dimensionless).
    """
    if tau <= 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0
    if tau >= 1.0:
        return 1.0, 0.0, 0.0, 0.0, 0.0
    ncoef = _SIGMA_TABLE.shape[1]
    d0 = 0.0
    d1 = 0.0
    d2 = 0.0
    d3 = 0.0
    d4 = 0.0
    # Horner on every row at once; the zero-padded high coefficients of the derivative
    # rows cost a few multiply-adds, cheaper than a loop bound per row.
    for j in range(ncoef - 1, -1, -1):
        d0 = d0 * tau + _SIGMA_TABLE[0, j]
        d1 = d1 * tau + _SIGMA_TABLE[1, j]
        d2 = d2 * tau + _SIGMA_TABLE[2, j]
        d3 = d3 * tau + _SIGMA_TABLE[3, j]
        d4 = d4 * tau + _SIGMA_TABLE[4, j]
    return d0, d1, d2, d3, d4


@njit("float64(float64)", cache=True)
def sigma_integral(tau: float) -> float:
    """Sigma(tau) = int_0^tau sigma, for tau in [0, 1] (clipped); Sigma(1) = 0.5."""
    if tau <= 0.0:
        return 0.0
    if tau >= 1.0:
        return 0.5
    acc = 0.0
    for j in range(_SIGMA_INT.size - 1, -1, -1):
        acc = acc * tau + _SIGMA_INT[j]
    return acc
