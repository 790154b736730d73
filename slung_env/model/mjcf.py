"""MuJoCo model of the dual-quadrotor slung-load system, generated from ``SystemParams``.

Layout (all names are stable; code accesses elements by these names):

- bodies ``payload``, ``uav0``, ``uav1``, each with a free joint of the same name;
- sites ``payload/attach``, ``uav{i}/attach`` (the UAV's centre of mass, so a cable
  exerts no torque, as in the payload-layer model), ``uav{i}/rotor{k}`` (k = 1..4),
  ``uav{i}/imu`` (at the centre of mass);
- sensors ``uav{i}/accel``: accelerometer at ``uav{i}/imu``, the specific force
  (acceleration minus gravity, m/s^2) in the body frame;
- spatial tendons ``cable0``, ``cable1`` from the payload to each UAV, length-limited
  to [0, L_i]: taut they act as the inextensible cable of the model, shorter they
  are slack and exert no force;
- actuators ``uav{i}/thrust{k}``: rotor thrust (N) along the body z axis at the
  rotor site plus drag torque ``+-yaw_torque_coef_m * thrust`` about it, with
  first-order motor lag (``dyntype="filter"``), control range per-rotor thrust;
- keyframe ``hover``: the formation of design §5.4 at rest with the payload at (0, 0, 1.5) m and
  rotor states at the hover thrusts;
- cameras ``track`` (follows the payload) and ``side`` (fixed).

Rotor layout (body frame, X configuration, rotor k at angle 45 + 90 (k-1) deg):
rotor 1 at (+a, +a), 2 at (-a, +a), 3 at (-a, -a), 4 at (+a, -a) with a = arm / sqrt 2;
spin directions alternate so rotors 1 and 3 produce +yaw torque, 2 and 4 -yaw torque.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from slung_env.model.params import SystemParams

__all__ = ["build_model", "build_mjcf", "rotor_positions_b", "rotor_yaw_signs",
           "hover_rotor_thrusts", "hover_uav_quat", "HOVER_PAYLOAD_POS_M", "TAUT_STRETCH_M"]

HOVER_PAYLOAD_POS_M = (0.0, 0.0, 1.5)
# UAVs of the keyframe sit this far beyond the cable length so that the tendon limits
# are engaged at t = 0 (the static stretch at hover is ~0.8 um with the default solref).
TAUT_STRETCH_M = 1e-6


def rotor_positions_b(arm_length_m: float) -> np.ndarray:
    """(4, 2) rotor (x, y) positions in the body frame (m)."""
    a = arm_length_m / math.sqrt(2.0)
    return np.array([[a, a], [-a, a], [-a, -a], [a, -a]])


def rotor_yaw_signs() -> np.ndarray:
    """(4,) sign of each rotor's drag torque about body z."""
    return np.array([1.0, -1.0, 1.0, -1.0])


def hover_rotor_thrusts(params: SystemParams) -> np.ndarray:
    """(2, 4) per-rotor thrusts that hold the hover formation with the body z axis along u_i (N).

    At hover the body axis is tilted along u_i; a symmetric X mixer then splits |u_i| evenly.
    """
    u = params.hover_thrusts_w()
    return np.repeat(np.linalg.norm(u, axis=1)[:, None] / 4.0, 4, axis=1)


def hover_uav_quat(u_w: np.ndarray) -> np.ndarray:
    """Unit quaternion (w, x, y, z) whose body z axis is along u_w, yaw zero (minimal tilt)."""
    b3 = u_w / np.linalg.norm(u_w)
    axis = np.cross([0.0, 0.0, 1.0], b3)
    s = np.linalg.norm(axis)
    if s < 1e-12:
        return np.array([1.0, 0.0, 0.0, 0.0])
    angle = math.atan2(s, b3[2])
    axis = axis / s
    return np.concatenate([[math.cos(angle / 2)], math.sin(angle / 2) * axis])


def _fmt(v) -> str:
    return " ".join(f"{float(x):.9g}" for x in np.atleast_1d(v))


def build_mjcf(params: SystemParams) -> str:
    """The MJCF XML text of the system described by ``params``."""
    g = params.gravity_m_s2
    cab = params.cables
    q_hover = params.hover_cable_dirs
    p_l = np.array(HOVER_PAYLOAD_POS_M)
    u_hover = params.hover_thrusts_w()
    pay = params.payload
    payload_inertia = 0.4 * pay.mass_kg * pay.radius_m**2

    uav_bodies = []
    tendons = []
    actuators = []
    sensors = []
    for i, uav in enumerate(params.uavs):
        pos = p_l + (params.cable_length_m[i] + TAUT_STRETCH_M) * q_hover[i]
        quat = hover_uav_quat(u_hover[i])
        rotors = rotor_positions_b(uav.arm_length_m)
        arm = uav.arm_length_m
        rotor_sites = "\n".join(
            f'      <site name="uav{i}/rotor{k + 1}" pos="{_fmt([x, y, 0.02])}" size="0.01"/>\n'
            f'      <geom class="visual" type="cylinder" pos="{_fmt([x, y, 0.025])}" '
            f'size="0.06 0.004" rgba="0.2 0.2 0.2 0.5"/>'
            for k, (x, y) in enumerate(rotors)
        )
        color = "0.85 0.3 0.2 1" if i == 0 else "0.2 0.4 0.85 1"
        frame = _fmt([arm * 0.75, arm * 0.75, 0.03])
        beam = _fmt([arm, 0.012, 0.008])
        uav_bodies.append(f"""
    <body name="uav{i}" pos="{_fmt(pos)}" quat="{_fmt(quat)}">
      <freejoint name="uav{i}"/>
      <inertial pos="0 0 0" mass="{uav.mass_kg:.9g}" diaginertia="{_fmt(uav.inertia_kg_m2)}"/>
      <geom name="uav{i}/frame" class="collision" type="box" size="{frame}"/>
      <geom class="visual" type="box" size="{beam}" euler="0 0 45" rgba="{color}"/>
      <geom class="visual" type="box" size="{beam}" euler="0 0 -45" rgba="{color}"/>
      <site name="uav{i}/attach" pos="0 0 0" size="0.01"/>
      <site name="uav{i}/imu" pos="0 0 0" size="0.005"/>
{rotor_sites}
    </body>""")
        tendons.append(f"""
    <spatial name="cable{i}" limited="true" range="0 {params.cable_length_m[i]:.9g}"
             solreflimit="{_fmt(cab.solref_limit)}" solimplimit="{_fmt(cab.solimp_limit)}"
             width="0.004" rgba="0.1 0.1 0.1 1">
      <site site="payload/attach"/>
      <site site="uav{i}/attach"/>
    </spatial>""")
        sensors.append(f'    <accelerometer name="uav{i}/accel" site="uav{i}/imu"/>')
        for k, sign in enumerate(rotor_yaw_signs()):
            actuators.append(
                f'    <general name="uav{i}/thrust{k + 1}" site="uav{i}/rotor{k + 1}" '
                f'gear="0 0 1 0 0 {sign * uav.yaw_torque_coef_m:.9g}" dyntype="filter" '
                f'dynprm="{uav.motor_time_constant_s:.9g}" ctrllimited="true" '
                f'ctrlrange="{uav.rotor_thrust_min_n:.9g} {uav.rotor_thrust_max_n:.9g}"/>'
            )

    # Hover keyframe: free joints (pos + quat) of payload, uav0, uav1; rotor states.
    qpos = [*p_l, 1, 0, 0, 0]
    for i in range(2):
        qpos += [*(p_l + (params.cable_length_m[i] + TAUT_STRETCH_M) * q_hover[i]),
                 *hover_uav_quat(u_hover[i])]
    act = hover_rotor_thrusts(params).ravel()

    return f"""<mujoco model="slung_load">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="{params.rates.physics_dt_s:.9g}" gravity="0 0 {-g:.9g}" integrator="Euler"/>
  <visual>
    <global offwidth="640" offheight="480"/>
    <quality shadowsize="1024"/>
  </visual>
  <default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="2" mass="0" density="0"/>
    </default>
    <default class="collision">
      <geom group="3" mass="0" density="0" rgba="0.5 0.5 0.5 0.3"/>
    </default>
  </default>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.2 0.3 0.4" rgb2="0.3 0.4 0.5"
             width="256" height="256"/>
    <material name="grid" texture="grid" texrepeat="8 8" reflectance="0.1"/>
  </asset>
  <worldbody>
    <light pos="0 0 6" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="20 20 0.1" material="grid"/>
    <camera name="side" pos="0 -6 2.5" xyaxes="1 0 0 0 0.3 1"/>
    <body name="payload" pos="{_fmt(p_l)}">
      <freejoint name="payload"/>
      <inertial pos="0 0 0" mass="{pay.mass_kg:.9g}" diaginertia="{_fmt([payload_inertia] * 3)}"/>
      <geom name="payload" type="sphere" size="{pay.radius_m:.9g}" mass="0" rgba="0.9 0.7 0.1 1"/>
      <site name="payload/attach" pos="0 0 0" size="0.01"/>
      <camera name="track" mode="trackcom" pos="0 -5 1.5" xyaxes="1 0 0 0 0.3 1"/>
    </body>{"".join(uav_bodies)}
  </worldbody>
  <tendon>{"".join(tendons)}
  </tendon>
  <actuator>
{chr(10).join(actuators)}
  </actuator>
  <sensor>
{chr(10).join(sensors)}
  </sensor>
  <keyframe>
    <key name="hover" qpos="{_fmt(qpos)}" act="{_fmt(act)}" ctrl="{_fmt(act)}"/>
  </keyframe>
</mujoco>
"""


def build_model(params: SystemParams) -> mujoco.MjModel:
    """Compile the MuJoCo model of ``params``."""
    return mujoco.MjModel.from_xml_string(build_mjcf(params))
