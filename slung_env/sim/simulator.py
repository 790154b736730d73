"""MuJoCo simulator of the dual-quadrotor slung load with the inner attitude loop.

The payload layer talks to it in thrust vectors ``u`` (2, 3) (world frame, N) at
the control rate; each control step runs ``substeps`` physics steps, and before each
physics step the inner loop (``slung_env.sim.inner_loop``) turns ``u`` into rotor
commands. The state comes back as a ``SystemState``.

Each UAV carries a MuJoCo accelerometer (``uav{i}/accel``, at its centre of mass): the
state's ``uav_specific_force_b`` is its reading from the last physics step (computed by
MuJoCo in that step's forward pass, i.e. for the state one physics step before the
returned kinematics).

Measured tension is the constraint force of each cable's tendon-limit row
(``efc_force``), taken from the last physics step (so at most one physics step,
1 ms by default, older than the returned kinematics).

MuJoCo resets the state silently when accelerations blow up and only increments
``data.warning`` counters: they are compared after every control step and any
increase is reported in ``Simulator.warning`` (and the state is flagged
non-finite / invalid for the caller to terminate).
"""

from __future__ import annotations

import mujoco
import numpy as np
from numba import njit

from slung_env.model.mjcf import TAUT_STRETCH_M, build_model, rotor_positions_b, rotor_yaw_signs
from slung_env.model.params import SystemParams
from slung_env.sim.disturbances import DisturbanceConfig, WindProcess
from slung_env.sim.inner_loop import attitude_control, mixer_matrix
from slung_env.sim.sensor_noise import (
    NOISE_DRAWS,
    add_noise,
    noise_draw_count,
    noise_draws,
    noise_sigmas,
)
from slung_env.sim.state import SystemState

__all__ = ["Simulator", "SimulatorError", "STATE_BUFFER_SIZE", "read_state",
           "tendon_limit_forces"]

_LIMIT_TENDON = int(mujoco.mjtConstraint.mjCNSTR_LIMIT_TENDON)
_ONE = np.ones(1, dtype=np.bool_)  # add_noise's mask for one state
#: Length of the flat float64 state buffer ``read_state`` fills (layout: ``read_state``); the
#: native vector env keeps one such row per simulation.
STATE_BUFFER_SIZE = 3 + 3 + 6 + 6 + 6 + 6 + 18 + 6 + 2 + 8


class SimulatorError(ValueError):
    """Invalid input to the simulator (the message names the field)."""


@njit(cache=True)
def read_state(qpos, qvel, act, payload_qadr, payload_vadr, uav_qadr, uav_vadr,
               ten_force, out):
    """Fill ``out`` (``STATE_BUFFER_SIZE``,) with payload, cable and UAV kinematics.

    Layout (world frame, SI units): payload position [0:3] (m) and velocity [3:6] (m/s),
    cable directions q_i [6:12] (UAV i relative to the payload, unit), cable angular
    velocities [12:18] (rad/s), UAV positions [18:24], UAV velocities [24:30], UAV rotation
    matrices [30:48] (row-major, body to world), body rates [48:54] (rad/s, body frame),
    cable tensions [54:56] (N, ``ten_force``), rotor thrusts [56:64] (N, the actuators'
    activation states); ``Simulator.unpack_state`` turns it into a ``SystemState``.

    Args:
        qpos, qvel, act: MuJoCo's ``data.qpos``, ``data.qvel``, ``data.act``.
        payload_qadr, payload_vadr: the payload free joint's qpos / qvel address.
        uav_qadr, uav_vadr: (2,) int, the UAV free joints' addresses.
        ten_force: (2,) the cables' tension (N), e.g. from ``tendon_limit_forces``.

    Returns False if any quantity is non-finite (the buffer is filled all the same).
    """
    pq = payload_qadr
    pv = payload_vadr
    for k in range(3):
        out[k] = qpos[pq + k]
        out[3 + k] = qvel[pv + k]
    for i in range(2):
        a = uav_qadr[i]
        v = uav_vadr[i]
        dx = qpos[a] - qpos[pq]
        dy = qpos[a + 1] - qpos[pq + 1]
        dz = qpos[a + 2] - qpos[pq + 2]
        n = np.sqrt(dx * dx + dy * dy + dz * dz)
        if n < 1e-9:
            n = 1e-9
        qx = dx / n
        qy = dy / n
        qz = dz / n
        rvx = qvel[v] - qvel[pv]
        rvy = qvel[v + 1] - qvel[pv + 1]
        rvz = qvel[v + 2] - qvel[pv + 2]
        # w = q x dq with dq = (I - q q^T) dv / |d|; q x q = 0 so w = q x dv / |d|.
        wx = (qy * rvz - qz * rvy) / n
        wy = (qz * rvx - qx * rvz) / n
        wz = (qx * rvy - qy * rvx) / n
        out[6 + 3 * i] = qx
        out[7 + 3 * i] = qy
        out[8 + 3 * i] = qz
        out[12 + 3 * i] = wx
        out[13 + 3 * i] = wy
        out[14 + 3 * i] = wz
        for k in range(3):
            out[18 + 3 * i + k] = qpos[a + k]
            out[24 + 3 * i + k] = qvel[v + k]
            out[48 + 3 * i + k] = qvel[v + 3 + k]
        w0 = qpos[a + 3]
        x = qpos[a + 4]
        y = qpos[a + 5]
        z = qpos[a + 6]
        r = 30 + 9 * i
        out[r + 0] = 1 - 2 * (y * y + z * z)
        out[r + 1] = 2 * (x * y - w0 * z)
        out[r + 2] = 2 * (x * z + w0 * y)
        out[r + 3] = 2 * (x * y + w0 * z)
        out[r + 4] = 1 - 2 * (x * x + z * z)
        out[r + 5] = 2 * (y * z - w0 * x)
        out[r + 6] = 2 * (x * z - w0 * y)
        out[r + 7] = 2 * (y * z + w0 * x)
        out[r + 8] = 1 - 2 * (x * x + y * y)
        out[54 + i] = ten_force[i]
    for k in range(8):
        out[56 + k] = act[k]
    ok = True
    for k in range(STATE_BUFFER_SIZE):
        if not np.isfinite(out[k]):
            ok = False
    return ok


@njit(cache=True)
def _all_finite(x):
    for v in x.ravel():
        if not np.isfinite(v):
            return False
    return True


@njit(cache=True)
def _any_changed(a, b):
    """True if the int arrays differ (numba: ~1 us vs ~10 us for np.array_equal)."""
    changed = False
    for k in range(a.shape[0]):
        if a[k] != b[k]:
            changed = True
    return changed


@njit(cache=True)
def tendon_limit_forces(efc_type, efc_id, efc_force, tendon_ids, out):
    """Write to ``out`` (2,) each cable's tendon-limit constraint force (N; 0 when the row is
    absent: the cable is slack).

    Args:
        efc_type, efc_id, efc_force: MuJoCo's ``data.efc_type``, ``efc_id``, ``efc_force``.
        tendon_ids: (2,) int, the two cables' tendon ids.
    """
    out[0] = 0.0
    out[1] = 0.0
    for r in range(efc_type.shape[0]):
        if efc_type[r] == _LIMIT_TENDON:
            for i in range(2):
                if efc_id[r] == tendon_ids[i]:
                    out[i] += efc_force[r]


class Simulator:
    """Dual-quadrotor slung-load simulator (MuJoCo + inner attitude loop).

    Args:
        params: the *true* system parameters (use ``mismatched`` for model mismatch).
        disturbances: wind, measurement noise and rotor efficiency.
        body_rate_feedforward: use ``thrust_rate_w`` (when given to ``step``) for the
            inner loop's desired body rates and to interpolate ``u`` across substeps.
    """

    def __init__(self, params: SystemParams,
                 disturbances: DisturbanceConfig | None = None,
                 body_rate_feedforward: bool = True) -> None:
        self.params = params
        self.disturbances = disturbances or DisturbanceConfig()
        self.body_rate_feedforward = body_rate_feedforward
        self.model = build_model(params)
        self.data = mujoco.MjData(self.model)
        m = self.model
        self.substeps = params.rates.substeps
        self.physics_dt_s = params.rates.physics_dt_s
        self.control_dt_s = params.rates.control_dt_s

        self._payload_qadr = int(m.joint("payload").qposadr[0])
        self._payload_vadr = int(m.joint("payload").dofadr[0])
        self._uav_qadr = np.array([m.joint(f"uav{i}").qposadr[0] for i in range(2)], np.int64)
        self._uav_vadr = np.array([m.joint(f"uav{i}").dofadr[0] for i in range(2)], np.int64)
        self._tendon_ids = np.array([m.tendon(f"cable{i}").id for i in range(2)], np.int64)
        self._body_ids = np.array([m.body(n).id for n in ("payload", "uav0", "uav1")])
        act_ids = [m.actuator(f"uav{i}/thrust{k + 1}").id for i in range(2) for k in range(4)]
        if act_ids != list(range(8)):
            raise RuntimeError("actuator order must be uav0/thrust1..4, uav1/thrust1..4")
        self._hover_key = m.key("hover").id
        self._accel_adr = np.array([m.sensor(f"uav{i}/accel").adr[0] for i in range(2)])
        self._flags_sensor_on = int(m.opt.disableflags)
        self._flags_sensor_off = self._flags_sensor_on | int(mujoco.mjtDisableBit.mjDSBL_SENSOR)

        uavs = params.uavs
        self._inertia = np.array([u.inertia_kg_m2 for u in uavs], dtype=float)
        self._k_att = np.array(params.inner_loop.k_attitude_per_s2, dtype=float)
        self._k_rate = np.array(params.inner_loop.k_rate_per_s, dtype=float)
        self._mixer = np.stack([
            mixer_matrix(rotor_positions_b(u.arm_length_m), rotor_yaw_signs(), u.yaw_torque_coef_m)
            for u in uavs])
        self._rotor_min = np.array([u.rotor_thrust_min_n for u in uavs], dtype=float)
        self._rotor_max = np.array([u.rotor_thrust_max_n for u in uavs], dtype=float)
        self.set_rotor_efficiency(self.disturbances.rotor_efficiency)

        self._yaw_ref = np.zeros(2)
        self._u = np.zeros((2, 3))
        self._du = np.zeros((2, 3))
        self._u_sub = np.zeros((2, 3))
        self._ten = np.zeros(2)
        self._buf = np.zeros(STATE_BUFFER_SIZE)
        self._zeros23 = np.zeros((2, 3))
        self._rng = np.random.default_rng()
        self._wind: WindProcess | None = None
        self._warning_counts = np.zeros(len(self.data.warning), dtype=np.int64)
        self.warning: str | None = None
        self.state_valid = True
        self.reset()

    # ------------------------------------------------------------------ reset
    def reset(self, rng: np.random.Generator | None = None,
              payload_pos_w: np.ndarray | None = None) -> SystemState:
        """Back to the hover keyframe (optionally translated), zero velocities.

        Args:
            rng: generator for wind and noise (default: a fresh unseeded one).
            payload_pos_w: (3,) payload position of the hover formation (m).
        """
        m, d = self.model, self.data
        mujoco.mj_resetDataKeyframe(m, d, self._hover_key)
        self.set_rotor_efficiency(self.disturbances.rotor_efficiency)
        if payload_pos_w is not None:
            p = np.asarray(payload_pos_w, dtype=float)
            self._check_finite("payload_pos_w", p, (3,))
            shift = p - d.qpos[self._payload_qadr:self._payload_qadr + 3]
            for adr in (self._payload_qadr, *self._uav_qadr):
                d.qpos[adr:adr + 3] += shift
        self._yaw_ref[:] = 0.0
        self._rng = rng if rng is not None else np.random.default_rng()
        # The accelerometer noise has its own stream (a child of rng: spawning draws nothing
        # from rng), so enabling it leaves every other noise and gust sample unchanged.
        self._accel_rng = (self._rng.spawn(1)[0] if self.disturbances.noise.accelerometer_m_s2
                           else None)  # spawning costs ~60 us: only when it is needed
        wind = self.disturbances.wind
        self._wind = WindProcess(wind, self.control_dt_s, self._rng) if wind.active else None
        d.xfrc_applied[:] = 0.0
        mujoco.mj_forward(m, d)
        self._ten[:] = self._measure_tensions()
        self._warning_counts[:] = d.warning.number
        self.warning = None
        self.state_valid = True
        return self.state()

    # ------------------------------------------------------------------- step
    def step(self, thrust_w: np.ndarray, thrust_rate_w: np.ndarray | None = None,
             thrust_gain: np.ndarray | None = None) -> SystemState:
        """Advance one control period holding the thrust command.

        Args:
            thrust_w: (2, 3) thrust vectors u_i, world frame (N). Must be finite.
            thrust_rate_w: optional (2, 3) du/dt (N/s) for body-rate feed-forward and
                first-order interpolation of u across the substeps.
            thrust_gain: optional (2,) estimated thrust gain of each UAV in (0, 2]: the
                inner loop divides its torque commands by it (as PX4 scales its mixer
                output for battery sag), so a weak vehicle keeps its attitude bandwidth.
                The collective thrust is ``thrust_w`` as given (the payload layer has
                already corrected it).

        Returns:
            The true state after the step (``measured_state()`` adds sensor noise).
        """
        u = np.asarray(thrust_w, dtype=float)
        self._check_finite("thrust_w", u, (2, 3))
        self._u[:] = u
        if thrust_rate_w is not None and self.body_rate_feedforward:
            du = np.asarray(thrust_rate_w, dtype=float)
            self._check_finite("thrust_rate_w", du, (2, 3))
            self._du[:] = du
        else:
            self._du[:] = 0.0
        inertia = self._inertia
        if thrust_gain is not None:
            gain = np.asarray(thrust_gain, dtype=float)
            if gain.shape != (2,) or not np.all((gain > 0) & (gain <= 2)):
                raise SimulatorError(f"thrust_gain must be two numbers in (0, 2]; got {gain!r}")
            # tau = J (...) + w x J w is linear in J: scaling J scales the whole torque.
            inertia = self._inertia / gain[:, None]
        m, d = self.model, self.data
        if self._wind is not None:
            d.xfrc_applied[self._body_ids, :3] = self._wind.step()
        qpos, qvel, ctrl = d.qpos, d.qvel, d.ctrl
        u_sub = self._u_sub
        dt = self.physics_dt_s
        interpolate = thrust_rate_w is not None and self.body_rate_feedforward
        u_sub[:] = self._u
        opt = m.opt
        last = self.substeps - 1
        for k in range(self.substeps):
            if interpolate and k:
                u_sub += self._du * dt
            attitude_control(qpos, qvel, self._uav_qadr, self._uav_vadr, u_sub, self._du,
                             self._yaw_ref, inertia, self._k_att, self._k_rate,
                             self._mixer, self._rotor_min, self._rotor_max, ctrl)
            # Sensors only in the last substep, the only one read: the accelerometer
            # needs MuJoCo's post-constraint pass, which every substep would otherwise pay.
            opt.disableflags = self._flags_sensor_on if k == last else self._flags_sensor_off
            mujoco.mj_step(m, d)
        self._ten[:] = self._measure_tensions()
        self._check_warnings()
        return self.state()

    @property
    def wind(self) -> WindProcess | None:
        """The episode's wind process (mean and gust velocity), or None without wind."""
        return self._wind

    @property
    def wind_force_n(self) -> np.ndarray:
        """(3, 3) wind force on the payload, uav0 and uav1 (rows; N, world) applied over the
        last step: zeros after ``reset`` and without wind. A copy (fancy indexing)."""
        return self.data.xfrc_applied[self._body_ids, :3]

    def set_rotor_efficiency(self, efficiency: tuple[float, float] | np.ndarray) -> None:
        """Set each UAV's rotor efficiency (thrust factor in (0, 1] on its four rotors) from
        now on, e.g. for a mid-run failure; ``reset`` restores the configured one.

        It is the actuator gain: a rotor driven to thrust t (its motor state) delivers
        ``efficiency * t``; the inner loop does not see it.
        """
        eff = np.asarray(efficiency, dtype=float)
        if eff.shape != (2,) or not np.all((eff > 0) & (eff <= 1)):
            raise SimulatorError(f"efficiency must be two numbers in (0, 1]; got {efficiency!r}")
        for i in range(2):
            self.model.actuator_gainprm[4 * i:4 * i + 4, 0] = eff[i]
        self.rotor_efficiency = eff.copy()

    # --------------------------------------------------------------- read-out
    def state(self) -> SystemState:
        """The true state (no measurement noise)."""
        d = self.data
        ok = read_state(d.qpos, d.qvel, d.act, self._payload_qadr, self._payload_vadr,
                        self._uav_qadr, self._uav_vadr, self._ten, self._buf)
        if not ok:
            self.state_valid = False
            if self.warning is None:
                self.warning = "non-finite simulator state"
        sd = d.sensordata
        a0, a1 = self._accel_adr
        accel = np.array([sd[a0:a0 + 3], sd[a1:a1 + 3]])
        return self.unpack_state(self._buf.copy(), accel)

    def measured_state(self, state: SystemState | None = None) -> SystemState:
        """The state as sensors report it: ``state`` (default: true state) plus noise."""
        s = self.state() if state is None else state
        nz = self.disturbances.noise
        if not nz.active:
            return s
        # the N = 1 case of slung_env.sim.sensor_noise (the vector env's noise, N sub-envs)
        f = np.float64
        pos = np.array(s.payload_pos_w, f).reshape(1, 3)
        vel = np.array(s.payload_vel_w, f).reshape(1, 3)
        q = np.array(s.cable_dir, f).reshape(1, 2, 3)
        w = np.array(s.cable_omega_w, f).reshape(1, 2, 3)
        uav_pos = np.array(s.uav_pos_w, f).reshape(1, 2, 3)
        uav_vel = np.array(s.uav_vel_w, f).reshape(1, 2, 3)
        omega = np.array(s.uav_omega_b, f).reshape(1, 2, 3)
        ten = np.array(s.tension_n, f).reshape(1, 2)
        z = np.empty((1, NOISE_DRAWS))
        noise_draws(self._rng, noise_draw_count(nz), z[0])
        add_noise(_ONE, noise_sigmas(nz).reshape(1, 6), z, pos, vel, q, w, uav_pos, uav_vel,
                  omega, ten)
        return s._replace(
            payload_pos_w=pos[0], payload_vel_w=vel[0], cable_dir=q[0], cable_omega_w=w[0],
            uav_pos_w=uav_pos[0], uav_vel_w=uav_vel[0], uav_omega_b=omega[0],
            tension_n=ten[0],
            uav_specific_force_b=(s.uav_specific_force_b
                                  + self._accel_rng.normal(0.0, nz.accelerometer_m_s2, (2, 3))
                                  if nz.accelerometer_m_s2 and s.uav_specific_force_b is not None
                                  else s.uav_specific_force_b),
        )

    def unpack_state(self, b: np.ndarray, accel_b: np.ndarray) -> SystemState:
        """The ``SystemState`` of a ``read_state`` buffer ``b`` at this simulator's time.

        Args:
            b: (``STATE_BUFFER_SIZE``,) filled by ``read_state``; the state's arrays are
                views of it (copy it first if it is reused).
            accel_b: (2, 3) UAV accelerometer readings (m/s^2, body), or None.
        """
        ten = b[54:56]
        return SystemState(
            time_s=float(self.data.time),
            payload_pos_w=b[0:3],
            payload_vel_w=b[3:6],
            cable_dir=b[6:12].reshape(2, 3),
            cable_omega_w=b[12:18].reshape(2, 3),
            uav_pos_w=b[18:24].reshape(2, 3),
            uav_vel_w=b[24:30].reshape(2, 3),
            uav_rot_w=b[30:48].reshape(2, 3, 3),
            uav_omega_b=b[48:54].reshape(2, 3),
            tension_n=ten,
            slack=ten <= self.params.cables.slack_threshold_n,
            rotor_thrust_n=b[56:64].reshape(2, 4),
            uav_specific_force_b=accel_b,
        )

    def _measure_tensions(self) -> np.ndarray:
        d = self.data
        out = np.zeros(2)
        tendon_limit_forces(d.efc_type, d.efc_id, d.efc_force, self._tendon_ids, out)
        return out

    def _check_warnings(self) -> None:
        # The vectorised read (d.warning.number) costs ~0.5 us; iterating the list ~80 us.
        counts = self.data.warning.number
        if _any_changed(counts, self._warning_counts):
            names = [mujoco.mjtWarning(k).name for k in np.flatnonzero(counts
                                                                      != self._warning_counts)]
            self._warning_counts[:] = counts
            self.warning = f"MuJoCo warning: {', '.join(names)} at t={self.data.time:.3f} s"
            self.state_valid = False

    @staticmethod
    def _check_finite(name: str, x: np.ndarray, shape: tuple[int, ...]) -> None:
        if x.shape != shape:
            raise SimulatorError(f"{name} must have shape {shape}; got {x.shape}")
        if not _all_finite(x):
            bad = tuple(int(k) for k in np.argwhere(~np.isfinite(x))[0])
            raise SimulatorError(f"{name}{list(bad)} must be finite; got {float(x[bad])}")

    # ------------------------------------------------------------- test hooks
    def set_taut_state(self, payload_pos_w: np.ndarray, payload_vel_w: np.ndarray,
                       cable_dir: np.ndarray, cable_omega_w: np.ndarray,
                       uav_rot_w: np.ndarray | None = None,
                       uav_omega_b: np.ndarray | None = None) -> None:
        """Place the system in a taut configuration (UAVs at P_L + L_i q_i).

        Used by tests and scenario initialisation. Note that MuJoCo's soft constraints
        need ~20 steps to settle the centripetal term after such a jump (design §4).
        """
        d = self.data
        q = np.asarray(cable_dir, dtype=float)
        q = q / np.linalg.norm(q, axis=1, keepdims=True)
        w = np.asarray(cable_omega_w, dtype=float)
        p = np.asarray(payload_pos_w, dtype=float)
        v = np.asarray(payload_vel_w, dtype=float)
        lengths = self.params.cable_length_m + TAUT_STRETCH_M
        d.qpos[self._payload_qadr:self._payload_qadr + 3] = p
        d.qvel[self._payload_vadr:self._payload_vadr + 3] = v
        for i in range(2):
            a, b = self._uav_qadr[i], self._uav_vadr[i]
            d.qpos[a:a + 3] = p + lengths[i] * q[i]
            d.qvel[b:b + 3] = v + lengths[i] * np.cross(w[i], q[i])
            if uav_rot_w is not None:
                quat = np.zeros(4)
                mujoco.mju_mat2Quat(quat, np.asarray(uav_rot_w[i], dtype=float).ravel())
                d.qpos[a + 3:a + 7] = quat
            if uav_omega_b is not None:
                d.qvel[b + 3:b + 6] = uav_omega_b[i]
        mujoco.mj_forward(self.model, d)
        self._ten[:] = self._measure_tensions()
