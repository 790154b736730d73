"""The (N, 64) state buffer of the native vector env, in ``Simulator.unpack_state``'s layout.

``kernels.read_states`` fills it with ``simulator.read_state`` per simulation; these are
the named views the task kernel reads and the writer of a noisy measured state.
"""

from __future__ import annotations

import numpy as np

from slung_env.sim.state import SystemState

__all__ = ["state_views", "write_state"]


def state_views(buf: np.ndarray) -> tuple[np.ndarray, ...]:
    """(payload pos (N, 3), payload vel (N, 3), cable dirs (N, 2, 3), cable rates (N, 2, 3),
    UAV positions (N, 2, 3), UAV rotations (N, 2, 3, 3), body rates (N, 2, 3), tensions
    (N, 2)): views of ``buf`` (N, 64)."""
    n = buf.shape[0]
    return (buf[:, 0:3], buf[:, 3:6], buf[:, 6:12].reshape(n, 2, 3),
            buf[:, 12:18].reshape(n, 2, 3), buf[:, 18:24].reshape(n, 2, 3),
            buf[:, 30:48].reshape(n, 2, 3, 3), buf[:, 48:54].reshape(n, 2, 3),
            buf[:, 54:56])


def write_state(row: np.ndarray, s: SystemState) -> None:
    """Write ``s`` into one (64,) row (the rotor block is left as it is)."""
    row[0:3] = s.payload_pos_w
    row[3:6] = s.payload_vel_w
    row[6:12] = s.cable_dir.ravel()
    row[12:18] = s.cable_omega_w.ravel()
    row[18:24] = s.uav_pos_w.ravel()
    row[24:30] = s.uav_vel_w.ravel()
    row[30:48] = s.uav_rot_w.ravel()
    row[48:54] = s.uav_omega_b.ravel()
    row[54:56] = s.tension_n
