"""Domain randomisation (design §13): per-episode disturbances and model mismatch from a config.

``DomainRandomization`` holds the ranges (``configs/tasks/randomization.yaml``); its
``sample(rng, model_params)`` returns a ``DomainSample`` made of what the simulator already
understands: a ``DisturbanceConfig`` (wind with ``WindConfig``, noise with ``NoiseConfig``,
rotor efficiency), the true payload mass and cable lengths (``mismatched``), and an initial
payload offset, i.e. exactly the fields of a ``ScenarioSpec`` (``DomainSample.apply_to``).

Draws, all uniform and independent, from the env's ``np_random``:

=================  ===========================================================================
payload mass       ``payload_mass_kg`` range (kg)
cable lengths      each cable: the model's length times a factor in ``cable_length_scale``
mean wind          horizontal, speed in ``wind_speed_m_s``, heading uniform in [0, 2 pi)
gusts              std in ``gust_std_m_s``, time constant in ``gust_time_constant_s``
sensor noise       ``noise_unit`` (the ``noise`` scenario) times a factor in ``noise_scale``
rotor efficiency   one UAV (each with probability 1/2) at a factor in ``rotor_efficiency``,
                   the other at 1
initial offset     each axis uniform in [-h, h], h = ``initial_offset_m``
=================  ===========================================================================

With probability ``nominal_fraction`` an episode keeps every nominal value instead (only the
initial offset is drawn): a policy that must leave a nominal plant alone (a residual on
AT-DEA) then sees it often, not only as the corner of a wide box.

A range set to ``None`` keeps the nominal value (the model's, no wind, no noise, healthy
rotors). ``violations(spec)`` lists what of a scenario lies outside the ranges: every shipped
disturbed scenario lies inside them (tested).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from slung_env.config import check_keys, dataclass_from_mapping, read_yaml_file
from slung_env.model.params import SystemParams
from slung_env.resources import config_file
from slung_env.scenarios.scenario import ScenarioSpec
from slung_env.sim.disturbances import DisturbanceConfig, NoiseConfig, WindConfig, mismatched

__all__ = ["NOISE_SCENARIO_UNIT", "DomainRandomization", "DomainSample",
           "RANDOMIZATION_CONFIG_FILE", "load_randomization_config"]

#: The shipped configuration.
RANDOMIZATION_CONFIG_FILE = config_file("tasks/randomization.yaml")

#: Noise standard deviations of ``configs/scenarios/noise.yaml`` (a test keeps them equal).
NOISE_SCENARIO_UNIT = NoiseConfig(position_m=0.003, velocity_m_s=0.01, cable_dir=0.002,
                                  cable_rate_rad_s=0.01, body_rate_rad_s=0.01, tension_n=0.05,
                                  accelerometer_m_s2=0.1)

_RANGES = {  # field: (lowest allowed low, highest allowed high, unit)
    "payload_mass_kg": (1e-3, 100.0, "kg"),
    "cable_length_scale": (1e-2, 10.0, ""),
    "wind_speed_m_s": (0.0, 100.0, "m/s"),
    "gust_std_m_s": (0.0, 100.0, "m/s"),
    "gust_time_constant_s": (1e-3, 1e3, "s"),
    "noise_scale": (0.0, 100.0, ""),
    "rotor_efficiency": (1e-3, 1.0, ""),
}


def _num(x: Any) -> bool:
    return (isinstance(x, (int, float, np.integer, np.floating)) and not isinstance(x, bool)
            and math.isfinite(float(x)))


@dataclasses.dataclass(frozen=True)
class DomainSample:
    """One episode's disturbances and true parameters.

    Attributes:
        disturbances: wind, noise and rotor efficiency for the simulator.
        payload_mass_kg: true payload mass (kg).
        cable_length_m: true cable lengths (m).
        initial_offset_m: (3,) initial payload offset from the reference start (m).
    """

    disturbances: DisturbanceConfig
    payload_mass_kg: float
    cable_length_m: tuple[float, float]
    initial_offset_m: tuple[float, float, float]

    def sim_params(self, model_params: SystemParams) -> SystemParams:
        """The simulator's (true) parameters given the controller's model."""
        return mismatched(model_params, self.payload_mass_kg, self.cable_length_m)

    def apply_to(self, spec: ScenarioSpec) -> ScenarioSpec:
        """``spec`` (its reference) under this sample's disturbances, mismatch and offset."""
        return dataclasses.replace(spec, disturbances=self.disturbances,
                                   payload_mass_kg=self.payload_mass_kg,
                                   cable_length_m=self.cable_length_m,
                                   initial_offset_m=self.initial_offset_m)


@dataclasses.dataclass(frozen=True)
class DomainRandomization:
    """Ranges of the per-episode randomisation (``[low, high]``, or None for nominal).

    Attributes:
        payload_mass_kg: true payload mass (kg).
        cable_length_scale: factor on each model cable length, drawn per cable.
        wind_speed_m_s: horizontal mean wind speed (m/s), uniform heading.
        gust_std_m_s: standard deviation of each gust component (m/s).
        gust_time_constant_s: gust correlation time (s).
        noise_scale: factor on ``noise_unit``.
        noise_unit: the measurement noise at factor 1.
        rotor_efficiency: thrust factor of one random UAV's rotors, in (0, 1].
        initial_offset_m: (3,) half-widths of the uniform initial payload offset (m), >= 0.
        nominal_fraction: probability in [0, 1] of a nominal episode (every range ignored but
            the initial offset's); 0 draws exactly as before the field existed.
    """

    payload_mass_kg: tuple[float, float] | None = (0.25, 0.50)
    cable_length_scale: tuple[float, float] | None = (0.94, 1.06)
    wind_speed_m_s: tuple[float, float] | None = (0.0, 2.0)
    gust_std_m_s: tuple[float, float] | None = (0.0, 1.5)
    gust_time_constant_s: tuple[float, float] | None = (0.3, 1.0)
    noise_scale: tuple[float, float] | None = (0.0, 1.5)
    noise_unit: NoiseConfig = NOISE_SCENARIO_UNIT
    rotor_efficiency: tuple[float, float] | None = (0.75, 1.0)
    initial_offset_m: tuple[float, float, float] = (0.3, 0.3, 0.3)
    nominal_fraction: float = 0.0

    def __post_init__(self) -> None:
        o = "DomainRandomization"
        for name, (lower, upper, unit) in _RANGES.items():
            v = getattr(self, name)
            if v is None:
                continue
            ok = (isinstance(v, (tuple, list)) and len(v) == 2 and all(_num(x) for x in v)
                  and lower <= v[0] <= v[1] <= upper)
            if not ok:
                raise ValueError(f"{o}.{name} must be None or [low, high] with {lower:g} <= low "
                                 f"<= high <= {upper:g} {unit}".rstrip() + f"; got {v!r}")
            object.__setattr__(self, name, (float(v[0]), float(v[1])))
        if not isinstance(self.noise_unit, NoiseConfig):
            raise ValueError(f"{o}.noise_unit must be a NoiseConfig; got {self.noise_unit!r}")
        off = self.initial_offset_m
        if not (isinstance(off, (tuple, list)) and len(off) == 3
                and all(_num(x) and 0.0 <= x <= 10.0 for x in off)):
            raise ValueError(f"{o}.initial_offset_m must be three half-widths in [0, 10] m; "
                             f"got {off!r}")
        object.__setattr__(self, "initial_offset_m", tuple(float(x) for x in off))
        p = self.nominal_fraction
        if not (_num(p) and 0.0 <= p <= 1.0):
            raise ValueError(f"{o}.nominal_fraction must be a number in [0, 1]; got {p!r}")
        object.__setattr__(self, "nominal_fraction", float(p))

    @classmethod
    def from_mapping(cls, data: Mapping[str, Any], where: str = "randomization config"
                     ) -> DomainRandomization:
        """Parse a mapping (parsed YAML); ``notes`` (a string) is allowed and ignored."""
        check_keys(data, {f.name for f in dataclasses.fields(cls)} | {"notes"}, where)
        kwargs = {k: tuple(v) if isinstance(v, list) else v for k, v in data.items()
                  if k != "notes"}
        if "noise_unit" in kwargs:
            kwargs["noise_unit"] = dataclass_from_mapping(NoiseConfig, kwargs["noise_unit"],
                                                          f"{where}: noise_unit")
        return cls(**kwargs)

    # ------------------------------------------------------------------ sampling
    def sample(self, rng: np.random.Generator, model_params: SystemParams | None = None
               ) -> DomainSample:
        """One episode's draw from ``rng`` (the env's ``np_random``).

        Args:
            rng: random generator.
            model_params: the controller's model (nominal mass and lengths);
                ``SystemParams()`` if None.
        """
        params = model_params or SystemParams()
        half = np.asarray(self.initial_offset_m)
        # only drawn when on, so that configs without the field keep their episode streams
        if self.nominal_fraction > 0.0 and rng.random() < self.nominal_fraction:
            offset = tuple(float(x) for x in rng.uniform(-half, half))
            return DomainSample(disturbances=DisturbanceConfig(),
                                payload_mass_kg=params.payload.mass_kg,
                                cable_length_m=tuple(float(x) for x in params.cable_length_m),
                                initial_offset_m=offset)

        def draw(rng_range: tuple[float, float] | None, nominal: float) -> float:
            return nominal if rng_range is None else float(rng.uniform(*rng_range))

        mass = draw(self.payload_mass_kg, params.payload.mass_kg)
        lengths = tuple(draw(self.cable_length_scale, 1.0) * float(length)
                        for length in params.cable_length_m)
        speed = draw(self.wind_speed_m_s, 0.0)
        heading = float(rng.uniform(0.0, 2.0 * math.pi))
        wind = WindConfig(mean_m_s=(speed * math.cos(heading), speed * math.sin(heading), 0.0),
                          gust_std_m_s=draw(self.gust_std_m_s, 0.0),
                          gust_time_constant_s=draw(self.gust_time_constant_s,
                                                    WindConfig().gust_time_constant_s))
        scale = draw(self.noise_scale, 0.0)
        noise = NoiseConfig(**{f.name: scale * getattr(self.noise_unit, f.name)
                               for f in dataclasses.fields(NoiseConfig)})
        efficiency = [1.0, 1.0]
        weak = int(rng.integers(2))
        efficiency[weak] = draw(self.rotor_efficiency, 1.0)
        offset = tuple(float(x) for x in rng.uniform(-half, half))
        return DomainSample(
            disturbances=DisturbanceConfig(wind=wind, noise=noise,
                                           rotor_efficiency=tuple(efficiency)),
            payload_mass_kg=mass, cable_length_m=lengths, initial_offset_m=offset)

    # ------------------------------------------------------------------ coverage
    def violations(self, spec: ScenarioSpec | DomainSample,
                   model_params: SystemParams | None = None) -> list[str]:
        """What of a scenario (or sample) lies outside these ranges; empty if nothing.

        Values the randomisation leaves nominal (a None range) must be nominal.
        """
        params = model_params or SystemParams()
        out: list[str] = []

        def inside(name: str, value: float, rng_range: tuple[float, float] | None,
                   nominal: float) -> None:
            lo, hi = (nominal, nominal) if rng_range is None else rng_range
            if not lo - 1e-9 <= value <= hi + 1e-9:
                out.append(f"{name} = {value:.6g} outside [{lo:g}, {hi:g}]")

        mass = spec.payload_mass_kg if spec.payload_mass_kg is not None \
            else params.payload.mass_kg
        inside("payload_mass_kg", mass, self.payload_mass_kg, params.payload.mass_kg)
        lengths = spec.cable_length_m if spec.cable_length_m is not None \
            else tuple(params.cable_length_m)
        for i, (length, model) in enumerate(zip(lengths, params.cable_length_m, strict=True)):
            inside(f"cable_length_scale (cable {i + 1})", length / model,
                   self.cable_length_scale, 1.0)
        dist = spec.disturbances
        wind = dist.wind
        if wind.mean_m_s[2] != 0.0:
            out.append(f"wind mean_m_s z = {wind.mean_m_s[2]:g}: the mean wind is horizontal")
        inside("wind_speed_m_s", math.hypot(wind.mean_m_s[0], wind.mean_m_s[1]),
               self.wind_speed_m_s, 0.0)
        inside("gust_std_m_s", wind.gust_std_m_s, self.gust_std_m_s, 0.0)
        if wind.gust_std_m_s > 0.0:  # the time constant means nothing without gusts
            inside("gust_time_constant_s", wind.gust_time_constant_s, self.gust_time_constant_s,
                   WindConfig().gust_time_constant_s)
        if tuple(wind.drag_n_s_m) != WindConfig().drag_n_s_m:
            out.append(f"wind drag_n_s_m = {wind.drag_n_s_m} is not the default "
                       f"{WindConfig().drag_n_s_m}")
        out.extend(self._noise_violations(dist.noise))
        eff = dist.rotor_efficiency
        if min(eff) < 1.0 and max(eff) < 1.0:
            out.append(f"rotor_efficiency = {eff}: only one UAV loses efficiency")
        inside("rotor_efficiency", min(eff), self.rotor_efficiency, 1.0)
        for j, (x, h) in enumerate(zip(spec.initial_offset_m, self.initial_offset_m,
                                       strict=True)):
            if abs(x) > h + 1e-9:
                out.append(f"initial_offset_m[{j}] = {x:g} outside [-{h:g}, {h:g}]")
        return out

    def _noise_violations(self, noise: NoiseConfig) -> list[str]:
        """Noise must be ``s * noise_unit`` with s inside ``noise_scale``."""
        names = [f.name for f in dataclasses.fields(NoiseConfig)]
        unit = np.array([getattr(self.noise_unit, n) for n in names])
        value = np.array([getattr(noise, n) for n in names])
        if np.any((unit == 0.0) & (value != 0.0)):
            return [f"noise {noise} is not a multiple of noise_unit {self.noise_unit}"]
        ratios = value[unit > 0.0] / unit[unit > 0.0]
        scale = float(ratios.mean()) if ratios.size else 0.0
        if ratios.size and np.ptp(ratios) > 1e-9 * max(1.0, scale):
            return [f"noise {noise} is not a multiple of noise_unit {self.noise_unit}"]
        lo, hi = self.noise_scale or (0.0, 0.0)
        if not lo - 1e-9 <= scale <= hi + 1e-9:
            return [f"noise_scale = {scale:.6g} outside [{lo:g}, {hi:g}]"]
        return []


def load_randomization_config(path: str | Path = RANDOMIZATION_CONFIG_FILE
                              ) -> DomainRandomization:
    """Load a randomisation YAML (default: the shipped ``configs/tasks/randomization.yaml``)."""
    data = read_yaml_file(path, "randomization config")
    return DomainRandomization.from_mapping(data, where=str(path))
