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
4. caps the AT-DEA tuner's bandwidth scale at ``tuner_bandwidth_max`` (1: no gain
   increase; it still adapts H and may lower the bandwidth);
5. gives the fusion controller the reference through a centred moving average of
   half-width ``reference_smoothing_s`` (``MovingAverageReference``): a C4 move onset
   steps the DEA's thrust-rate feed-forward, and the torque burst that follows saturates
   a weakened vehicle's rotors; averaged, the step is a ramp.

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
from numba import njit

from slung_env.control.base import ControlOutput
from slung_env.control.fusion import FusionController
from slung_env.control.thrust_estimation import ThrustEstimationConfig, ThrustGainEstimator
from slung_env.safety import ProjectionInfo
from slung_env.scenarios.reference_smoothing import smoothed
from slung_env.sim.state import SystemState

__all__ = ["RobustFusionController", "RobustDiagnostics"]

_ROTOR = SystemState._fields.index("rotor_thrust_n")


@njit(cache=True)
def _scaled_rows(a, gain, inverse):  # pragma: no cover - numba
    """A new array: row i of a (2, n) times gain[i] (divided by it if inverse)."""
    out = np.empty_like(a)
    for i in range(a.shape[0]):
        g = 1.0 / gain[i] if inverse else gain[i]
        for j in range(a.shape[1]):
            out[i, j] = a[i, j] * g
    return out


@njit(cache=True)
def _corrected_commands(u, u_nom, rate, gain):  # pragma: no cover - numba
    """(u, u_nom, rate) (2, 3) each with row i divided by gain[i], as new arrays: one
    compiled call per cycle instead of three (each call costs ~1 us of dispatch)."""
    return _scaled_rows(u, gain, True), _scaled_rows(u_nom, gain, True), \
        _scaled_rows(rate, gain, True)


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
        self._follow_cap = self.config.follow_thrust_limit
        self._cap = (1.0, 1.0)  # thrust-cap scale last given to the projector
        self._reference_in: Any = None  # the last reference given, and its smoothed view
        self._reference_seen: Any = None
        one = np.ones((2, 3))  # load the compiled scalings now, not in the first cycle
        _corrected_commands(one, one, one, np.ones(2))
        _scaled_rows(np.ones((2, 4)), np.ones(2), False)
        self.name = f"{fusion.name}-robust"
        tuner = fusion.tuner
        if tuner is not None and tuner.config.bandwidth_max > self.config.tuner_bandwidth_max:
            tuner.config = dataclasses.replace(tuner.config,
                                               bandwidth_max=self.config.tuner_bandwidth_max)

    @property
    def thrust_gain(self) -> np.ndarray:
        """(2,) current estimate eta_hat (copy)."""
        return self.estimator.gain.copy()

    def reset(self, state: SystemState | None = None) -> None:
        """Reset the estimator (from ``state``'s measured gain when given), the QP thrust cap
        and the fusion controller, which is initialised from the state as ``compute`` will
        show it (motor thrusts times the estimate)."""
        self.estimator.reset(state)
        gain = self.estimator.gain
        self._set_cap(min(float(gain[0]), 1.0), min(float(gain[1]), 1.0))
        if state is not None and state.rotor_thrust_n is not None:
            state = SystemState._make((*state[:_ROTOR],
                                       _scaled_rows(np.asarray(state.rotor_thrust_n, dtype=float),
                                                    gain, False),
                                       *state[_ROTOR + 1:]))
        self.fusion.reset(state)

    def _set_cap(self, c0: float, c1: float) -> None:
        if self._follow_cap:
            self.fusion.projector.set_thrust_cap_scale((c0, c1))
            self._cap = (c0, c1)

    def _smoothed(self, reference: Any) -> Any:
        """The reference the fusion controller tracks: ``reference`` averaged over the
        configured window (one wrapper per reference object, made on its first cycle)."""
        if reference is not self._reference_in:
            self._reference_in = reference
            self._reference_seen = smoothed(reference, self.config.reference_smoothing_s)
        return self._reference_seen

    def compute(self, t: float, state: SystemState, reference: Any) -> ControlOutput:
        gain, delivered = self.estimator.update_delivered(state)
        if self._follow_cap:
            # Scalar logic (numpy costs ~1 us per call); changes below 1e-3 are not worth
            # rewriting the rows every cycle.
            g0, g1 = float(gain[0]), float(gain[1])
            c0 = g0 if g0 < 1.0 else 1.0
            c1 = g1 if g1 < 1.0 else 1.0
            if abs(c0 - self._cap[0]) > 1e-3 or abs(c1 - self._cap[1]) > 1e-3:
                self._set_cap(c0, c1)
        # The fusion controller sees the thrusts the rotors deliver (its rate flow uses them).
        seen = SystemState._make((*state[:_ROTOR], delivered, *state[_ROTOR + 1:]))
        out = self.fusion.compute(t, seen, self._smoothed(reference))
        if out.thrust_rate_w is not None:
            u, u_nom, rate = _corrected_commands(out.thrust_w, out.nominal_thrust_w,
                                                 out.thrust_rate_w, gain)
        else:
            u = _scaled_rows(out.thrust_w, gain, True)
            u_nom, rate = _scaled_rows(out.nominal_thrust_w, gain, True), None
        diag = out.diagnostics
        return ControlOutput(u, u_nom, out.ok, out.message,
                             RobustDiagnostics(diag, diag.projection, gain), rate,
                             gain if self.config.attitude_compensation else None)
