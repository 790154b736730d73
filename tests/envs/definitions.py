"""The documented definitions of the slung-load task, restated in plain numpy (a test oracle).

Each function states one definition as the documentation gives it (``docs/tasks.md``,
``docs/design.md`` sections 3, 5.4 and 13, and the module docstrings of
``slung_env.envs.rewards``, ``costs``, ``observation``, ``formation_observation``,
``error_integral``, ``external_force``, ``tracking`` and ``tracking_adapter``). Nothing here
calls the code under test: scales, limits, horizons and formulas are written out again, so a
change to any of them in the package makes ``test_*_definitions.py`` fail. The only inputs
taken from the package are the ones a definition is *about*: the state (true or measured),
the reference object, the actions, the nominal model's masses, lengths, g and formation
angle, and the weights / thresholds of the env's config tree.

Derivatives of the quasi-static formation are taken numerically here (directional finite
differences in acceleration space, central differences in time), a different route from the
package's analytic kernel.

The second part (``rollout``) records real episodes of the registered envs for the tests.
"""

from __future__ import annotations

import math
from functools import cache
from typing import Any, NamedTuple

import gymnasium as gym
import numpy as np

from slung_env.wrappers.safety import SafetyProjection

E3 = np.array([0.0, 0.0, 1.0])

# --------------------------------------------------------------------------- documented numbers
#: Control period (s): the agent runs at 200 Hz (docs/tasks.md).
CONTROL_DT_S = 1.0 / 200.0
#: Observation scales (docs/tasks.md "Observations"; ``ObservationScales``): each entry is
#: divided by its scale; the reference acceleration by g, the tensions by the hover tension.
POSITION_SCALE_M = 1.0
VELOCITY_SCALE_M_S = 2.0
CABLE_RATE_SCALE_RAD_S = 5.0
BODY_RATE_SCALE_RAD_S = 10.0
#: Lookahead horizons (s) of the tracking observation (docs/design.md section 13).
LOOKAHEAD_S = (0.1, 0.25, 0.5, 1.0)
#: The error integral is observed in m s per unit (``error_integral``).
INTEGRAL_SCALE_M_S = 1.0
#: The external-force estimate: N per unit, low-pass time constant (s) (``external_force``).
FORCE_SCALE_N = 1.0
FORCE_FILTER_S = 0.1
#: Physical limits of docs/design.md section 3 (the soft limits the cost measures).
THRUST_MIN_N, THRUST_MAX_N = 0.5, 34.0
TILT_MAX_DEG = 40.0
TENSION_MIN_N, TENSION_MAX_N = 0.5, 12.0
CABLE_ANGLE_MIN_DEG, CABLE_ANGLE_MAX_DEG = 20.0, 70.0
CLEARANCE_M = 0.75
#: Termination thresholds (``SlungLoadEnv`` docstring "Episode end", docs/tasks.md).
FLOOR_HEIGHT_M = 0.1
MIN_UAV_DISTANCE_M = 0.5
MAX_TILT_DEG = 75.0
MAX_POSITION_ERROR_M = 3.0
#: The termination codes by name, in their order of precedence (``SlungLoadEnv`` docstring).
CODES = {"none": 0, "non_finite_state": 1, "ground_contact": 2, "uav_collision": 3,
         "excessive_tilt": 4, "out_of_bounds": 5, "collision": 6, "simulator_warning": 7}


# --------------------------------------------------------------------------- geometry
def angle_deg(u: np.ndarray, v: np.ndarray) -> float:
    """Angle between two vectors (deg)."""
    c = float(np.dot(u, v) / (np.linalg.norm(u) * np.linalg.norm(v)))
    return math.degrees(math.acos(min(1.0, max(-1.0, c))))


def band_violation(x: float, lo: float, hi: float) -> float:
    """Distance of ``x`` outside [lo, hi] (0 inside)."""
    return max(lo - x, 0.0) + max(x - hi, 0.0)


def hover_cable_dirs(params: Any) -> np.ndarray:
    """(2, 3) hover formation (design section 3): cables in the x-z plane at the half angle
    from vertical, ``q1 = (-s, 0, c)``, ``q2 = (s, 0, c)``."""
    a = math.radians(params.formation_half_angle_deg)
    return np.array([[-math.sin(a), 0.0, math.cos(a)], [math.sin(a), 0.0, math.cos(a)]])


def hover_tension_n(params: Any) -> float:
    """Static hover tension of each cable: ``m_L g / (2 cos alpha)`` (N)."""
    return (params.payload.mass_kg * params.gravity_m_s2
            / (2.0 * math.cos(math.radians(params.formation_half_angle_deg))))


def hover_thrusts_w(params: Any) -> np.ndarray:
    """(2, 3) hover thrusts ``u_i = m_i g e3 + T^h q^h_i`` (N, world)."""
    u = hover_tension_n(params) * hover_cable_dirs(params)
    u[:, 2] += np.asarray(params.uav_mass_kg, dtype=float) * params.gravity_m_s2
    return u


# --------------------------------------------------------------------------- formation (5.4)
def formation_dirs(acc: np.ndarray, params: Any) -> np.ndarray:
    """(2, 3) quasi-static formation: the hover formation rotated by the minimal rotation
    taking e3 onto ``n = F / |F|``, ``F = m_L (a_ref + g e3)`` (Rodrigues' formula)."""
    f = np.asarray(acc, dtype=float) + params.gravity_m_s2 * E3
    n = f / np.linalg.norm(f)
    k = np.cross(E3, n)
    kx = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    rot = np.eye(3) + kx + kx @ kx / (1.0 + n[2])
    return hover_cable_dirs(params) @ rot.T


def formation_tension_n(acc: np.ndarray, params: Any) -> float:
    """Equal formation tension ``T* = m_L |a_ref + g e3| / (2 cos alpha)`` (N)."""
    f = np.asarray(acc, dtype=float) + params.gravity_m_s2 * E3
    return (params.payload.mass_kg * float(np.linalg.norm(f))
            / (2.0 * math.cos(math.radians(params.formation_half_angle_deg))))


def _directional(fun: Any, x: np.ndarray, v: np.ndarray, order: int, eps: float) -> np.ndarray:
    """First or second derivative of ``fun`` at ``x`` along ``v`` (central differences)."""
    size = float(np.linalg.norm(v))
    if size == 0.0:
        return np.zeros_like(fun(x))
    d = v / size
    if order == 1:
        return size * (fun(x + eps * d) - fun(x - eps * d)) / (2.0 * eps)
    return size ** 2 * (fun(x + eps * d) - 2.0 * fun(x) + fun(x - eps * d)) / eps ** 2


def formation_with_rates(derivs: np.ndarray, params: Any) -> tuple[np.ndarray, ...]:
    """(q*, dq*/dt, d2q*/dt2), each (2, 3), of a reference sample ``derivs`` (5, 3): q* is a
    function of the acceleration, so ``dq* = Dq[jerk]`` and ``ddq* = D2q[jerk, jerk] +
    Dq[snap]``."""
    acc, jerk, snap = (np.asarray(derivs[k], dtype=float) for k in (2, 3, 4))

    def q(a: np.ndarray) -> np.ndarray:
        return formation_dirs(a, params)

    dq = _directional(q, acc, jerk, 1, 1e-4)
    ddq = _directional(q, acc, jerk, 2, 1e-3) + _directional(q, acc, snap, 1, 1e-4)
    return q(acc), dq, ddq


def feedforward_thrust_w(derivs: np.ndarray, params: Any) -> np.ndarray:
    """(2, 3) feed-forward thrusts ``u*_i = m_i (a_ref + g e3 + L_i ddq*_i) + T* q*_i`` (N)."""
    q, _, ddq = formation_with_rates(derivs, params)
    f = np.asarray(derivs[2], dtype=float) + params.gravity_m_s2 * E3
    m = np.asarray(params.uav_mass_kg, dtype=float)[:, None]
    lengths = np.asarray(params.cable_length_m, dtype=float)[:, None]
    return m * (f + lengths * ddq) + formation_tension_n(derivs[2], params) * q


def thrust_axis_rate(reference: Any, t: float, params: Any, h: float = 1e-3) -> np.ndarray:
    """(2, 3) ``dz*/dt`` of the feed-forward thrust axes ``z* = u* / |u*|`` at ``t`` (1/s):
    central difference in time (forward at t < h, where episodes start at rest)."""
    def axes(time: float) -> np.ndarray:
        u = feedforward_thrust_w(reference.sample(time), params)
        return u / np.linalg.norm(u, axis=1, keepdims=True)

    lo = max(t - h, 0.0)
    return (axes(t + h) - axes(lo)) / (t + h - lo)


# --------------------------------------------------------------------------- rewards
def reward_terms(state: Any, derivs: np.ndarray, action: np.ndarray, prev_action: np.ndarray,
                 weights: Any, params: Any, terminated: bool) -> dict[str, float]:
    """The reward terms of one step (``slung_env.envs.rewards`` table, true state):
    tracking, swing (against the quasi-static formation), effort, smoothness, alive."""
    a = np.asarray(action, dtype=float)
    da = (a - np.asarray(prev_action, dtype=float)) / 2.0
    q_ref = formation_dirs(derivs[2], params)
    swing_rad = sum(math.radians(angle_deg(state.cable_dir[i], q_ref[i])) for i in range(2))
    return {
        "tracking": -(weights.tracking_per_m
                      * float(np.linalg.norm(state.payload_pos_w - derivs[0]))
                      + weights.tracking_per_m_s
                      * float(np.linalg.norm(state.payload_vel_w - derivs[1]))),
        "swing": -weights.swing_per_rad * swing_rad,
        "effort": -weights.effort * float(np.mean(a ** 2)),
        "smoothness": -weights.smoothness * float(np.mean(da ** 2)),
        "alive": 0.0 if terminated else weights.alive,
    }


def projection_term(applied_w: np.ndarray, nominal_w: np.ndarray, penalty_per_n: float) -> float:
    """The shield's reward term ``-k |u* - u_nom|`` (``slung_env.wrappers.safety``)."""
    return -penalty_per_n * float(np.linalg.norm(np.asarray(applied_w) - np.asarray(nominal_w)))


# --------------------------------------------------------------------------- costs
def violations(state: Any, thrust_w: np.ndarray) -> dict[str, float]:
    """Each limit's violation (``slung_env.envs.costs`` table; true state, applied command),
    summed over UAVs / cables, 0 when met; keys are the info keys."""
    u = np.asarray(thrust_w, dtype=float)
    horizontal = float(np.linalg.norm(state.uav_pos_w[0, :2] - state.uav_pos_w[1, :2]))
    return {
        "violation_tension_n": sum(band_violation(float(t), TENSION_MIN_N, TENSION_MAX_N)
                                   for t in state.tension_n),
        "violation_tilt_deg": sum(max(angle_deg(u[i], E3) - TILT_MAX_DEG, 0.0)
                                  for i in range(2)),
        "violation_thrust_n": sum(band_violation(float(np.linalg.norm(u[i])), THRUST_MIN_N,
                                                 THRUST_MAX_N) for i in range(2)),
        "violation_clearance_m": max(CLEARANCE_M - horizontal, 0.0),
        "violation_cable_angle_deg": sum(band_violation(angle_deg(state.cable_dir[i], E3),
                                                        CABLE_ANGLE_MIN_DEG,
                                                        CABLE_ANGLE_MAX_DEG)
                                         for i in range(2)),
    }


def cost(viol: dict[str, float], weights: Any) -> float:
    """``cost = sum_k weight_k violation_k`` (``CostWeights``)."""
    return (weights.tension_per_n * viol["violation_tension_n"]
            + weights.tilt_per_deg * viol["violation_tilt_deg"]
            + weights.thrust_per_n * viol["violation_thrust_n"]
            + weights.clearance_per_m * viol["violation_clearance_m"]
            + weights.cable_angle_per_deg * viol["violation_cable_angle_deg"])


# --------------------------------------------------------------------------- termination
def termination_code(state: Any, derivs: np.ndarray, contacts: int) -> int:
    """The termination code of a true state (the documented reasons in their precedence;
    the simulator-warning reason is not decided from the state)."""
    err = float(np.linalg.norm(state.payload_pos_w - derivs[0]))
    lowest = min(float(state.payload_pos_w[2]), float(state.uav_pos_w[:, 2].min()))
    distance = float(np.linalg.norm(state.uav_pos_w[0] - state.uav_pos_w[1]))
    tilt = max(angle_deg(state.uav_rot_w[i] @ E3, E3) for i in range(2))
    if lowest < FLOOR_HEIGHT_M:
        return CODES["ground_contact"]
    if distance < MIN_UAV_DISTANCE_M:
        return CODES["uav_collision"]
    if tilt > MAX_TILT_DEG:
        return CODES["excessive_tilt"]
    if err > MAX_POSITION_ERROR_M:
        return CODES["out_of_bounds"]
    if contacts > 0:
        return CODES["collision"]
    return CODES["none"]


# --------------------------------------------------------------------------- observation
def base_observation(measured: Any, derivs: np.ndarray, action: np.ndarray,
                     params: Any) -> dict[str, np.ndarray]:
    """The 47 entries of the hover task by name (``slung_env.envs.observation`` table and
    docs/tasks.md), from the measured state and the reference sample at the same time."""
    m = measured
    out = {
        "payload_pos_error": (m.payload_pos_w - derivs[0]) / POSITION_SCALE_M,
        "payload_vel_error": (m.payload_vel_w - derivs[1]) / VELOCITY_SCALE_M_S,
        "reference_acc": np.asarray(derivs[2]) / params.gravity_m_s2,
    }
    for i in range(2):
        out[f"cable_dir_{i}"] = m.cable_dir[i]
        out[f"cable_rate_{i}"] = m.cable_omega_w[i] / CABLE_RATE_SCALE_RAD_S
        out[f"uav_z_axis_{i}"] = m.uav_rot_w[i][:, 2]
        out[f"uav_x_axis_{i}"] = m.uav_rot_w[i][:, 0]
        out[f"uav_body_rate_{i}"] = m.uav_omega_b[i] / BODY_RATE_SCALE_RAD_S
        out[f"tension_{i}"] = np.array([m.tension_n[i] / hover_tension_n(params)])
        out[f"last_action_{i}"] = np.asarray(action, dtype=float)[3 * i:3 * i + 3]
    return out


def lookahead(reference: Any, t: float, measured: Any) -> dict[str, np.ndarray]:
    """The tracking entries: ``(P_ref(t + h) - P_L) / 1 m`` per horizon and
    ``dP_ref(t) / 2 m/s``."""
    out = {f"lookahead_{h:g}s": (reference.sample(t + h)[0] - measured.payload_pos_w)
           / POSITION_SCALE_M for h in LOOKAHEAD_S}
    out["reference_vel"] = reference.sample(t)[1] / VELOCITY_SCALE_M_S
    return out


def make_formation_relative(obs: dict[str, np.ndarray], measured: Any, reference: Any,
                            t: float, params: Any, rates: bool) -> dict[str, np.ndarray]:
    """``obs`` with the formation-relative entries (``formation_observation`` tables): cable
    directions, cable rates, thrust axes and tensions against the reference's formation;
    with ``rates`` the body rates against the formation's turn rate too."""
    out = dict(obs)
    derivs = reference.sample(t)
    q, dq, _ = formation_with_rates(derivs, params)
    u = feedforward_thrust_w(derivs, params)
    u_hover = hover_thrusts_w(params)
    q_hover = hover_cable_dirs(params)
    tension = formation_tension_n(derivs[2], params)
    dz = thrust_axis_rate(reference, t, params) if rates else None
    for i in range(2):
        z_ref = u[i] / np.linalg.norm(u[i])
        out[f"cable_dir_{i}"] = measured.cable_dir[i] - q[i] + q_hover[i]
        out[f"cable_rate_{i}"] = ((measured.cable_omega_w[i] - np.cross(q[i], dq[i]))
                                  / CABLE_RATE_SCALE_RAD_S)
        out[f"uav_z_axis_{i}"] = (measured.uav_rot_w[i][:, 2] - z_ref
                                  + u_hover[i] / np.linalg.norm(u_hover[i]))
        out[f"tension_{i}"] = np.array([measured.tension_n[i] / tension])
        if rates:
            x_axis = measured.uav_rot_w[i][:, 0]
            z_axis = measured.uav_rot_w[i][:, 2]
            body = np.stack([x_axis, np.cross(z_axis, x_axis), z_axis], axis=1)  # R_i
            turn = np.cross(z_ref, dz[i])
            out[f"uav_body_rate_{i}"] = ((measured.uav_omega_b[i] - body.T @ turn)
                                         / BODY_RATE_SCALE_RAD_S)
    return out


def error_integrals(errors: list[np.ndarray]) -> list[np.ndarray]:
    """``I_k = dt sum_{j<k} e_j / 1 m s`` for each k, from the measured payload position
    errors ``e_0, e_1, ...`` of an episode's observations (forward Euler from 0 at reset)."""
    total = np.zeros(3)
    out = []
    for e in errors:
        out.append(total / INTEGRAL_SCALE_M_S)
        total = total + CONTROL_DT_S * e
    return out


def raw_external_force_n(measured: Any, payload_acc_w: np.ndarray, params: Any) -> np.ndarray:
    """(3, 3) the unexplained force on the payload and on each UAV (N, world; rows):
    ``m_L (a_L + g e3) - sum_i T_i q_i`` and ``m_i R_i s_i - f_i R_i e3 + T_i q_i``."""
    m = measured
    g = params.gravity_m_s2
    pull = np.asarray(m.tension_n)[:, None] * np.asarray(m.cable_dir)
    out = np.empty((3, 3))
    out[0] = params.payload.mass_kg * (np.asarray(payload_acc_w) + g * E3) - pull.sum(axis=0)
    for i in range(2):
        rot = np.asarray(m.uav_rot_w[i])
        thrust = float(np.sum(m.rotor_thrust_n[i]))
        out[1 + i] = (params.uav_mass_kg[i] * rot @ m.uav_specific_force_b[i]
                      - thrust * rot @ E3 + pull[i])
    return out


def external_forces(measured_states: list[Any], params: Any) -> list[np.ndarray]:
    """(9,) the low-passed estimate at each of an episode's measured states:
    ``y_0 = raw_0``, ``y_k = y_k-1 + (1 - exp(-dt / tau)) (raw_k - y_k-1)``, with
    ``a_L`` the backward difference of the measured payload velocity (0 at reset)."""
    gain = 1.0 - math.exp(-CONTROL_DT_S / FORCE_FILTER_S)
    y = raw_external_force_n(measured_states[0], np.zeros(3), params)
    out = [y.ravel() / FORCE_SCALE_N]
    for prev, cur in zip(measured_states[:-1], measured_states[1:], strict=True):
        acc = (cur.payload_vel_w - prev.payload_vel_w) / CONTROL_DT_S
        y = y + gain * (raw_external_force_n(cur, acc, params) - y)
        out.append(y.ravel() / FORCE_SCALE_N)
    return out


def filtered_actions(actions: list[np.ndarray], tau_s: float) -> list[np.ndarray]:
    """The command filter's outputs ``c_k = c_k-1 + alpha (clip(a_k) - c_k-1)``,
    ``alpha = 1 - exp(-dt / tau)``, from ``c_0 = 0``: what the core acts on and observes."""
    alpha = 1.0 - math.exp(-CONTROL_DT_S / tau_s)
    c = np.zeros(6)
    out = []
    for a in actions:
        c = c + alpha * (np.clip(a, -1.0, 1.0) - c)
        out.append(c.copy())
    return out


# --------------------------------------------------------------------------- real rollouts
class Record(NamedTuple):
    """One observation of a rollout: what the env returned and the state behind it."""

    time_s: float
    obs: np.ndarray
    reward: float
    terminated: bool
    info: dict[str, Any]
    state: Any       # core.state (true), copied
    measured: Any    # core.measured, copied
    action: np.ndarray | None  # the raw action that led here (None at reset)
    contacts: int


class Rollout(NamedTuple):
    name: str
    env: Any           # the (wrapped) env, for its config and layout
    records: list[Record]
    penalty_per_n: float | None  # the shield's projection weight (None: unshielded)


def _copy_state(s: Any) -> Any:
    return type(s)(*(np.array(v, copy=True) if isinstance(v, np.ndarray) else v for v in s))


#: The rollouts the tests check: (env id, make kwargs, shield penalty or None, seed,
#: steps, action amplitude, steps each random action is held). Distinct weights so a
#: swapped weight or term shows.
CASES: dict[str, tuple[str, dict[str, Any], float | None, int, int, float, int]] = {
    "hover": ("SlungLoadHover-v0",
              {"thrust_scale_n": 20.0,
               "reward_weights": {"tracking_per_m": 1.7, "tracking_per_m_s": 0.3,
                                  "swing_per_rad": 0.9, "effort": 0.07, "smoothness": 0.13,
                                  "alive": 0.8},
               "cost_weights": {"tension_per_n": 0.9, "tilt_per_deg": 0.11,
                                "thrust_per_n": 0.23, "clearance_per_m": 7.0,
                                "cable_angle_per_deg": 0.31}},
              None, 4, 120, 1.3, 8),
    "hover_tilt_crash": ("SlungLoadHover-v0", {"thrust_scale_n": 20.0}, None, 3, 120, 1.3, 8),
    "hover_noise_randomized_shielded": (
        "SlungLoadHover-v0",
        {"scenario": "noise",
         "randomization": {"payload_mass_kg": (0.25, 0.5), "cable_length_m": (0.94, 1.06),
                           "wind_speed_m_s": (0.0, 2.0), "gust_std_m_s": (0.0, 1.0),
                           "initial_offset_m": (0.2, 0.2, 0.2)},
         "cost_weights": {"tension_per_n": 1.1, "tilt_per_deg": 0.17, "thrust_per_n": 0.05,
                          "clearance_per_m": 3.0, "cable_angle_per_deg": 0.21}},
        0.4, 5, 120, 1.3, 1),
    "tracking": ("SlungLoadTracking-v0",
                 {"tracking": {"weights": {"waypoints": 0.0, "lissajous": 1.0, "hover": 0.0}}},
                 None, 1, 300, 1.0, 1),
    "tracking_force_shielded": (
        "SlungLoadTracking-v0",
        {"observation": "formation", "external_force": True,
         "tracking": {"weights": {"waypoints": 0.0, "lissajous": 1.0, "hover": 0.0}}},
        0.2, 2, 300, 1.0, 1),
    "v1_alias": ("SlungLoad-v1", {}, None, 4, 150, 0.5, 1),
}


@cache
def rollout(name: str) -> Rollout:
    """Run case ``name`` of ``CASES`` with random actions (some outside [-1, 1]) and record
    every observation; stops at the episode's end (cached per test process)."""
    env_id, kwargs, penalty, seed, steps, amplitude, hold = CASES[name]
    env = gym.make(env_id, **kwargs)
    if penalty is not None:
        env = SafetyProjection(env, penalty_per_n=penalty)
    core = env.unwrapped.core
    rng = np.random.default_rng(seed)
    obs, info = env.reset(seed=seed)
    records = [Record(core.time_s, obs, 0.0, False, info, _copy_state(core.state),
                      _copy_state(core.measured), None, int(core.sim.data.ncon))]
    action = np.zeros(env.action_space.shape)
    for k in range(steps):
        if k % hold == 0:
            action = rng.uniform(-amplitude, amplitude, env.action_space.shape)
        obs, reward, terminated, truncated, info = env.step(action)
        records.append(Record(core.time_s, obs, reward, terminated, info,
                              _copy_state(core.state), _copy_state(core.measured), action,
                              int(core.sim.data.ncon)))
        if terminated or truncated:
            break
    return Rollout(name, env, records, penalty)


def core_actions(run: Rollout) -> list[np.ndarray]:
    """The (6,) action the core acted on at each record (0 at reset): the clipped action,
    or the command filter's output with ``command_rate="filtered"``."""
    raw = [r.action for r in run.records[1:]]
    config = run.env.unwrapped.config
    action = getattr(config, "action", None)
    if getattr(action, "command_rate", None) == "filtered":
        acted = filtered_actions(raw, action.command_filter_s)
    else:
        acted = [np.clip(a, -1.0, 1.0) for a in raw]
    return [np.zeros(6), *acted]


def nominal_command_w(run: Rollout, k: int, acted: np.ndarray) -> np.ndarray:
    """(2, 3) the command the action of record ``k`` maps to before any shield: the mode's
    origin at the step's start plus ``scale a`` (docs/tasks.md "Actions")."""
    core = run.env.unwrapped.core
    config = run.env.unwrapped.config
    mode, scale = config.action.action_mode, config.action.thrust_scale_n
    if mode == "thrust":
        origin = hover_thrusts_w(core.params)
    elif mode == "feedforward":
        origin = feedforward_thrust_w(core.reference.sample(run.records[k - 1].time_s),
                                      core.params)
    else:
        raise ValueError(f"no oracle for action_mode {mode!r}")
    return origin + scale * np.asarray(acted).reshape(2, 3)
