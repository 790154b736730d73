"""The paper's fusion controller: DEA nominal tracking + QP projection (+ adaptive tuning).

``FusionController`` with ``adaptation=None`` is the paper's ``DEA`` ablation (DEA + QP,
fixed gains); with an ``AdaptationConfig`` it is ``AT-DEA``. Every cycle:

1. the DEA computes the nominal command ``u_nom`` from the measured state;
2. ``SafetyProjector`` projects it onto thrust, tilt, tension and cable-angle limits
   with weight ``H`` (the fallback chain never raises);
3. the DEA keeps integrating its own extension state (mu_i, dmu_i), unshifted by the
   projection's correction (no anti-windup: docs/safety.md says why), and the thrust-rate
   feed-forward sent with the safe command follows the one rule of
   ``slung_env.safety.feedforward.corrected_thrust_rate``;
4. AT-DEA only: the tuner sees the DEA error chain and the QP's constraint activity
   ``A^T diag(mu) A``; every ``period_cycles`` it updates ``H`` and the DEA bandwidth.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from slung_env.control.adaptation import AdaptationConfig, AdaptiveTuner
from slung_env.control.base import ControlOutput
from slung_env.control.dea import DEAConfig, DEAController
from slung_env.model.params import SystemParams
from slung_env.safety import ProjectionConfig, ProjectionInfo, SafetyProjector
from slung_env.safety.feedforward import corrected_thrust_rate
from slung_env.sim.state import SystemState

__all__ = ["FusionController", "FusionDiagnostics"]

# Positions of the payload position errors in the DEA error chain z (x, y, z blocks of 4).
_POSITION_INDICES = (0, 4, 8)


class FusionDiagnostics(NamedTuple):
    """Per-cycle diagnostics of the fusion controller.

    Attributes:
        dea: the DEA's ``DEADiagnostics`` (error chain, extension states, margins, ...).
        projection: the QP's ``ProjectionInfo`` (status, iterations, duals, slack, ...).
        bandwidth_scale: current DEA pole scale (1 = design; AT-DEA adapts it).
        energy: last tracking energy E of the tuner (0 without adaptation).
        h_diag: (6,) diagonal of the QP weight H in use.
    """

    dea: Any
    projection: ProjectionInfo
    bandwidth_scale: float
    energy: float
    h_diag: np.ndarray


class FusionController:
    """DEA + QP projection, optionally with slow adaptive tuning (AT-DEA).

    Args:
        params: model parameters.
        dea_config: DEA gains and options (``configs/controllers/dea.yaml``).
        projection_config: QP settings; None: ``ProjectionConfig()``, the safety
            configuration file shared with the ``SafetyProjection`` wrapper.
        adaptation: ``AdaptationConfig`` for AT-DEA, None for the fixed-gain DEA.
    """

    def __init__(self, params: SystemParams, dea_config: DEAConfig | None = None,
                 projection_config: ProjectionConfig | None = None,
                 adaptation: AdaptationConfig | None = None) -> None:
        self.params = params
        self.dea = DEAController(params, dea_config)
        self.projector = SafetyProjector(params, projection_config)
        self.name = "at-dea" if adaptation is not None else "dea"
        self._nominal_gains = self.dea.gains
        self._h_nominal = self.projector.config.default_hessian()
        self._bandwidth = 1.0  # scale of the gains the DEA currently runs
        self._h_diag_nominal = np.diag(self._h_nominal).copy()
        self._h_diag_nominal.flags.writeable = False
        self._h_diag_of: np.ndarray | None = None  # the tuner H whose diagonal _h_diag holds
        self._h_diag = self._h_diag_nominal
        self.tuner = None
        if adaptation is not None:
            self.tuner = AdaptiveTuner(adaptation, self._h_nominal,
                                       self._nominal_gains.closed_loop_matrix(),
                                       _POSITION_INDICES)

    def _diagonal(self, h: np.ndarray | None) -> np.ndarray:
        """(6,) read-only diagonal of the H in use; the tuner replaces H every few cycles
        (a new array), so the diagonal is recomputed only when the array changes."""
        if h is None:
            return self._h_diag_nominal
        if h is not self._h_diag_of:
            d = np.diag(h).copy()
            d.flags.writeable = False
            self._h_diag, self._h_diag_of = d, h
        return self._h_diag

    def reset(self, state: SystemState | None = None) -> None:
        self._bandwidth = 1.0
        self.dea.set_gains(self._nominal_gains)
        self.dea.reset(state)
        if self.tuner is not None:
            self.tuner.reset()

    def compute(self, t: float, state: SystemState, reference: Any) -> ControlOutput:
        nominal = self.dea.compute(t, state, reference)
        h = self.tuner.h if self.tuner is not None else None
        u_safe, info = self.projector.project(state, nominal.thrust_w, h)
        bandwidth, energy = 1.0, 0.0
        if self.tuner is not None:
            dea_diag = nominal.diagnostics
            chain = dea_diag.error_chain if dea_diag is not None else None
            if chain is not None and nominal.ok:
                # Upsilon is zero unless some inequality carries a multiplier (never on the
                # feasible fast path, where no solver ran).
                ups = (self.projector.upsilon(info)
                       if info.solved and info.solver_status != "skipped" and info.duals.any()
                       else None)
                if self.tuner.observe(chain, ups) and self.tuner.bandwidth != self._bandwidth:
                    self._bandwidth = self.tuner.bandwidth
                    self.dea.set_gains(self._nominal_gains.scaled(self._bandwidth))
            bandwidth, energy = self.tuner.bandwidth, self.tuner.energy
        diag = FusionDiagnostics(nominal.diagnostics, info, bandwidth, energy,
                                 self._diagonal(h))
        rate = corrected_thrust_rate(nominal.thrust_rate_w, nominal.thrust_w, u_safe)
        return ControlOutput(u_safe, nominal.thrust_w, nominal.ok and info.solved,
                             nominal.message or info.message, diag, rate)
