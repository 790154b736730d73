"""Slow adaptive tuning of the QP weight H and the DEA gains (paper 3.3, design §7).

Every ``period_cycles`` control cycles:

    E        = V_DEA(z) + alpha / 2 |e|^2                  (tracking energy)
    Upsilon  = A_ineq^T diag(mu) A_ineq                    (constraint activity, QP duals)
    H       <- Proj_SPD[ H + rho_H (E I + gamma Upsilon) - sigma_H (H - H_0) ]
    lambda  <- Proj[ lambda + rho_K E - sigma_K (lambda - 1) ]

``V_DEA(z) = z^T P z`` with ``P`` solving the Lyapunov equation ``A_cl^T P + P A_cl = -I``
of the DEA's designed closed-loop error dynamics ``dz/dt = A_cl z`` (``A_c - B_c K_e``), so
E grows with the error chain in the metric the DEA itself decreases.

The gain update of design §7 (``K_e <- Proj[K_e + rho_K E G - sigma_K K_e]``) is realised
through one scalar, the pole-bandwidth scale ``lambda``: the DEA places every channel's
poles at ``lambda`` times its nominal poles, so ``K_e(lambda)`` is Hurwitz for every
``lambda > 0`` and the projection onto ``[lambda_min, lambda_max]`` keeps a stability
margin of ``lambda_min`` times the slowest nominal pole. Leakage terms pull H and lambda
back to their nominal values (the ``sigma`` terms; we leak towards the nominal value
rather than towards zero so that without error the tuning returns to the design).
Physical limits are never touched: only the weight of the correction and the gains
change.

Calibration of the defaults: at steady state ``lambda - 1 = (rho_k / sigma_k) E`` (0.2 E)
and ``H - H_0 = (rho_h / sigma_h)(E I + gamma Upsilon)``. Measured with the DEA in MuJoCo,
nominal tracking gives E < 0.2 (figure-eight: V_DEA median 0.07, max 0.16; staircase max
0.04) and a gusty run with a heavier payload E ~ 5-12. E below the dead zone (0.3) is
ignored, so nominal flight runs the designed gains exactly, while a persistent disturbance
drives the bandwidth to ``bandwidth_max`` = 1.2 within a few seconds (time constant
``period / sigma_k`` = 2.5 s). Fixed scales measured on the gust-heavy staircase with the
DEA: RMSE z 0.152 / 0.124 / 0.102 / 0.086 m at 0.9 / 1.0 / 1.1 / 1.2, all stable; on the
nominal figure-eight a fixed 1.1 doubles the error (0.017 vs 0.008 m) and 1.25 diverges over
60 s, which is why nominal energies must not raise the scale (the dead zone) and the cap
stays at 1.2.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import scipy.linalg

from slung_env.config import dataclass_from_mapping

__all__ = ["AdaptationConfig", "AdaptiveTuner", "lyapunov_matrix"]


@dataclasses.dataclass(frozen=True)
class AdaptationConfig:
    """Adaptive tuning settings (design §7).

    Attributes:
        period_cycles: update every this many control cycles (slow timescale).
        alpha: weight of |e|^2 in E (1/m^2 units folded into E, dimensionless).
        rho_h: learning rate of H.
        gamma: weight of the constraint-activity matrix Upsilon.
        sigma_h: leakage of H towards its nominal value.
        h_min, h_max: eigenvalue bounds of H.
        rho_k: learning rate of the bandwidth scale.
        sigma_k: leakage of the bandwidth scale towards 1.
        bandwidth_min, bandwidth_max: bounds of the bandwidth scale lambda.
        energy_cap: E is clipped to this before use (robustness to transients).
        energy_deadzone: E below this is treated as 0 (the classic dead-zone modification:
            no adaptation on the small errors of nominal tracking).
    """

    period_cycles: int = 10
    alpha: float = 50.0
    rho_h: float = 0.005
    gamma: float = 1.0
    sigma_h: float = 0.02
    h_min: float = 0.2
    h_max: float = 20.0
    rho_k: float = 0.004
    sigma_k: float = 0.02
    bandwidth_min: float = 0.9
    bandwidth_max: float = 1.2
    energy_cap: float = 10.0
    energy_deadzone: float = 0.3

    def __post_init__(self) -> None:
        o = "AdaptationConfig"
        if not (isinstance(self.period_cycles, int) and self.period_cycles >= 1):
            raise ValueError(f"{o}.period_cycles must be an integer >= 1; "
                             f"got {self.period_cycles!r}")
        for name in ("alpha", "rho_h", "gamma", "sigma_h", "rho_k", "sigma_k", "energy_cap",
                     "energy_deadzone"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0):
                raise ValueError(f"{o}.{name} must be a finite number >= 0; got {v!r}")
        for name in ("sigma_h", "sigma_k"):
            if getattr(self, name) > 1:
                raise ValueError(f"{o}.{name} must be in [0, 1]; got {getattr(self, name)!r}")
        if not (0 < self.h_min <= self.h_max and math.isfinite(self.h_max)):
            raise ValueError(f"{o}.h_min, h_max must satisfy 0 < h_min <= h_max < inf; "
                             f"got {self.h_min!r}, {self.h_max!r}")
        if not (0 < self.bandwidth_min <= 1.0 <= self.bandwidth_max
                and math.isfinite(self.bandwidth_max)):
            raise ValueError(f"{o}.bandwidth_min, bandwidth_max must satisfy 0 < min <= 1 <= "
                             f"max < inf; got {self.bandwidth_min!r}, {self.bandwidth_max!r}")

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> AdaptationConfig:
        return dataclass_from_mapping(cls, data, "adaptation")


def lyapunov_matrix(closed_loop: np.ndarray) -> np.ndarray:
    """P solving A^T P + P A = -I for a Hurwitz closed-loop error matrix A (n, n)."""
    a = np.asarray(closed_loop, dtype=float)
    if a.ndim != 2 or a.shape[0] != a.shape[1]:
        raise ValueError(f"closed-loop matrix must be square; got shape {a.shape}")
    if np.max(np.linalg.eigvals(a).real) >= 0:
        raise ValueError("closed-loop error matrix is not Hurwitz")
    p = scipy.linalg.solve_continuous_lyapunov(a.T, -np.eye(len(a)))
    return 0.5 * (p + p.T)


_EYE6 = np.eye(6)
_EYE6.flags.writeable = False


def _project_spd(h: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """Symmetrise and clip the eigenvalues of h into [lo, hi]."""
    h = 0.5 * (h + h.T)
    vals, vecs = np.linalg.eigh(h)
    # minimum(maximum()) is np.clip's definition without its ~3 us of Python dispatch.
    out = (vecs * np.minimum(np.maximum(vals, lo), hi)) @ vecs.T
    return 0.5 * (out + out.T)  # exact symmetry (the QP solver requires it)


class AdaptiveTuner:
    """State of the slow adaptation: the QP weight H and the DEA bandwidth scale.

    Args:
        config: adaptation settings.
        h_nominal: (6, 6) nominal QP weight H_0.
        closed_loop: (n, n) designed error dynamics A_cl of the error chain z (for V_DEA).
        position_indices: indices in z of the payload position errors (for |e|^2).
    """

    def __init__(self, config: AdaptationConfig, h_nominal: np.ndarray,
                 closed_loop: np.ndarray, position_indices: Sequence[int]) -> None:
        self.config = config
        self.h_nominal = _project_spd(np.asarray(h_nominal, dtype=float), config.h_min,
                                      config.h_max)
        self._p = lyapunov_matrix(closed_loop)
        self._pos = np.asarray(position_indices, dtype=int)
        self.reset()

    def reset(self) -> None:
        self.h = self.h_nominal.copy()
        self.bandwidth = 1.0
        self.energy = 0.0
        self._cycle = 0
        self._upsilon = np.zeros((6, 6))
        self._n_upsilon = 0

    def energy_of(self, error_chain: np.ndarray) -> float:
        """E = V_DEA(z) + alpha/2 |e|^2 for the error chain z (n,)."""
        z = np.asarray(error_chain, dtype=float)
        e = z[self._pos]
        return float(z @ self._p @ z) + 0.5 * self.config.alpha * float(e @ e)

    def observe(self, error_chain: np.ndarray, upsilon: np.ndarray | None) -> bool:
        """Record one control cycle; every ``period_cycles`` update H and lambda.

        Args:
            error_chain: (n,) the DEA's error chain z this cycle.
            upsilon: (6, 6) A^T diag(mu) A of this cycle's QP, or None.

        Returns:
            True when an update happened this cycle.
        """
        if upsilon is not None:
            self._upsilon += upsilon
            self._n_upsilon += 1
        self._cycle += 1
        if self._cycle % self.config.period_cycles:
            return False
        c = self.config
        raw = self.energy_of(error_chain)
        energy = min(raw, c.energy_cap) if raw > c.energy_deadzone else 0.0
        self.energy = energy
        ups = self._upsilon / max(self._n_upsilon, 1)
        # Duals are in the solver's units; normalise so gamma is scale-free.
        norm = np.linalg.norm(ups)
        if norm > 0:
            ups = ups / norm
        step = (c.rho_h * (energy * _EYE6 + c.gamma * ups)
                - c.sigma_h * (self.h - self.h_nominal))
        self.h = _project_spd(self.h + step, c.h_min, c.h_max)
        lam = self.bandwidth + c.rho_k * energy - c.sigma_k * (self.bandwidth - 1.0)
        self.bandwidth = float(min(max(lam, c.bandwidth_min), c.bandwidth_max))
        self._upsilon[:] = 0.0
        self._n_upsilon = 0
        return True
