"""Numba kernels of the native vector env: each runs the single env's own kernel over all N.

No physics or task formula is written here: the loops call ``inner_loop.attitude_control``
(the inner attitude loop), ``simulator.read_state`` (state read-out), ``actions.clip_action``
/ ``actions.map_thrust`` (action mapping) and ``task.evaluate`` (observation, reward terms,
violations, cost, termination) once per simulation, and repeat ``SlungLoadCore.step``'s few
lines after ``evaluate`` (warning / contact codes, alive bonus, reward sum) in its order, so
sub-env k computes exactly what the single env computes. A step makes 3 + substeps kernel
calls (``prepare_actions``, ``inner_loop_all`` per substep, ``read_all``, ``evaluate_all``).
The only new arithmetic is ``cable_tensions``, which recovers the tendon-limit force from
joint-space quantities the batch can export (the ``efc_*`` arena cannot be bound).

Array conventions: a leading axis of N simulations; float64 unless stated.
"""

from __future__ import annotations

import math

from numba import njit

from slung_env.envs.actions import clip_action, map_thrust
from slung_env.envs.task import evaluate
from slung_env.envs.termination import TerminationReason
from slung_env.sim.inner_loop import attitude_control
from slung_env.sim.simulator import read_state

__all__ = ["prepare_actions", "inner_loop_all", "interpolate_commands",
           "cable_tensions", "read_states", "read_all", "evaluate_all", "any_warning"]

_T_NONE = int(TerminationReason.NONE)
_T_WARNING = int(TerminationReason.SIMULATOR_WARNING)
_T_COLLISION = int(TerminationReason.COLLISION)


@njit(cache=True, nogil=True)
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


@njit(cache=True, nogil=True)
def interpolate_commands(u_sub, thrust_rate_w, dt, mask):  # pragma: no cover - numba
    """``Simulator.step``'s first-order hold between substeps: ``u_sub += du dt`` for the
    simulations in ``mask`` (N,) bool (those sent a thrust-rate feed-forward).

    Args:
        u_sub: (N, 2, 3) substep commands (N), updated; thrust_rate_w: (N, 2, 3) (N/s);
        dt: physics step (s).
    """
    for k in range(u_sub.shape[0]):
        if mask[k]:
            for i in range(2):
                for j in range(3):
                    u_sub[k, i, j] += thrust_rate_w[k, i, j] * dt


@njit(cache=True, nogil=True)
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


@njit(cache=True, nogil=True)
def read_states(qpos, qvel, act, payload_qadr, payload_vadr, uav_qadr, uav_vadr, tensions,
                buf, ok):  # pragma: no cover - numba
    """``Simulator``'s state read-out of every simulation into ``buf`` (N, 64); ``ok`` (N,)
    bool is False where a quantity is non-finite."""
    for k in range(qpos.shape[0]):
        ok[k] = read_state(qpos[k], qvel[k], act[k], payload_qadr, payload_vadr, uav_qadr,
                           uav_vadr, tensions[k], buf[k])


@njit(cache=True)
def evaluate_all(m_pos, m_vel, m_q, m_w, m_rot, m_omb, m_ten,
                 t_pos, t_vel, t_q, t_uav, t_rot, t_ten,
                 refs, steps, u, a, a_prev, k, obs, out, codes,
                 skip, warned, ncon, on_contact, o_alive, o_terms, n_terms, extra, max_steps,
                 reward, terminated, truncated):  # pragma: no cover - numba
    """The single env's end of a step for every simulation not in ``skip``.

    Per simulation: step count + 1, ``task.evaluate``, then as ``SlungLoadCore.step``: a
    MuJoCo warning (``warned``) and then a contact (``ncon`` > 0, if ``on_contact``) end a
    running episode; no alive bonus on a terminating step; reward = the terms in order
    from 0.0, then the hook terms ``extra`` (N, m), as Python's ``sum`` over the single
    env's term dict (so the float is the same bit for bit); truncated at ``max_steps``.

    Args:
        m_*, t_*: measured and true state blocks with a leading N axis (as ``evaluate``).
        refs: (N, 5, 3) reference derivatives of each simulation at its step after this
            one; steps: (N,) int64 step counts (incremented here).
        u: (N, 2, 3) applied commands; a, a_prev: (N, 6); k: the task constants.
        obs: (N, OBS_SIZE) float32 (may be the first columns of a longer observation);
            out: (N, TASK_OUT.size); codes: (N,) int64 outputs.
        skip, warned: (N,) bool; ncon: (N,) contact counts; o_alive, o_terms, n_terms: where
            the alive term and the reward terms are in ``out``.
        reward, terminated, truncated: (N,) outputs.
    """
    for e in range(m_pos.shape[0]):
        if skip[e]:
            continue
        steps[e] += 1
        code = evaluate(m_pos[e], m_vel[e], m_q[e], m_w[e], m_rot[e], m_omb[e], m_ten[e],
                        t_pos[e], t_vel[e], t_q[e], t_uav[e], t_rot[e], t_ten[e],
                        refs[e], u[e], a[e], a_prev[e], k, obs[e], out[e])
        if code == _T_NONE:
            if warned[e]:
                code = _T_WARNING
            elif on_contact and ncon[e] > 0:
                code = _T_COLLISION
        codes[e] = code
        terminated[e] = code != _T_NONE
        if terminated[e]:  # the alive bonus is for surviving steps only
            out[e, o_alive] = 0.0
        r = 0.0
        for j in range(n_terms):
            r += out[e, o_terms + j]
        for j in range(extra.shape[1]):
            r += extra[e, j]
        reward[e] = r
        truncated[e] = (not terminated[e]) and steps[e] >= max_steps


@njit(cache=True, nogil=True)
def read_all(qpos, qvel, act, qfrc_constraint, ten_j, j_rowadr, j_rownnz, j_colind,
             payload_qadr, payload_vadr, uav_qadr, uav_vadr, ncon, tensions, buf,
             ok):  # pragma: no cover - numba
    """``cable_tensions`` then ``read_states`` of every simulation.

    Returns:
        True if some simulation has contacts (its tension must then be read from
        ``efc_force`` and its state read again).
    """
    cable_tensions(qfrc_constraint, ten_j, j_rowadr, j_rownnz, j_colind, uav_vadr, tensions)
    read_states(qpos, qvel, act, payload_qadr, payload_vadr, uav_qadr, uav_vadr, tensions,
                buf, ok)
    for e in range(ncon.shape[0]):
        if ncon[e] > 0:
            return True
    return False


@njit(cache=True)
def prepare_actions(a_in, a, a_prev, clip, u_base, scale, u):  # pragma: no cover - numba
    """Check and clip (N, >= 6) actions (their first six entries: the thrust part), shift
    ``a`` into ``a_prev``, map to thrust ``u = u_base + scale a`` (``u_base`` (N, 2, 3)).

    Nothing is written when an entry is non-finite.

    Returns:
        (env index, element index) of the first non-finite entry, or (-1, -1).
    """
    for e in range(a_in.shape[0]):
        for j in range(a_in.shape[1]):
            if not math.isfinite(a_in[e, j]):
                return e, j
    for e in range(a_in.shape[0]):
        for j in range(a.shape[1]):
            a_prev[e, j] = a[e, j]
        _, c = clip_action(a_in[e], a[e])
        clip[e] = c
        map_thrust(u_base[e], scale, a[e], u[e])
    return -1, -1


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
