"""AT-DEA with vehicle-level thrust estimation (``at-dea-robust``).

The payload layer plans in *delivered* thrust; a vehicle whose rotors deliver only
``eta_i`` of what they are driven to (rotor damage, battery sag, a wrong thrust map)
turns every command ``u_i`` into ``eta_i u_i``. Each cycle this controller

1. updates the gain estimate ``eta_hat`` (``ThrustGainEstimator``: accelerometer,
   measured tension, attitude and motor state);
2. gives the fusion controller the state with the motor thrusts scaled by ``eta_hat``
   (the DEA's thrust-rate flow then predicts the thrust actually delivered) and, with
   ``follow_thrust_limit``, scales each UAV's QP thrust cap by ``min(eta_hat_i, 1)``;
3. sends ``u_i / eta_hat_i`` (and the thrust rate likewise) to the inner loop, so the
   delivered thrust is the planned one, and (``attitude_compensation``) ``eta_hat`` itself
   in ``ControlOutput.thrust_gain``, so the inner loop divides its torque commands by it
   too: every rotor command is then scaled by 1 / eta_hat, as PX4 scales its mixer output
   for battery sag, and the attitude loop keeps its designed bandwidth;
4. while some UAV's gain is below ``hold_bandwidth_below_gain`` the AT-DEA tuner may not
   raise the DEA bandwidth above its design (it still adapts H and may lower it).

Why the uncorrected AT-DEA is fragile here (measured, docs/robustness.md): the DEA's
cable outputs have no integral action, so a thrust shortfall on one UAV leaves a
steady cable-direction error of several degrees that the figure-eight's extreme
formation (cable 67 deg from vertical) turns into band-edge QP corrections or the
horizontal-cable singularity; and the tuner reads the model-based error chain's
constant offset as tracking energy and pins the bandwidth at its maximum.
"""

from __future__ import annotations

import dataclasses
from typing import Any, NamedTuple

import numpy as np

from slung_env.control.base import ControlOutput
from slung_env.control.fusion import FusionController
from slung_env.control.thrust_estimation import ThrustEstimationConfig, ThrustGainEstimator
from slung_env.safety import ProjectionInfo, SafetyProjector
from slung_env.sim.state import SystemState

__all__ = ["RobustFusionController", "RobustDiagnostics", "ThrustCapScaler"]


class RobustDiagnostics(NamedTuple):
    """Per-cycle diagnostics of ``RobustFusionController``.

    Attributes:
        fusion: the wrapped controller's ``FusionDiagnostics``.
        projection: its QP ``ProjectionInfo`` (here too, for the runner's QP metrics).
        thrust_gain: (2,) estimated thrust gain eta_hat of each UAV.
    """

    fusion: Any
    projection: ProjectionInfo | None
    thrust_gain: np.ndarray


class ThrustCapScaler:
    """Scales each UAV's thrust-cap rows (``uav{i}/thrust_max{k}``) of a projector.

    The cap facets are ``n_k . u_i <= f_max n_k . v_k`` with vertices ``v_k`` on the sphere
    ``|u| = f_max``, so scaling their right-hand sides by ``s_i`` is exactly the cap of the
    ball ``|u_i| <= s_i f_max``; the tilt facets (right-hand side 0) are unchanged.

    It writes the projector's constant actuator right-hand sides (set once at construction
    and reused each cycle); the last-resort closed-form clip of the fallback chain keeps the
    full cap.
    """

    def __init__(self, projector: SafetyProjector) -> None:
        self._projector = projector
        self._rows = [np.array([k for k, n in enumerate(projector.names)
                                if n.startswith(f"uav{i}/thrust_max")]) for i in range(2)]
        if any(r.size == 0 for r in self._rows):
            raise ValueError("projector has no uav{i}/thrust_max rows to scale")
        self._b0 = projector._b.copy()  # noqa: SLF001 - see the class docstring
        self.scale = np.ones(2)

    def set(self, scale: np.ndarray) -> None:
        """Thrust cap of UAV i becomes ``scale[i]`` times the configured one (scale in (0, 1])."""
        b = self._projector._b  # noqa: SLF001
        for i in range(2):
            if scale[i] != self.scale[i]:
                b[self._rows[i]] = self._b0[self._rows[i]] * scale[i]
        self.scale = np.array(scale, dtype=float)


class RobustFusionController:
    """A ``FusionController`` whose commands are corrected for the estimated thrust gains.

    Args:
        fusion: the fusion controller to wrap (AT-DEA for ``at-dea-robust``).
        config: estimator settings (``enabled`` is ignored: this class always estimates).
    """

    def __init__(self, fusion: FusionController,
                 config: ThrustEstimationConfig | None = None) -> None:
        self.fusion = fusion
        self.config = ThrustEstimationConfig(enabled=True) if config is None else config
        self.estimator = ThrustGainEstimator(fusion.params, self.config)
        self._cap = ThrustCapScaler(fusion.projector) if self.config.follow_thrust_limit \
            else None
        self.name = f"{fusion.name}-robust"
        tuner = fusion.tuner
        self._tuner_configs = None
        if tuner is not None and tuner.config.bandwidth_max > 1.0:
            # (free, held): the tuner's own config, and the same capped at the design scale
            self._tuner_configs = (tuner.config,
                                   dataclasses.replace(tuner.config, bandwidth_max=1.0))

    @property
    def thrust_gain(self) -> np.ndarray:
        """(2,) current estimate eta_hat (copy)."""
        return self.estimator.gain.copy()

    def reset(self, state: SystemState | None = None) -> None:
        self.estimator.reset()
        if self._cap is not None:
            self._cap.set(np.ones(2))
        if self._tuner_configs is not None:
            self.fusion.tuner.config = self._tuner_configs[0]
        self.fusion.reset(state)

    def compute(self, t: float, state: SystemState, reference: Any) -> ControlOutput:
        gain = self.estimator.update(state)
        if self._cap is not None:
            # Changes below 1e-3 are not worth a rewrite of the rows every cycle.
            cap = np.minimum(gain, 1.0)
            if np.max(np.abs(cap - self._cap.scale)) > 1e-3:
                self._cap.set(cap)
        if self._tuner_configs is not None:
            held = bool(np.min(gain) < self.config.hold_bandwidth_below_gain)
            self.fusion.tuner.config = self._tuner_configs[int(held)]
        seen = state._replace(rotor_thrust_n=np.asarray(state.rotor_thrust_n)
                              * gain[:, None])
        out = self.fusion.compute(t, seen, reference)
        inv = (1.0 / gain)[:, None]
        rate = out.thrust_rate_w * inv if out.thrust_rate_w is not None else None
        diag = out.diagnostics
        return ControlOutput(out.thrust_w * inv, out.nominal_thrust_w * inv, out.ok,
                             out.message,
                             RobustDiagnostics(diag, getattr(diag, "projection", None), gain),
                             rate, gain if self.config.attitude_compensation else None)
