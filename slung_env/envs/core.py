"""Shared task and step logic of the slung-load environments (Gymnasium and PettingZoo).

``SlungLoadCore`` owns the simulator, the scenario reference, the optional residual base
controller and every task definition: action -> thrust mapping, observation, reward
terms, cost / constraint violations and termination. The single-agent and the
multi-agent envs are thin API adapters over it (dm_control's Physics / Task /
Environment split: the simulator is the physics, this module the task, the envs the glue).

Hot path. One ``step`` is the simulator step (~65-100 us: 5 physics steps with the inner
loop) plus ~15 us here, measured: three numba kernels (``_clip_action``: finiteness check
and clip; ``_map_thrust``: u = u_base + scale a; ``_evaluate``: observation, reward terms,
violations, cost and termination in one pass), one reference sample and the info dict.
Mode differences (thrust vs residual) are bound once at construction, not branched on in
``step``. ``scripts/bench_env.py`` measures the envs.

Command hooks. After the action -> thrust mapping each installed hook may replace the
command (``hook(measured_state, thrust_w) -> HookResult``); the safety projection wrapper
is one. A hook can add named reward terms (summed into the reward) and info entries.
What happens to the base controller's thrust-rate feed-forward when a hook changes the
command is decided by ``slung_env.safety.feedforward.corrected_thrust_rate``.
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from collections.abc import Mapping
from typing import Any, NamedTuple, Protocol

import mujoco
import numpy as np
from numba import njit

from slung_env.control.base import Controller
from slung_env.model.mjcf import (
    HOVER_PAYLOAD_POS_M,
    TAUT_STRETCH_M,
    hover_rotor_thrusts,
    hover_uav_quat,  # the keyframe's UAV attitude; see _PhysicalRandomizer
)
from slung_env.model.params import SystemParams
from slung_env.scenarios.references import PayloadReference
from slung_env.safety.feedforward import corrected_thrust_rate
from slung_env.scenarios.scenario import ScenarioSpec, load_scenario
from slung_env.sim.disturbances import mismatched
from slung_env.sim.simulator import Simulator
from slung_env.sim.state import SystemState

__all__ = [
    "ACTION_MODES",
    "ACTION_SIZE",
    "OBS_SIZE",
    "OBS_LAYOUT",
    "REWARD_TERMS",
    "VIOLATION_NAMES",
    "TERMINATION_REASONS",
    "BASE_CONTROLLER_PREFERENCE",
    "RewardWeights",
    "CostWeights",
    "TerminationConfig",
    "Randomization",
    "ObservationScales",
    "HookResult",
    "CommandHook",
    "StepResult",
    "SlungLoadCore",
    "default_base_controller",
    "mirror_permutation",
    "RESET_OPTIONS",
]

ACTION_MODES = ("thrust", "residual")
#: Action dimension of the single-agent env: (u_1 delta, u_2 delta), world frame.
ACTION_SIZE = 6

#: Observation layout (start, stop, name, kind). ``kind`` says how the entry transforms
#: under the x -> -x mirror used for agent-relative observations: "vector" (M v),
#: "axial" (-M v: cross products, angular velocities, the body x axis), "scalar".
OBS_LAYOUT: tuple[tuple[int, int, str, str], ...] = (
    (0, 3, "payload_pos_error", "vector"),
    (3, 6, "payload_vel_error", "vector"),
    (6, 9, "reference_acc", "vector"),
    (9, 12, "cable_dir_0", "vector"),
    (12, 15, "cable_dir_1", "vector"),
    (15, 18, "cable_rate_0", "axial"),
    (18, 21, "cable_rate_1", "axial"),
    (21, 24, "uav_z_axis_0", "vector"),
    (24, 27, "uav_x_axis_0", "axial"),
    (27, 30, "uav_z_axis_1", "vector"),
    (30, 33, "uav_x_axis_1", "axial"),
    (33, 36, "uav_body_rate_0", "axial"),
    (36, 39, "uav_body_rate_1", "axial"),
    (39, 40, "tension_0", "scalar"),
    (40, 41, "tension_1", "scalar"),
    (41, 44, "last_action_0", "vector"),
    (44, 47, "last_action_1", "vector"),
)
OBS_SIZE = 47

REWARD_TERMS = ("tracking", "swing", "effort", "smoothness", "alive")
VIOLATION_NAMES = ("tension", "tilt", "thrust", "clearance", "cable_angle")
#: Termination reasons by kernel code (index 0: not terminated), then the Python-side ones.
TERMINATION_REASONS = (None, "non_finite_state", "ground_contact", "uav_collision",
                       "excessive_tilt", "out_of_bounds", "collision", "simulator_warning")

#: Residual-mode default base controller: the first of these that is registered.
BASE_CONTROLLER_PREFERENCE = ("at-dea", "dea", "dea-nominal", "pd", "hover-pd")

# Termination codes (indices into TERMINATION_REASONS).
(_T_NONE, _T_NON_FINITE, _T_GROUND, _T_UAV_COLLISION, _T_TILT, _T_BOUNDS, _T_COLLISION,
 _T_WARNING) = range(len(TERMINATION_REASONS))

# Layout of the kernel's float64 output vector.
_O_TERMS = 0                      # 5 reward terms, REWARD_TERMS order
_O_ALIVE = _O_TERMS + REWARD_TERMS.index("alive")
_O_VIOL = 5                       # 5 violations, VIOLATION_NAMES order
_O_COST = 10
_O_POS_ERR = 11                   # |P_L - P_ref| (m)
_O_SWING = 12                     # max angle(q_i, q_ref_i) (deg)
_O_UAV_DIST = 13                  # 3-D UAV-UAV distance (m)
_O_TILT = 14                      # max body tilt (deg)
_N_OUT = 15


from slung_env.envs.config import (  # noqa: E402 - re-exported here
    OBSERVATION_SCALES,
    RESIDUAL_SCALE_N,
    THRUST_SCALE_N,
    CostWeights,
    ObservationScales,
    Randomization,
    RewardWeights,
    TerminationConfig,
    check,
    from_mapping,
    is_num,
)


# --------------------------------------------------------------------------- hooks
class HookResult(NamedTuple):
    """What a command hook returns.

    Attributes:
        thrust_w: (2, 3) command to apply instead (N, world frame), finite.
        info: entries merged into the step's info (e.g. ``{"safety": {...}}``), or None.
        reward_terms: named terms added to the reward and to ``info["reward_terms"]``.
    """

    thrust_w: np.ndarray
    info: dict[str, Any] | None = None
    reward_terms: dict[str, float] | None = None


class CommandHook(Protocol):
    """Transforms the command after the action -> thrust mapping (e.g. a safety filter)."""

    def __call__(self, state: SystemState, thrust_w: np.ndarray) -> HookResult:
        """``state`` is the measured state the command is computed for; ``thrust_w`` (2, 3)."""
        ...


class StepResult(NamedTuple):
    """One core step: observation (OBS_SIZE,) float32 (world frame), reward, flags, info."""

    obs: np.ndarray
    reward: float
    terminated: bool
    truncated: bool
    info: dict[str, Any]


# --------------------------------------------------------------------------- kernels
@njit(cache=True)
def _clip_action(a_in, a_out):  # pragma: no cover - numba
    """Clip a (6,) action into [-1, 1] (into ``a_out``).

    Returns (index of the first non-finite entry or -1, max |a - clip(a)|); ``a_out`` is
    left untouched when an entry is non-finite.
    """
    for k in range(6):
        if not math.isfinite(a_in[k]):
            return k, 0.0
    clip = 0.0
    for k in range(6):
        x = a_in[k]
        y = x
        if y > 1.0:
            y = 1.0
        elif y < -1.0:
            y = -1.0
        d = abs(x - y)
        if d > clip:
            clip = d
        a_out[k] = y
    return -1, clip


@njit(cache=True)
def _map_thrust(u_base, scale, a, u_out):  # pragma: no cover - numba
    """u = u_base + scale * a, with a (6,) stacked per UAV."""
    for i in range(2):
        for j in range(3):
            u_out[i, j] = u_base[i, j] + scale * a[3 * i + j]


# Indices into the kernel constants (see SlungLoadCore._pack_constants).
_K_POS, _K_VEL, _K_ACC, _K_WRATE, _K_BRATE, _K_TEN0, _K_TEN1 = range(7)
(_K_W_POS, _K_W_VEL, _K_W_SWING, _K_W_EFFORT, _K_W_SMOOTH, _K_W_ALIVE) = range(7, 13)
(_K_T_MIN, _K_T_MAX, _K_TILT_MAX, _K_F_MIN, _K_F_MAX, _K_CLEAR, _K_ANG_MIN,
 _K_ANG_MAX) = range(13, 21)
(_K_C_TEN, _K_C_TILT, _K_C_THRUST, _K_C_CLEAR, _K_C_ANG) = range(21, 26)
(_K_FLOOR, _K_MIN_DIST, _K_MAX_TILT, _K_MAX_ERR) = range(26, 30)
(_K_G, _K_SIN_A, _K_COS_A) = range(30, 33)
_N_K = 33


@njit(cache=True)
def _angle_deg(cos_value):  # pragma: no cover - numba
    c = cos_value
    if c > 1.0:
        c = 1.0
    elif c < -1.0:
        c = -1.0
    return math.degrees(math.acos(c))


@njit(cache=True)
def _evaluate(m_pos, m_vel, m_q, m_w, m_rot, m_omb, m_ten,
              t_pos, t_vel, t_q, t_uav, t_rot, t_ten,
              ref, u, a, a_prev, k, obs, out):  # pragma: no cover - numba
    """Observation (measured state), reward terms, violations, cost and termination (true).

    Args:
        m_*: measured payload pos/vel (3,), cable dirs/rates (2, 3), UAV rotations
            (2, 3, 3), body rates (2, 3), tensions (2,).
        t_*: true payload pos/vel, cable dirs, UAV positions, rotations, tensions.
        ref: (5, 3) reference derivatives at the state's time.
        u: (2, 3) thrust command that was applied (N).
        a, a_prev: (6,) clipped action of this and the previous step.
        k: (_N_K,) constants.
        obs: (OBS_SIZE,) float32 output; out: (_N_OUT,) float64 output.

    Returns:
        Termination code (index into TERMINATION_REASONS), 0 if none.
    """
    # ---- observation (measured) ----
    for j in range(3):
        obs[j] = (m_pos[j] - ref[0, j]) / k[_K_POS]
        obs[3 + j] = (m_vel[j] - ref[1, j]) / k[_K_VEL]
    obs[6] = ref[2, 0] / k[_K_ACC]
    obs[7] = ref[2, 1] / k[_K_ACC]
    obs[8] = ref[2, 2] / k[_K_ACC]
    for i in range(2):
        for j in range(3):
            obs[9 + 3 * i + j] = m_q[i, j]
            obs[15 + 3 * i + j] = m_w[i, j] / k[_K_WRATE]
            obs[21 + 6 * i + j] = m_rot[i, j, 2]      # body z axis
            obs[24 + 6 * i + j] = m_rot[i, j, 0]      # body x axis
            obs[33 + 3 * i + j] = m_omb[i, j] / k[_K_BRATE]
    obs[39] = m_ten[0] / k[_K_TEN0]
    obs[40] = m_ten[1] / k[_K_TEN1]
    for j in range(6):
        obs[41 + j] = a[j]
    code = _T_NONE
    for j in range(obs.shape[0]):
        if not math.isfinite(obs[j]):
            code = _T_NON_FINITE
            obs[j] = 0.0  # keep the terminal observation inside the space

    # ---- reference formation (SPEC 5.4, zeroth order): hover formation rotated onto n ----
    fx = ref[2, 0]
    fy = ref[2, 1]
    fz = ref[2, 2] + k[_K_G]
    fn = math.sqrt(fx * fx + fy * fy + fz * fz)
    sa = k[_K_SIN_A]
    ca = k[_K_COS_A]
    qr = np.empty((2, 3))
    if fn > 1e-6 * k[_K_G] and 1.0 + fz / fn > 1e-6:
        na = fx / fn
        nb = fy / fn
        nc = fz / fn
        wn = 1.0 + nc
        r1x = 1.0 - na * na / wn
        r1y = -na * nb / wn
        r1z = -na
        for i in range(2):
            sg = -1.0 if i == 0 else 1.0
            qr[i, 0] = ca * na + sg * sa * r1x
            qr[i, 1] = ca * nb + sg * sa * r1y
            qr[i, 2] = ca * nc + sg * sa * r1z
    else:
        for i in range(2):
            qr[i, 0] = -sa if i == 0 else sa
            qr[i, 1] = 0.0
            qr[i, 2] = ca

    # ---- reward terms (true state) ----
    ep = 0.0
    ev = 0.0
    for j in range(3):
        ep += (t_pos[j] - ref[0, j]) ** 2
        ev += (t_vel[j] - ref[1, j]) ** 2
    ep = math.sqrt(ep)
    ev = math.sqrt(ev)
    swing = 0.0
    swing_max = 0.0
    for i in range(2):
        ang = _angle_deg(t_q[i, 0] * qr[i, 0] + t_q[i, 1] * qr[i, 1] + t_q[i, 2] * qr[i, 2])
        swing += math.radians(ang)
        if ang > swing_max:
            swing_max = ang
    eff = 0.0
    smo = 0.0
    for j in range(6):
        eff += a[j] * a[j]
        d = 0.5 * (a[j] - a_prev[j])
        smo += d * d
    out[_O_TERMS + 0] = -(k[_K_W_POS] * ep + k[_K_W_VEL] * ev)
    out[_O_TERMS + 1] = -k[_K_W_SWING] * swing
    out[_O_TERMS + 2] = -k[_K_W_EFFORT] * eff / 6.0
    out[_O_TERMS + 3] = -k[_K_W_SMOOTH] * smo / 6.0
    out[_O_POS_ERR] = ep
    out[_O_SWING] = swing_max

    # ---- constraint violations (true state, applied command), >= 0 ----
    v_ten = 0.0
    v_tilt = 0.0
    v_thr = 0.0
    v_ang = 0.0
    tilt_body = 0.0
    low_z = t_pos[2]
    for i in range(2):
        t = t_ten[i]
        v_ten += max(k[_K_T_MIN] - t, 0.0) + max(t - k[_K_T_MAX], 0.0)
        h = math.sqrt(u[i, 0] * u[i, 0] + u[i, 1] * u[i, 1])
        mag = math.sqrt(h * h + u[i, 2] * u[i, 2])
        v_tilt += max(math.degrees(math.atan2(h, u[i, 2])) - k[_K_TILT_MAX], 0.0)
        v_thr += max(k[_K_F_MIN] - mag, 0.0) + max(mag - k[_K_F_MAX], 0.0)
        ang = _angle_deg(t_q[i, 2])
        v_ang += max(k[_K_ANG_MIN] - ang, 0.0) + max(ang - k[_K_ANG_MAX], 0.0)
        tb = _angle_deg(t_rot[i, 2, 2])
        if tb > tilt_body:
            tilt_body = tb
        if t_uav[i, 2] < low_z:
            low_z = t_uav[i, 2]
    dx = t_uav[0, 0] - t_uav[1, 0]
    dy = t_uav[0, 1] - t_uav[1, 1]
    dz = t_uav[0, 2] - t_uav[1, 2]
    horiz = math.sqrt(dx * dx + dy * dy)
    dist = math.sqrt(horiz * horiz + dz * dz)
    v_clr = max(k[_K_CLEAR] - horiz, 0.0)
    out[_O_VIOL + 0] = v_ten
    out[_O_VIOL + 1] = v_tilt
    out[_O_VIOL + 2] = v_thr
    out[_O_VIOL + 3] = v_clr
    out[_O_VIOL + 4] = v_ang
    out[_O_COST] = (k[_K_C_TEN] * v_ten + k[_K_C_TILT] * v_tilt + k[_K_C_THRUST] * v_thr
                    + k[_K_C_CLEAR] * v_clr + k[_K_C_ANG] * v_ang)
    out[_O_UAV_DIST] = dist
    out[_O_TILT] = tilt_body

    # ---- termination (true state) ----
    if code == _T_NONE:
        if not (math.isfinite(ep) and math.isfinite(dist) and math.isfinite(tilt_body)):
            code = _T_NON_FINITE
        elif low_z < k[_K_FLOOR]:
            code = _T_GROUND
        elif dist < k[_K_MIN_DIST]:
            code = _T_UAV_COLLISION
        elif tilt_body > k[_K_MAX_TILT]:
            code = _T_TILT
        elif ep > k[_K_MAX_ERR]:
            code = _T_BOUNDS
    out[_O_ALIVE] = k[_K_W_ALIVE] if code == _T_NONE else 0.0
    for j in range(_N_OUT):
        if not math.isfinite(out[j]):
            out[j] = 0.0
    return code


# --------------------------------------------------------------------------- mirror
def mirror_permutation(layout: tuple[tuple[int, int, str, str], ...] = OBS_LAYOUT
                       ) -> tuple[np.ndarray, np.ndarray]:
    """Index and sign arrays that turn the world-frame observation into UAV 1's view.

    UAV 1 sees the system reflected through the y-z plane (``M = diag(-1, 1, 1)``), which
    maps the hover formation onto itself with the two vehicles swapped: vectors become
    ``M v``, axial quantities (angular velocities, and the body x axis, because the
    reflected attitude is ``M R M``) ``-M v``, and the index-0 / index-1 blocks swap so that
    "own" always comes first. ``obs_1 = obs[perm] * sign``.

    Args:
        layout: the observation layout (default: v0's ``OBS_LAYOUT``).

    Returns:
        (perm (n,) int, sign (n,) float32), n = the layout's size.
    """
    size = max(hi for _, hi, _, _ in layout)
    perm = np.arange(size)
    sign = np.ones(size, dtype=np.float32)
    by_name = {name: (lo, hi) for lo, hi, name, _ in layout}
    for lo, hi, name, kind in layout:
        if name.endswith(("_0", "_1")):
            other = name[:-1] + ("1" if name.endswith("_0") else "0")
            olo, ohi = by_name[other]
            perm[lo:hi] = np.arange(olo, ohi)
        if kind == "vector":
            sign[lo] = -1.0
        elif kind == "axial":
            sign[lo + 1:hi] = -1.0
    return perm, sign


# --------------------------------------------------------------------------- helpers
def default_base_controller() -> str:
    """The best registered controller for the residual mode (``BASE_CONTROLLER_PREFERENCE``)."""
    from slung_env.control.registry import CONTROLLER_NAMES
    for name in BASE_CONTROLLER_PREFERENCE:
        if name in CONTROLLER_NAMES:
            return name
    raise RuntimeError(f"no residual base controller registered; have {CONTROLLER_NAMES}")


#: Keys of ``reset(options=...)`` the envs understand.
RESET_OPTIONS = ("initial_offset_m",)


def _warn_unknown_options(options: Mapping[str, Any]) -> None:
    """Warn about unknown reset options (PettingZoo's API test requires accepting them)."""
    unknown = sorted(set(options) - set(RESET_OPTIONS))
    if unknown:
        warnings.warn(f"ignoring unknown reset option(s) {unknown}; known: {list(RESET_OPTIONS)}",
                      stacklevel=3)


class _PhysicalRandomizer:
    """Edits payload mass and cable lengths of a compiled model in place.

    Reproduces what ``build_mjcf`` derives from those two parameters (payload mass and
    inertia, tendon ranges, the hover keyframe's UAV poses and rotor states, the UAV bodies'
    initial poses) and then lets ``mj_setConst`` recompute the derived constants (subtree
    masses, inverse weights that set the constraint softness, ...), plus the two model
    statistics it does not update. A test checks the result against a freshly compiled
    model, array by array (only the visual ``stat.extent`` / ``stat.center`` differ).
    """

    def __init__(self, sim: Simulator) -> None:
        m = sim.model
        self._sim = sim
        self._payload = m.body("payload").id
        self._uav_bodies = [m.body(f"uav{i}").id for i in range(2)]
        self._uav_qadr = [int(m.joint(f"uav{i}").qposadr[0]) for i in range(2)]
        self._tendons = [m.tendon(f"cable{i}").id for i in range(2)]
        self._key = m.key("hover").id

    def apply(self, params: SystemParams) -> None:
        """Make the simulator's model match ``params`` (payload mass, cable lengths)."""
        sim = self._sim
        m = sim.model
        mass = params.payload.mass_kg
        m.body_mass[self._payload] = mass
        m.body_inertia[self._payload] = 0.4 * mass * params.payload.radius_m ** 2
        p_l = np.asarray(HOVER_PAYLOAD_POS_M)
        q_hover = params.hover_cable_dirs
        u_hover = params.hover_thrusts_w()
        lengths = params.cable_length_m
        for i in range(2):
            m.tendon_range[self._tendons[i]] = (0.0, lengths[i])
            pos = p_l + (lengths[i] + TAUT_STRETCH_M) * q_hover[i]
            quat = hover_uav_quat(u_hover[i])
            a = self._uav_qadr[i]
            m.key_qpos[self._key, a:a + 3] = pos
            m.key_qpos[self._key, a + 3:a + 7] = quat
            m.qpos0[a:a + 3] = pos
            m.qpos0[a + 3:a + 7] = quat
            m.qpos_spring[a:a + 3] = pos
            m.qpos_spring[a + 3:a + 7] = quat
            m.body_pos[self._uav_bodies[i]] = pos
            m.body_quat[self._uav_bodies[i]] = quat
        rotors = hover_rotor_thrusts(params).ravel()
        m.key_act[self._key] = rotors
        m.key_ctrl[self._key] = rotors
        mujoco.mj_setConst(m, sim.data)
        # What the compiler derives and mj_setConst leaves alone: spring lengths (no stiffness
        # here, kept for consistency) and the statistics the solver scales its tolerance by.
        # stat.extent / stat.center only size the visualisation and are left as built.
        for i in range(2):
            m.tendon_lengthspring[self._tendons[i]] = m.tendon_length0[self._tendons[i]]
        m.stat.meaninertia = float(np.mean(m.dof_M0))
        m.stat.meanmass = float(np.mean(m.body_mass[1:]))
        sim.params = params


# --------------------------------------------------------------------------- the core
class SlungLoadCore:
    """Task and step logic shared by ``SlungLoadEnv`` and the PettingZoo parallel env.

    Args:
        params: nominal model parameters (task, observation scales, base controller,
            safety projection); ``SystemParams()`` if None.
        scenario: a scenario name (``configs/scenarios``) or a ``ScenarioSpec``; its
            reference, disturbances, model mismatch and initial offset are used.
        action_mode: ``"thrust"`` (u = u_hover + thrust_scale_n a) or ``"residual"``
            (u = u_base + residual_scale_n a).
        thrust_scale_n: N per unit action in thrust mode, per axis.
        residual_scale_n: N per unit action in residual mode, per axis.
        base_controller: residual base: a registered name or a ``Controller``; None picks
            ``default_base_controller()``. Ignored in thrust mode.
        base_controller_config: config mapping for ``make_controller`` (None: its YAML).
        reward_weights, cost_weights, termination, randomization: dataclass instances or
            mappings of their fields (unknown keys raise ValueError).
        episode_length_s: episode length (s), a whole number of control periods; None = the
            scenario reference's duration.
    """

    def __init__(self, *, params: SystemParams | None = None,
                 scenario: str | ScenarioSpec = "hover", action_mode: str = "thrust",
                 thrust_scale_n: float = THRUST_SCALE_N,
                 residual_scale_n: float = RESIDUAL_SCALE_N,
                 base_controller: str | Controller | None = None,
                 base_controller_config: Mapping[str, Any] | None = None,
                 reward_weights: RewardWeights | Mapping[str, Any] | None = None,
                 cost_weights: CostWeights | Mapping[str, Any] | None = None,
                 termination: TerminationConfig | Mapping[str, Any] | None = None,
                 randomization: Randomization | Mapping[str, Any] | None = None,
                 episode_length_s: float | None = None) -> None:
        params = SystemParams() if params is None else params
        check(isinstance(params, SystemParams), "params", "a SystemParams", params)
        if isinstance(scenario, str):
            scenario = load_scenario(scenario)
        check(isinstance(scenario, ScenarioSpec), "scenario",
               "a scenario name or a ScenarioSpec", scenario)
        check(action_mode in ACTION_MODES, "action_mode", f"one of {ACTION_MODES}",
               action_mode)
        check(is_num(thrust_scale_n) and thrust_scale_n > 0, "thrust_scale_n",
               "a finite number > 0 (N)", thrust_scale_n)
        check(is_num(residual_scale_n) and residual_scale_n > 0, "residual_scale_n",
               "a finite number > 0 (N)", residual_scale_n)
        self.params = params
        self.scenario = scenario
        self.action_mode = action_mode
        self.thrust_scale_n = float(thrust_scale_n)
        self.residual_scale_n = float(residual_scale_n)
        self.reward_weights = from_mapping(RewardWeights, reward_weights, "reward_weights")
        self.cost_weights = from_mapping(CostWeights, cost_weights, "cost_weights")
        self.termination = from_mapping(TerminationConfig, termination, "termination")
        self.randomization = from_mapping(Randomization, randomization, "randomization")
        self.reference: PayloadReference = scenario.make_reference()

        self.dt = params.rates.control_dt_s
        length = self.reference.duration_s if episode_length_s is None else episode_length_s
        check(is_num(length) and length > 0, "episode_length_s", "a finite number > 0 (s)",
               episode_length_s)
        steps = round(float(length) / self.dt)
        check(steps >= 1 and abs(steps * self.dt - float(length)) <= 1e-9 * max(1.0, length),
               "episode_length_s", f"a whole multiple of the control period {self.dt} s",
               episode_length_s)
        self.max_steps = int(steps)
        self.episode_length_s = steps * self.dt

        self._sim_params = scenario.sim_params(params)
        self.sim = Simulator(self._sim_params, disturbances=scenario.disturbances)
        self._base_disturbances = scenario.disturbances
        self._randomizer = _PhysicalRandomizer(self.sim)
        self._noise = scenario.disturbances.noise.active

        self._u_hover = params.hover_thrusts_w()
        if action_mode == "thrust":
            self.controller: Controller | None = None
            self._scale = self.thrust_scale_n
            self._base_command = self._hover_command
        else:
            self.controller = self._make_base(base_controller, base_controller_config)
            self._scale = self.residual_scale_n
            self._base_command = self._residual_command
        self._k = self._pack_constants()
        self._hooks: list[CommandHook] = []
        self._rate_rule: Any = None

        self._a = np.zeros(ACTION_SIZE)
        self._a_prev = np.zeros(ACTION_SIZE)
        self._eval_out = np.zeros(_N_OUT)
        self._steps = 0
        self.state: SystemState | None = None
        self.measured: SystemState | None = None
        self.domain: dict[str, Any] = {}

    # ------------------------------------------------------------------ construction
    def _make_base(self, base: str | Controller | None,
                   config: Mapping[str, Any] | None) -> Controller:
        if base is None:
            base = default_base_controller()
        if isinstance(base, str):
            from slung_env.control.registry import make_controller
            return make_controller(base, self.params, config)
        check(callable(getattr(base, "compute", None)) and callable(getattr(base, "reset",
                                                                             None)),
               "base_controller", "a controller name or an object with reset() and compute()",
               base)
        return base

    @property
    def hover_thrust_w(self) -> np.ndarray:
        """(2, 3) hover thrust vectors (N): the thrust-mode action origin (copy)."""
        return self._u_hover.copy()

    def observe(self, measured: SystemState, derivs: np.ndarray, last_thrust_w: np.ndarray,
                action: np.ndarray, prev_action: np.ndarray) -> np.ndarray:
        """The (47,) float32 observation the env would emit for ``measured``.

        For policy adapters outside the env (``agents.policies``): the same kernel as
        ``step``, with the measured state standing in for the true one (the reward and
        termination parts of the kernel's output are discarded).

        Args:
            measured: the state the policy sees.
            derivs: (5, 3) reference sample at the current time.
            last_thrust_w: (2, 3) command applied in the previous cycle (N).
            action, prev_action: (6,) current and previous actions in [-1, 1].
        """
        obs = np.empty(OBS_SIZE, dtype=np.float32)
        ms = measured
        _evaluate(ms.payload_pos_w, ms.payload_vel_w, ms.cable_dir, ms.cable_omega_w,
                  ms.uav_rot_w, ms.uav_omega_b, ms.tension_n,
                  ms.payload_pos_w, ms.payload_vel_w, ms.cable_dir, ms.uav_pos_w, ms.uav_rot_w,
                  ms.tension_n, np.ascontiguousarray(derivs, dtype=np.float64),
                  np.asarray(last_thrust_w, dtype=np.float64), action, prev_action, self._k,
                  obs, np.zeros(_N_OUT))
        return obs

    def _pack_constants(self) -> np.ndarray:
        p = self.params
        sc = OBSERVATION_SCALES
        lim = p.limits
        rw, cw, tc = self.reward_weights, self.cost_weights, self.termination
        half = math.radians(p.formation_half_angle_deg)
        k = np.zeros(_N_K)
        k[_K_POS] = sc.position_m
        k[_K_VEL] = sc.velocity_m_s
        k[_K_ACC] = p.gravity_m_s2 if sc.acceleration_m_s2 is None else sc.acceleration_m_s2
        k[_K_WRATE] = sc.cable_rate_rad_s
        k[_K_BRATE] = sc.body_rate_rad_s
        k[_K_TEN0], k[_K_TEN1] = p.hover_tension_n
        k[_K_W_POS] = rw.tracking_per_m
        k[_K_W_VEL] = rw.tracking_per_m_s
        k[_K_W_SWING] = rw.swing_per_rad
        k[_K_W_EFFORT] = rw.effort
        k[_K_W_SMOOTH] = rw.smoothness
        k[_K_W_ALIVE] = rw.alive
        k[_K_T_MIN] = lim.tension_min_n
        k[_K_T_MAX] = lim.tension_max_n
        k[_K_TILT_MAX] = lim.tilt_max_deg
        k[_K_F_MIN] = lim.thrust_min_n
        k[_K_F_MAX] = lim.thrust_max_n
        k[_K_CLEAR] = lim.clearance_m
        k[_K_ANG_MIN] = lim.cable_angle_min_deg
        k[_K_ANG_MAX] = lim.cable_angle_max_deg
        k[_K_C_TEN] = cw.tension_per_n
        k[_K_C_TILT] = cw.tilt_per_deg
        k[_K_C_THRUST] = cw.thrust_per_n
        k[_K_C_CLEAR] = cw.clearance_per_m
        k[_K_C_ANG] = cw.cable_angle_per_deg
        k[_K_FLOOR] = tc.floor_height_m
        k[_K_MIN_DIST] = tc.min_uav_distance_m
        k[_K_MAX_TILT] = tc.max_tilt_deg
        k[_K_MAX_ERR] = tc.max_position_error_m
        k[_K_G] = p.gravity_m_s2
        k[_K_SIN_A] = math.sin(half)
        k[_K_COS_A] = math.cos(half)
        return k

    # ------------------------------------------------------------------ task hooks
    def set_episode(self, reference: PayloadReference | None = None,
                    true_params: SystemParams | None = None,
                    disturbances: Any = None) -> None:
        """Replace, for the episodes from the next ``reset`` on, the reference, the simulator's
        true parameters (payload mass, cable lengths) and its disturbances; None keeps one.

        Used by per-episode tasks (``slung_env.envs.tracking``); call it before ``reset``.
        """
        if reference is not None:
            self.reference = reference
        if true_params is not None:
            self._randomizer.apply(true_params)
        if disturbances is not None:
            self.sim.disturbances = disturbances

    def set_base_command(self, command: Any) -> None:
        """Replace the action origin: ``command()`` -> (u_base (2, 3) N, thrust rate or None,
        info entries or None), called once per step at the current time and state."""
        check(callable(command), "command", "a callable", command)
        self._base_command = command

    def set_command_rate(self, rule: Any) -> None:
        """Replace the thrust-rate feed-forward sent with the command:
        ``rule(u_nominal (2, 3) N, base_rate or None) -> rate (2, 3) N/s or None``, called once
        per step after the action mapping (before the command hooks); None: the base
        command's rate (the default)."""
        check(rule is None or callable(rule), "rule", "None or a callable", rule)
        self._rate_rule = rule

    # ------------------------------------------------------------------ hooks
    def add_command_hook(self, hook: CommandHook) -> None:
        """Install ``hook`` after the action mapping (hooks run in installation order)."""
        if not callable(hook):
            raise TypeError(f"hook must be callable; got {type(hook).__name__}")
        self._hooks.append(hook)

    def remove_command_hook(self, hook: CommandHook) -> None:
        """Remove a hook installed with ``add_command_hook`` (no error if absent)."""
        if hook in self._hooks:
            self._hooks.remove(hook)

    @property
    def command_hooks(self) -> tuple[CommandHook, ...]:
        return tuple(self._hooks)

    # ------------------------------------------------------------------ properties
    @property
    def time_s(self) -> float:
        """Episode time of the current state (s)."""
        return self._steps * self.dt

    @property
    def steps(self) -> int:
        return self._steps

    @property
    def sim_params(self) -> SystemParams:
        """The simulator's (true) parameters of the current episode."""
        return self.sim.params

    # ------------------------------------------------------------------ reset
    def reset(self, rng: np.random.Generator, initial_offset_m: Any = None
              ) -> tuple[np.ndarray, dict[str, Any]]:
        """Start an episode: draw the randomisation, reset simulator and base controller.

        Args:
            rng: the env's ``np_random`` (all randomness of the episode comes from it).
            initial_offset_m: optional (3,) payload offset from the reference start (m),
                replacing the scenario's offset and its randomisation.

        Returns:
            (observation (OBS_SIZE,) float32, info).
        """
        rnd = self.randomization
        base = self._sim_params
        mass = base.payload.mass_kg
        lengths = tuple(float(x) for x in base.cable_length_m)
        if rnd.payload_mass_kg is not None:
            mass = float(rng.uniform(*rnd.payload_mass_kg))
        if rnd.cable_length_m is not None:
            lengths = tuple(float(x) for x in rng.uniform(*rnd.cable_length_m, size=2))
        if rnd.physical:
            self._randomizer.apply(mismatched(base, mass, lengths))
        wind = self._base_disturbances.wind
        if rnd.wind_speed_m_s is not None or rnd.gust_std_m_s is not None:
            mean = wind.mean_m_s
            if rnd.wind_speed_m_s is not None:
                speed = rng.uniform(*rnd.wind_speed_m_s)
                heading = rng.uniform(0.0, 2.0 * math.pi)
                mean = (float(speed * math.cos(heading)), float(speed * math.sin(heading)), 0.0)
            gust = wind.gust_std_m_s
            if rnd.gust_std_m_s is not None:
                gust = float(rng.uniform(*rnd.gust_std_m_s))
            wind = dataclasses.replace(wind, mean_m_s=mean, gust_std_m_s=gust)
            self.sim.disturbances = dataclasses.replace(self._base_disturbances, wind=wind)
        if initial_offset_m is None:
            offset = np.asarray(self.scenario.initial_offset_m, dtype=float)
            half = np.asarray(rnd.initial_offset_m)
            if half.any():
                offset = offset + rng.uniform(-half, half)
        else:
            offset = np.asarray(initial_offset_m, dtype=float)
            check(offset.shape == (3,) and bool(np.isfinite(offset).all()),
                   "initial_offset_m", "three finite numbers (m)", initial_offset_m)

        start = self.reference.sample(0.0)[0] + offset
        self._steps = 0
        self._noise = self.sim.disturbances.noise.active  # set_episode may change the noise
        self.state = self.sim.reset(rng=rng, payload_pos_w=start)
        self.measured = self.sim.measured_state(self.state) if self._noise else self.state
        if self.controller is not None:
            self.controller.reset(self.measured)
        self._a[:] = 0.0
        self._a_prev[:] = 0.0
        obs = np.empty(OBS_SIZE, dtype=np.float32)
        s, ms = self.state, self.measured
        _evaluate(ms.payload_pos_w, ms.payload_vel_w, ms.cable_dir, ms.cable_omega_w,
                  ms.uav_rot_w, ms.uav_omega_b, ms.tension_n,
                  s.payload_pos_w, s.payload_vel_w, s.cable_dir, s.uav_pos_w, s.uav_rot_w,
                  s.tension_n, self.reference.sample(0.0), self._u_hover, self._a,
                  self._a_prev, self._k, obs, self._eval_out)
        self.domain = {
            "payload_mass_kg": float(self.sim.params.payload.mass_kg),
            "cable_length_m": tuple(float(x) for x in self.sim.params.cable_length_m),
            "wind_mean_m_s": tuple(self.sim.disturbances.wind.mean_m_s),
            "gust_std_m_s": float(self.sim.disturbances.wind.gust_std_m_s),
            "initial_offset_m": tuple(float(x) for x in offset),
        }
        info = {"scenario": self.scenario.name, "domain": dict(self.domain),
                "tension_n": s.tension_n.copy(), "time_s": 0.0}
        return obs, info

    # ------------------------------------------------------------------ step
    def _hover_command(self) -> tuple[np.ndarray, np.ndarray | None, dict[str, Any] | None]:
        return self._u_hover, None, None

    def _residual_command(self) -> tuple[np.ndarray, np.ndarray | None, dict[str, Any] | None]:
        out = self.controller.compute(self.time_s, self.measured, self.reference)
        extra = {"base_thrust_w": np.array(out.thrust_w, dtype=float), "base_ok": bool(out.ok)}
        if not out.ok:
            extra["base_message"] = out.message
        return out.thrust_w, out.thrust_rate_w, extra

    def step(self, action: Any) -> StepResult:
        """Advance one control period.

        Args:
            action: (6,) world-frame action in [-1, 1] (values outside are clipped and
                reported in ``info["action_clipped"]`` / ``info["action_clip_amount"]``).

        Raises:
            ValueError: wrong shape, or a non-finite element (the message names it).
            RuntimeError: ``step`` before ``reset``.
        """
        if self.state is None:
            raise RuntimeError("call reset() before step()")
        a_in = np.asarray(action, dtype=np.float64)
        if a_in.shape != (ACTION_SIZE,):
            raise ValueError(f"action must have shape ({ACTION_SIZE},); got {a_in.shape}")
        self._a_prev[:] = self._a
        bad, clip = _clip_action(a_in, self._a)
        if bad >= 0:
            raise ValueError(f"action[{bad}] must be finite; got {a_in[bad]}")
        u_base, rate, extra = self._base_command()
        u = np.empty((2, 3))
        _map_thrust(np.asarray(u_base, dtype=np.float64), self._scale, self._a, u)
        if self._rate_rule is not None:
            rate = self._rate_rule(u, rate)

        info: dict[str, Any] = {}
        hook_terms: dict[str, float] = {}
        for hook in self._hooks:
            res = hook(self.measured, u)
            u_new = np.asarray(res.thrust_w, dtype=np.float64).reshape(2, 3)
            rate = corrected_thrust_rate(rate, u, u_new)
            u = u_new
            if res.info:
                info.update(res.info)
            if res.reward_terms:
                hook_terms.update(res.reward_terms)

        state = self.sim.step(u, rate)
        self._steps += 1
        self.state = state
        self.measured = measured = self.sim.measured_state(state) if self._noise else state
        t = self._steps * self.dt
        obs = np.empty(OBS_SIZE, dtype=np.float32)
        out = self._eval_out
        code = _evaluate(measured.payload_pos_w, measured.payload_vel_w, measured.cable_dir,
                         measured.cable_omega_w, measured.uav_rot_w, measured.uav_omega_b,
                         measured.tension_n, state.payload_pos_w, state.payload_vel_w,
                         state.cable_dir, state.uav_pos_w, state.uav_rot_w, state.tension_n,
                         self.reference.sample(t), u, self._a, self._a_prev, self._k, obs, out)
        warning = self.sim.warning
        if code == _T_NONE:
            if warning is not None:
                code = _T_WARNING
            elif self.termination.on_contact and self.sim.data.ncon > 0:
                code = _T_COLLISION
        terminated = code != _T_NONE
        if terminated:  # the alive bonus is for surviving steps only
            out[_O_ALIVE] = 0.0
        vals = out.tolist()
        terms = dict(zip(REWARD_TERMS, vals[_O_TERMS:_O_TERMS + len(REWARD_TERMS)],
                         strict=True))
        for name, value in hook_terms.items():
            terms[name] = float(value)
        reward = sum(terms.values())
        truncated = (not terminated) and self._steps >= self.max_steps

        info["reward_terms"] = terms
        info["cost"] = vals[_O_COST]
        info["constraint_violation"] = dict(zip(
            VIOLATION_NAMES, vals[_O_VIOL:_O_VIOL + len(VIOLATION_NAMES)], strict=True))
        info["tension_n"] = state.tension_n.copy()
        info["termination_reason"] = TERMINATION_REASONS[code]
        info["action_clipped"] = clip > 0.0
        info["action_clip_amount"] = float(clip)
        info["thrust_w"] = u.copy()
        info["time_s"] = t
        info["position_error_m"] = vals[_O_POS_ERR]
        if warning is not None:
            info["simulator_warning"] = warning
        if extra is not None:
            info.update(extra)
        return StepResult(obs, float(reward), terminated, truncated, info)
