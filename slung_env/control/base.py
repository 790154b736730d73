"""The one controller interface shared by AT-DEA, DEA, PD and the env adapters."""

from __future__ import annotations

from typing import Any, NamedTuple, Protocol

import numpy as np

from slung_env.sim.state import SystemState

__all__ = ["ControlOutput", "Controller"]


class ControlOutput(NamedTuple):
    """What a payload-layer controller returns each cycle.

    Attributes:
        thrust_w: (2, 3) commanded thrust vectors u_i, world frame (N), always finite.
        nominal_thrust_w: (2, 3) the command before any safety projection (N).
        ok: False when the controller had to fall back (singularity, solver failure, ...).
        message: empty when ok, else a human-readable reason.
        diagnostics: controller-specific typed record (e.g. projection info), or None.
        thrust_rate_w: optional (2, 3) du/dt (N/s) for the inner loop's body-rate
            feed-forward (the DEA's extended state provides it), or None.
        thrust_gain: optional (2,) estimated thrust gain of each UAV (delivered / driven
            thrust, ``at-dea-robust``): the inner loop scales its torque commands by its
            inverse so the attitude loop keeps its designed bandwidth; None: as modelled.
    """

    thrust_w: np.ndarray
    nominal_thrust_w: np.ndarray
    ok: bool = True
    message: str = ""
    diagnostics: Any = None
    thrust_rate_w: np.ndarray | None = None
    thrust_gain: np.ndarray | None = None


class Controller(Protocol):
    """A payload-layer controller running at the control rate.

    ``reference`` is a payload reference (``slung_env.scenarios``) with
    ``sample(t) -> (5, 3)`` array of position and its first four derivatives.
    """

    name: str

    def reset(self, state: SystemState | None = None) -> None:
        """Clear internal states (extension states, adaptation) before an episode."""

    def compute(self, t: float, state: SystemState, reference: Any) -> ControlOutput:
        """One control cycle: measured state -> thrust vectors."""
        ...
