"""Domain randomisation of the slung-load envs (design §13): what ``reset`` draws, and the
in-place edit of the compiled MuJoCo model that applies a drawn payload mass / cable length.

All draws come from the env's ``np_random`` in a fixed order (payload mass, cable lengths,
wind speed and heading, gust level, initial offset), so a seed fixes the episode.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any, NamedTuple

import mujoco
import numpy as np

from slung_env.envs.config import Randomization, check
from slung_env.model.mjcf import (
    HOVER_PAYLOAD_POS_M,
    TAUT_STRETCH_M,
    hover_rotor_thrusts,
    hover_uav_quat,  # the keyframe's UAV attitude
)
from slung_env.model.params import SystemParams
from slung_env.sim.disturbances import DisturbanceConfig, mismatched
from slung_env.sim.simulator import Simulator

__all__ = ["EpisodeDraw", "draw_episode", "PhysicalRandomizer"]


class EpisodeDraw(NamedTuple):
    """One episode's randomisation.

    Attributes:
        params: the simulator's parameters (drawn payload mass / cable lengths), or None if
            they are not randomised.
        disturbances: the scenario's disturbances with the drawn wind, or None if unchanged.
        initial_offset_m: (3,) payload offset from the reference start (m).
    """

    params: SystemParams | None
    disturbances: DisturbanceConfig | None
    initial_offset_m: np.ndarray


def draw_episode(rnd: Randomization, base: SystemParams, disturbances: DisturbanceConfig,
                 scenario_offset_m: Any, rng: np.random.Generator,
                 initial_offset_m: Any = None) -> EpisodeDraw:
    """Draw one episode's domain from ``rng``.

    Args:
        rnd: the randomisation ranges.
        base: the scenario's simulator parameters (mass and lengths when not drawn).
        disturbances: the scenario's disturbances (wind when not drawn).
        scenario_offset_m: (3,) the scenario's initial payload offset (m).
        rng: the env's ``np_random``.
        initial_offset_m: optional (3,) offset replacing the scenario's and its randomisation.

    Raises:
        ValueError: ``initial_offset_m`` is not three finite numbers.
    """
    mass = base.payload.mass_kg
    lengths = tuple(float(x) for x in base.cable_length_m)
    if rnd.payload_mass_kg is not None:
        mass = float(rng.uniform(*rnd.payload_mass_kg))
    if rnd.cable_length_m is not None:
        lengths = tuple(float(x) for x in rng.uniform(*rnd.cable_length_m, size=2))
    params = mismatched(base, mass, lengths) if rnd.physical else None
    new_disturbances = None
    wind = disturbances.wind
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
        new_disturbances = dataclasses.replace(disturbances, wind=wind)
    if initial_offset_m is None:
        offset = np.asarray(scenario_offset_m, dtype=float)
        half = np.asarray(rnd.initial_offset_m)
        if half.any():
            offset = offset + rng.uniform(-half, half)
    else:
        offset = np.asarray(initial_offset_m, dtype=float)
        check(offset.shape == (3,) and bool(np.isfinite(offset).all()),
              "initial_offset_m", "three finite numbers (m)", initial_offset_m)
    return EpisodeDraw(params, new_disturbances, offset)


class PhysicalRandomizer:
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
