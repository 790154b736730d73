"""Numba kernels of the native vector env: each runs the single env's own kernel over all N.

No physics or task formula is written here: the loops call ``inner_loop.attitude_control``
(the inner attitude loop), ``simulator._read_state`` (state read-out), ``actions.clip_action``
/ ``actions.map_thrust`` (action mapping) and ``task.evaluate`` (observation, reward terms,
violations, cost, termination) once per simulation, so sub-env k computes exactly what the
single env computes. The only new arithmetic is ``cable_tensions``, which recovers the
tendon-limit force from joint-space quantities the batch can export (the ``efc_*`` arena
cannot be bound).

Array conventions: a leading axis of N simulations; float64 unless stated.
"""

from __future__ import annotations

import math

from numba import njit

from slung_env.envs.actions import clip_action, map_thrust
from slung_env.envs.task import evaluate
from slung_env.sim.inner_loop import attitude_control
from slung_env.sim.simulator import _read_state

__all__ = ["check_and_clip_actions", "map_thrusts", "inner_loop_all", "cable_tensions",
           "read_states", "evaluate_all", "sum_rewards", "any_warning"]


@njit(cache=True)
def check_and_clip_actions(a_in, a_out, clip_out):  # pragma: no cover - numba
    """Clip (N, 6) actions into ``a_out`` and their clip amounts into ``clip_out`` (N,).

    Every row is checked before any is written, so a bad batch leaves ``a_out`` untouched.

    Returns:
        (env index, element index) of the first non-finite entry, or (-1, -1).
    """
    n = a_in.shape[0]
    for k in range(n):
        for j in range(a_in.shape[1]):
            if not math.isfinite(a_in[k, j]):
                return k, j
    for k in range(n):
        _, clip = clip_action(a_in[k], a_out[k])
        clip_out[k] = clip
    return -1, -1


@njit(cache=True)
def map_thrusts(u_base, scale, a, u_out):  # pragma: no cover - numba
    """u_k = u_base + scale a_k for all N: u_base (2, 3), a (N, 6), u_out (N, 2, 3) (N)."""
    for k in range(a.shape[0]):
        map_thrust(u_base, scale, a[k], u_out[k])


@njit(cache=True)
def inner_loop_all(qpos, qvel, qpos_adr, qvel_adr, thrust_w, thrust_rate_w, yaw_ref,
                   inertia, k_att, k_rate, mixer, rotor_min, rotor_max,
                   ctrl):  # pragma: no cover - numba
    """The inner attitude loop of every simulation: rotor commands into ``ctrl`` (N, 8).

    Args:
        qpos, qvel: (N, nq), (N, nv) batch state rows (live views).
        thrust_w, thrust_rate_w: (N, 2, 3) command and its rate (N, N/s).
        yaw_ref: (N, 2) yaw references (rad). The rest as ``attitude_control`` (shared).
    """
    for k in range(qpos.shape[0]):
        attitude_control(qpos[k], qvel[k], qpos_adr, qvel_adr, thrust_w[k], thrust_rate_w[k],
                         yaw_ref[k], inertia, k_att, k_rate, mixer, rotor_min, rotor_max,
                         ctrl[k])


@njit(cache=True)
def cable_tensions(qfrc_constraint, ten_j, j_rowadr, j_rownnz, j_colind, uav_vadr,
                   out):  # pragma: no cover - numba
    """Tension of each cable's tendon-limit row from the joint-space constraint force.

    The limit row of cable i acts along ``-J_i`` (its Jacobian is minus the tendon's) and is
    the only constraint row touching UAV i's six dofs when there is no contact, so
    ``qfrc_constraint[uav_i] = -J_i[uav_i] T_i`` and ``T_i = -J_i . qfrc / |J_i|^2`` over
    those dofs (0 when the cable is slack: no row, no force). Exact to rounding; with
    contacts the caller reads ``efc_force`` instead.

    Args:
        qfrc_constraint: (N, nv) constraint forces; ten_j: (N, nJ) sparse tendon Jacobians.
        j_rowadr, j_rownnz, j_colind: the Jacobian's sparsity (model constants).
        uav_vadr: (2,) first dof of each UAV's free joint.
        out: (N, 2) tensions (N).
    """
    for k in range(qfrc_constraint.shape[0]):
        for i in range(2):
            lo = uav_vadr[i]
            num = 0.0
            den = 0.0
            adr = j_rowadr[i]
            for e in range(adr, adr + j_rownnz[i]):
                c = j_colind[e]
                if lo <= c < lo + 6:
                    jv = ten_j[k, e]
                    num -= jv * qfrc_constraint[k, c]
                    den += jv * jv
            out[k, i] = num / den if den > 0.0 else 0.0


@njit(cache=True)
def read_states(qpos, qvel, act, payload_qadr, payload_vadr, uav_qadr, uav_vadr, tensions,
                buf, ok):  # pragma: no cover - numba
    """``Simulator``'s state read-out of every simulation into ``buf`` (N, 64); ``ok`` (N,)
    bool is False where a quantity is non-finite."""
    for k in range(qpos.shape[0]):
        ok[k] = _read_state(qpos[k], qvel[k], act[k], payload_qadr, payload_vadr, uav_qadr,
                            uav_vadr, tensions[k], buf[k])


@njit(cache=True)
def evaluate_all(m_pos, m_vel, m_q, m_w, m_rot, m_omb, m_ten,
                 t_pos, t_vel, t_q, t_uav, t_rot, t_ten,
                 ref_table, steps, u, a, a_prev, k, obs, out, codes):  # pragma: no cover
    """``task.evaluate`` of every simulation.

    Args:
        m_*, t_*: measured and true state blocks with a leading N axis (as ``evaluate``).
        ref_table: (S + 1, 5, 3) reference derivatives at step s; steps: (N,) int64 step of
            each simulation (its row of ``ref_table``).
        u: (N, 2, 3) applied commands; a, a_prev: (N, 6); k: the task constants.
        obs: (N, OBS_SIZE) float32; out: (N, TASK_OUT.size); codes: (N,) int64 outputs.
    """
    for e in range(m_pos.shape[0]):
        codes[e] = evaluate(m_pos[e], m_vel[e], m_q[e], m_w[e], m_rot[e], m_omb[e], m_ten[e],
                            t_pos[e], t_vel[e], t_q[e], t_uav[e], t_rot[e], t_ten[e],
                            ref_table[steps[e]], u[e], a[e], a_prev[e], k, obs[e], out[e])


@njit(cache=True)
def sum_rewards(terms, extra, reward):  # pragma: no cover - numba
    """reward_k = sum of its terms in order, then of the hook terms (N, m) in order.

    Left to right from 0.0, as Python's ``sum`` over the single env's term dict, so the
    float result is the same bit for bit.
    """
    for e in range(terms.shape[0]):
        r = 0.0
        for j in range(terms.shape[1]):
            r += terms[e, j]
        for j in range(extra.shape[1]):
            r += extra[e, j]
        reward[e] = r



@njit(cache=True)
def any_warning(warning, base, state_ok, skip):  # pragma: no cover - numba
    """True if a simulation not in ``skip`` (N,) has a MuJoCo warning count (``warning``
    (N, nwarning, 2): lastinfo, number) above its baseline ``base`` (N, nwarning) or a
    non-finite state (``state_ok`` False)."""
    for k in range(warning.shape[0]):
        if skip[k]:
            continue
        if not state_ok[k]:
            return True
        for j in range(warning.shape[1]):
            if warning[k, j, 1] != base[k, j]:
                return True
    return False
