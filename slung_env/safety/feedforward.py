"""The one rule for the thrust-rate feed-forward of a command the safety layer corrected.

A payload-layer controller may send the inner loop a thrust-rate feed-forward
``thrust_rate_w`` (du/dt, N/s) with its command: the simulator uses it for the desired body
rates and to interpolate ``u`` across the physics substeps. When a projection (the fusion
controller's QP, the env's safety hook, a shielded saved policy) replaces the nominal
command ``u_nom`` by ``u_safe``, the rate belongs to the nominal command. This module
decides, in one place, what the inner loop then receives; every layer that corrects a
command calls ``corrected_thrust_rate``.

The rule: **keep** the nominal rate. Chosen by measurement (``experiments/feedforward_rule``;
results and reasons in ``docs/safety.md``): dropping it on corrected cycles diverged or
doubled the tracking error where keeping it tracked.
"""

from __future__ import annotations

import numpy as np

__all__ = ["corrected_thrust_rate"]


def corrected_thrust_rate(thrust_rate_w: np.ndarray | None, nominal_thrust_w: np.ndarray,
                          applied_thrust_w: np.ndarray) -> np.ndarray | None:
    """The thrust-rate feed-forward to send with ``applied_thrust_w``.

    Args:
        thrust_rate_w: (2, 3) du/dt of the nominal command (N/s), or None (no feed-forward).
        nominal_thrust_w: (2, 3) command the rate was computed for (N).
        applied_thrust_w: (2, 3) command after the projection (N); equal to the nominal one
            when nothing was corrected.

    Returns:
        The (2, 3) rate to apply (N/s), or None for no feed-forward. The nominal rate is
        passed on unchanged whether or not the command was corrected (module docstring).
    """
    del nominal_thrust_w, applied_thrust_w  # the measured rule does not depend on them
    return thrust_rate_w
