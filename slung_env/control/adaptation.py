"""Slow adaptive tuning of the QP weight H and the DEA gains (paper 3.3, SPEC 7).

Every ``period_cycles`` control cycles:

    E        = V_DEA(z) + alpha / 2 |e|^2                  (tracking energy)
    Upsilon  = A_ineq^T diag(mu) A_ineq                    (constraint activity, QP duals)
    H       <- Proj_SPD[ H + rho_H (E I + gamma Upsilon) - sigma_H (H - H_0) ]
    lambda  <- Proj[ lambda + rho_K E - sigma_K (lambda - 1) ]

``V_DEA(z) = sum_c z_c^T P_c z_c`` with ``P_c`` solving the Lyapunov equation
``A_c^T P + P A_c = -I`` of each output channel's designed error dynamics, so E grows
with the error chain in the metric the DEA itself decreases.

The gain update of SPEC 7 (``K_e <- Proj[K_e + rho_K E G - sigma_K K_e]``) is realised
through one scalar, the pole-bandwidth scale ``lambda``: the DEA places every channel's
poles at ``lambda`` times its nominal poles, so ``K_e(lambda)`` is Hurwitz for every
``lambda > 0`` and the projection onto ``[lambda_min, lambda_max]`` keeps a stability
margin of ``lambda_min`` times the slowest nominal pole. Leakage terms pull H and lambda
back to their nominal values (the ``sigma`` terms; we leak towards the nominal value
rather than towards zero so that without error the tuning returns to the design).
Physical limits are never touched: only the weight of the correction and the gains
change.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import scipy.linalg

__all__ = ["AdaptationConfig", "AdaptiveTuner", "lyapunov_matrices"]


@dataclasses.dataclass(frozen=True)
class AdaptationConfig:
    """Adaptive tuning settings (SPEC 7).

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
    """

    period_cycles: int = 10
    alpha: float = 50.0
    rho_h: float = 0.05
    gamma: float = 0.01
    sigma_h: float = 0.02
    h_min: float = 0.2
    h_max: float = 20.0
    rho_k: float = 0.5
    sigma_k: float = 0.02
    bandwidth_min: float = 0.8
    bandwidth_max: float = 1.6
    energy_cap: float = 1.0

    def __post_init__(self) -> None:
        o = "AdaptationConfig"
        if not (isinstance(self.period_cycles, int) and self.period_cycles >= 1):
            raise ValueError(f"{o}.period_cycles must be an integer >= 1; "
                             f"got {self.period_cycles!r}")
        for name in ("alpha", "rho_h", "gamma", "sigma_h", "rho_k", "sigma_k", "energy_cap"):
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
        names = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(data) - names)
        if unknown:
            raise ValueError(f"adaptation: unknown key(s) {unknown}; allowed: {sorted(names)}")
        return cls(**data)


def lyapunov_matrices(gains: Sequence[np.ndarray]) -> list[np.ndarray]:
    """P_c solving A_c^T P + P A_c = -I for each channel's companion matrix.

    Args:
        gains: per channel, the coefficients (k_0, ..., k_{r-1}) of
            e^(r) + k_{r-1} e^(r-1) + ... + k_0 e = 0.
    """
    out = []
    for k in gains:
        k = np.asarray(k, dtype=float)
        r = len(k)
        a = np.zeros((r, r))
        a[:-1, 1:] = np.eye(r - 1)
        a[-1] = -k
        if np.max(np.linalg.eigvals(a).real) >= 0:
            raise ValueError(f"channel gains {k.tolist()} are not Hurwitz")
        out.append(scipy.linalg.solve_continuous_lyapunov(a.T, -np.eye(r)))
    return out


def _project_spd(h: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """Symmetrise and clip the eigenvalues of h into [lo, hi]."""
    h = 0.5 * (h + h.T)
    vals, vecs = np.linalg.eigh(h)
    out = (vecs * np.clip(vals, lo, hi)) @ vecs.T
    return 0.5 * (out + out.T)  # exact symmetry (the QP solver requires it)


class AdaptiveTuner:
    """State of the slow adaptation: the QP weight H and the DEA bandwidth scale.

    Args:
        config: adaptation settings.
        h_nominal: (6, 6) nominal QP weight H_0.
        channel_gains: nominal per-channel error-dynamics coefficients (for V_DEA).
    """

    def __init__(self, config: AdaptationConfig, h_nominal: np.ndarray,
                 channel_gains: Sequence[np.ndarray]) -> None:
        self.config = config
        self.h_nominal = _project_spd(np.asarray(h_nominal, dtype=float), config.h_min,
                                      config.h_max)
        self._p = lyapunov_matrices(channel_gains)
        self.reset()

    def reset(self) -> None:
        self.h = self.h_nominal.copy()
        self.bandwidth = 1.0
        self.energy = 0.0
        self._cycle = 0
        self._upsilon = np.zeros((6, 6))
        self._n_upsilon = 0

    def energy_of(self, error_chains: Sequence[np.ndarray]) -> float:
        """E = V_DEA(z) + alpha/2 |e|^2 for per-channel error chains (e, de, ...)."""
        v = 0.0
        e2 = 0.0
        for z, p in zip(error_chains, self._p, strict=True):
            z = np.asarray(z, dtype=float)
            v += float(z @ p @ z)
            e2 += float(z[0] ** 2)
        return v + 0.5 * self.config.alpha * e2

    def observe(self, error_chains: Sequence[np.ndarray], upsilon: np.ndarray | None) -> bool:
        """Record one control cycle; every ``period_cycles`` update H and lambda.

        Args:
            error_chains: per output channel, the error and its derivatives.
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
        energy = min(self.energy_of(error_chains), c.energy_cap)
        self.energy = energy
        ups = self._upsilon / max(self._n_upsilon, 1)
        # Duals are in the solver's units; normalise so gamma is scale-free.
        norm = np.linalg.norm(ups)
        if norm > 0:
            ups = ups / norm
        step = (c.rho_h * (energy * np.eye(6) + c.gamma * ups)
                - c.sigma_h * (self.h - self.h_nominal))
        self.h = _project_spd(self.h + step, c.h_min, c.h_max)
        lam = self.bandwidth + c.rho_k * energy - c.sigma_k * (self.bandwidth - 1.0)
        self.bandwidth = float(np.clip(lam, c.bandwidth_min, c.bandwidth_max))
        self._upsilon[:] = 0.0
        self._n_upsilon = 0
        return True
