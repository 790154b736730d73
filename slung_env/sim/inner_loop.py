"""Inner attitude loop (stands in for PX4), compiled with numba.

Runs at the physics rate for both UAVs. Given the commanded thrust vector
``u_i`` (world frame, N) it

1. builds the desired attitude ``R_d``: body z axis along ``u_i / |u_i|``, yaw held
   at ``yaw_ref_i`` (heading of the body x axis projected on the horizontal plane);
2. computes the collective thrust ``f_i = u_i . R_i e3`` (the projection onto the
   current body axis, so a tilt error does not produce a large sideways force);
3. applies the geometric SO(3) controller (Lee, Leok, McClamroch 2010)
   ``tau = J (-kR e_R - kOmega e_Omega) + Omega x J Omega`` with
   ``e_R = 1/2 vee(R_d^T R - R^T R_d)`` and ``e_Omega = Omega - R^T R_d Omega_d``;
   ``Omega_d`` is the body-rate feed-forward from ``du_i/dt`` when given;
4. mixes (f, tau) into four rotor thrusts and saturates each rotor to its range.
   When saturation bites, roll/pitch torque is kept at the expense of yaw torque
   first (yaw is the least important axis for a slung-load carrier).

Small-error bandwidth: each roll/pitch axis is a second-order loop with natural
frequency sqrt(kR) (30 rad/s with the defaults) and damping kOmega / (2 sqrt(kR))
(0.8), followed by the 20 ms motor lag; ``tests/sim/test_inner_loop.py`` measures the
resulting 20 deg step response.

All arrays are float64; the function writes into ``ctrl_out`` and allocates nothing.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["attitude_control", "mixer_matrix"]


def mixer_matrix(rotor_xy_b: np.ndarray, yaw_signs: np.ndarray, yaw_coef_m: float) -> np.ndarray:
    """(4, 4) inverse allocation: rotor thrusts = M @ [f, tau_x, tau_y, tau_z].

    Args:
        rotor_xy_b: (4, 2) rotor positions in the body frame (m).
        yaw_signs: (4,) drag-torque sign of each rotor.
        yaw_coef_m: drag torque per thrust (m).
    """
    alloc = np.vstack([
        np.ones(4),
        rotor_xy_b[:, 1],            # tau_x = sum y_k t_k
        -rotor_xy_b[:, 0],           # tau_y = -sum x_k t_k
        yaw_signs * yaw_coef_m,      # tau_z = sum s_k c t_k
    ])
    return np.linalg.inv(alloc)


@njit(cache=True, fastmath=False)
def attitude_control(qpos: np.ndarray, qvel: np.ndarray, qpos_adr: np.ndarray,
                     qvel_adr: np.ndarray, thrust_w: np.ndarray, thrust_rate_w: np.ndarray,
                     yaw_ref: np.ndarray, inertia: np.ndarray, k_att: np.ndarray,
                     k_rate: np.ndarray, mixer: np.ndarray, rotor_min: np.ndarray,
                     rotor_max: np.ndarray, ctrl_out: np.ndarray) -> None:
    """One inner-loop evaluation for both UAVs.

    Args:
        qpos, qvel: MuJoCo generalised positions/velocities (free-joint angular
            velocity is in the body frame).
        qpos_adr, qvel_adr: (2,) int64 start addresses of each UAV's free joint.
        thrust_w: (2, 3) commanded thrust vectors, world frame (N).
        thrust_rate_w: (2, 3) their time derivatives (N/s), zeros for no feed-forward.
        yaw_ref: (2,) yaw references (rad).
        inertia: (2, 3) principal inertias (kg m^2).
        k_att, k_rate: (3,) attitude (1/s^2) and rate (1/s) gains.
        mixer: (2, 4, 4) inverse allocation matrices.
        rotor_min, rotor_max: (2,) per-rotor thrust range (N).
        ctrl_out: (8,) rotor thrust commands, written in place (N).
    """
    for i in range(2):
        a = qpos_adr[i]
        qw = qpos[a + 3]
        qx = qpos[a + 4]
        qy = qpos[a + 5]
        qz = qpos[a + 6]
        # Rotation matrix (body -> world) from the unit quaternion.
        r00 = 1 - 2 * (qy * qy + qz * qz)
        r01 = 2 * (qx * qy - qw * qz)
        r02 = 2 * (qx * qz + qw * qy)
        r10 = 2 * (qx * qy + qw * qz)
        r11 = 1 - 2 * (qx * qx + qz * qz)
        r12 = 2 * (qy * qz - qw * qx)
        r20 = 2 * (qx * qz - qw * qy)
        r21 = 2 * (qy * qz + qw * qx)
        r22 = 1 - 2 * (qx * qx + qy * qy)
        v = qvel_adr[i]
        ox = qvel[v + 3]
        oy = qvel[v + 4]
        oz = qvel[v + 5]

        ux = thrust_w[i, 0]
        uy = thrust_w[i, 1]
        uz = thrust_w[i, 2]
        un = math.sqrt(ux * ux + uy * uy + uz * uz)
        if un > 1e-9:
            b3x = ux / un
            b3y = uy / un
            b3z = uz / un
        else:
            b3x = 0.0
            b3y = 0.0
            b3z = 1.0
        # Desired heading; b2 = b3 x b1c, b1 = b2 x b3.
        c1x = math.cos(yaw_ref[i])
        c1y = math.sin(yaw_ref[i])
        b2x = -b3z * c1y
        b2y = b3z * c1x
        b2z = b3x * c1y - b3y * c1x
        n2 = math.sqrt(b2x * b2x + b2y * b2y + b2z * b2z)
        if n2 < 1e-9:  # thrust horizontal along the heading: keep the current body y axis
            b2x = r01
            b2y = r11
            b2z = r21
            n2 = 1.0
        b2x /= n2
        b2y /= n2
        b2z /= n2
        b1x = b2y * b3z - b2z * b3y
        b1y = b2z * b3x - b2x * b3z
        b1z = b2x * b3y - b2y * b3x

        # Body-rate feed-forward from d b3 / dt = (I - b3 b3^T) du / |u|.
        dux = thrust_rate_w[i, 0]
        duy = thrust_rate_w[i, 1]
        duz = thrust_rate_w[i, 2]
        wdx = 0.0
        wdy = 0.0
        if un > 1e-9:
            dot = b3x * dux + b3y * duy + b3z * duz
            db3x = (dux - dot * b3x) / un
            db3y = (duy - dot * b3y) / un
            db3z = (duz - dot * b3z) / un
            wdx = -(b2x * db3x + b2y * db3y + b2z * db3z)
            wdy = b1x * db3x + b1y * db3y + b1z * db3z

        # M = R_d^T R; e_R = 1/2 vee(M - M^T).
        m01 = b1x * r01 + b1y * r11 + b1z * r21
        m02 = b1x * r02 + b1y * r12 + b1z * r22
        m10 = b2x * r00 + b2y * r10 + b2z * r20
        m12 = b2x * r02 + b2y * r12 + b2z * r22
        m20 = b3x * r00 + b3y * r10 + b3z * r20
        m21 = b3x * r01 + b3y * r11 + b3z * r21
        erx = 0.5 * (m21 - m12)
        ery = 0.5 * (m02 - m20)
        erz = 0.5 * (m10 - m01)
        # R^T R_d Omega_d = M^T Omega_d (Omega_d z component is zero).
        m00 = b1x * r00 + b1y * r10 + b1z * r20
        m11 = b2x * r01 + b2y * r11 + b2z * r21
        eox = ox - (m00 * wdx + m10 * wdy)
        eoy = oy - (m01 * wdx + m11 * wdy)
        eoz = oz - (m02 * wdx + m12 * wdy)

        jx = inertia[i, 0]
        jy = inertia[i, 1]
        jz = inertia[i, 2]
        tx = jx * (-k_att[0] * erx - k_rate[0] * eox) + (oy * jz * oz - oz * jy * oy)
        ty = jy * (-k_att[1] * ery - k_rate[1] * eoy) + (oz * jx * ox - ox * jz * oz)
        tz = jz * (-k_att[2] * erz - k_rate[2] * eoz) + (ox * jy * oy - oy * jx * ox)

        f = ux * r02 + uy * r12 + uz * r22
        if f < 0.0:
            f = 0.0

        lo = rotor_min[i]
        hi = rotor_max[i]
        # Try the full command, then without yaw torque if any rotor saturates.
        for attempt in range(2):
            tzz = tz if attempt == 0 else 0.0
            sat = False
            for k in range(4):
                t = (mixer[i, k, 0] * f + mixer[i, k, 1] * tx + mixer[i, k, 2] * ty
                     + mixer[i, k, 3] * tzz)
                if t < lo or t > hi:
                    sat = True
                ctrl_out[4 * i + k] = t
            if not sat:
                break
        for k in range(4):
            t = ctrl_out[4 * i + k]
            ctrl_out[4 * i + k] = lo if t < lo else (hi if t > hi else t)
