"""Named scenarios: a reference plus disturbances and model mismatch, from YAML.

A scenario file (``configs/scenarios/NAME.yaml``) looks like::

    description: staircase with gusts and a heavier payload than modelled
    reference: {name: staircase}          # + any reference overrides
    disturbances:                          # optional, see slung_env.sim.disturbances
      wind: {mean_m_s: [1.0, 0.0, 0.0], gust_std_m_s: 1.0, gust_time_constant_s: 0.5}
      noise: {position_m: 0.005}
      rotor_efficiency: [1.0, 1.0]
    mismatch: {payload_mass_kg: 0.45}      # true simulator values; the controller keeps its model
    initial_offset_m: [0.0, 0.0, 0.0]
    allow_infeasible: false                # true: skip the feasibility check (stress tests)

Unknown keys are errors (naming the key and the file). Every loaded scenario's reference is
checked against the configured limits along its whole path by the quasi-static formation
(``slung_env.scenarios.feasibility``, with the true, mismatched parameters): an infeasible
one is refused with an ``InfeasibleReferenceError`` naming the limit, its peak value and
the time, unless the file says ``allow_infeasible: true``.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import yaml

from slung_env import resources
from slung_env.config import check_keys, dataclass_from_mapping
from slung_env.model.params import SystemParams
from slung_env.scenarios.feasibility import (
    FeasibilityEnvelope,
    FeasibilityReport,
    check_reference,
    require_feasible,
)
from slung_env.scenarios.references import PayloadReference, make_reference
from slung_env.sim.disturbances import DisturbanceConfig, NoiseConfig, WindConfig, mismatched

__all__ = ["ScenarioSpec", "load_scenario", "scenario_names", "SCENARIO_DIR"]

SCENARIO_DIR = resources.config_dir("scenarios")


@dataclasses.dataclass(frozen=True)
class ScenarioSpec:
    """A fully specified evaluation scenario.

    Attributes:
        name: scenario name.
        description: one line for tables.
        reference_name: payload reference (``hover``, ``staircase``, ``figure8``).
        reference_options: overrides passed to ``make_reference``.
        disturbances: simulator-side disturbances.
        payload_mass_kg: true payload mass in the simulator (None: as modelled).
        cable_length_m: true cable lengths in the simulator (None: as modelled).
        initial_offset_m: (3,) initial payload offset from the reference (m).
        allow_infeasible: True lets a reference outside the feasibility envelope load
            (stress tests); loading checks it otherwise.
    """

    name: str
    description: str = ""
    reference_name: str = "hover"
    reference_options: Mapping[str, Any] = dataclasses.field(default_factory=dict)
    disturbances: DisturbanceConfig = DisturbanceConfig()
    payload_mass_kg: float | None = None
    cable_length_m: tuple[float, float] | None = None
    initial_offset_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    allow_infeasible: bool = False

    def make_reference(self) -> PayloadReference:
        return make_reference(self.reference_name, **dict(self.reference_options))

    def sim_params(self, model_params: SystemParams) -> SystemParams:
        """The simulator's (true) parameters given the controller's model."""
        return mismatched(model_params, self.payload_mass_kg, self.cable_length_m)

    def feasibility(self, model_params: SystemParams | None = None) -> FeasibilityReport:
        """The reference checked against the configured limits of the true system
        (``sim_params(model_params)``, ``SystemParams()`` if None)."""
        return check_reference(self.make_reference(),
                               self.sim_params(model_params or SystemParams()),
                               FeasibilityEnvelope.configured())


def _tuples(d: Mapping[str, Any]) -> dict[str, Any]:
    return {k: tuple(v) if isinstance(v, list) else v for k, v in d.items()}


def scenario_from_dict(name: str, data: Mapping[str, Any], where: str = "",
                       model_params: SystemParams | None = None) -> ScenarioSpec:
    """Parse and validate one scenario mapping.

    Args:
        name: scenario name.
        data: the parsed YAML.
        where: where it came from, for error messages (default ``name``).
        model_params: the controller's model; the feasibility check uses it with the
            scenario's mismatch applied (``SystemParams()`` if None).

    Raises:
        ValueError: an unknown key or a bad value (naming it).
        InfeasibleReferenceError: (a ``ValueError``) the reference breaks a configured limit
            and ``allow_infeasible`` is not true.
    """
    where = where or name
    check_keys(data, {"description", "reference", "disturbances", "mismatch", "initial_offset_m",
                      "allow_infeasible"}, where)
    allow = data.get("allow_infeasible", False)
    if not isinstance(allow, bool):
        raise ValueError(f"{where}: allow_infeasible must be true or false; got {allow!r}")
    ref = dict(data.get("reference", {"name": "hover"}))
    if "name" not in ref:
        raise ValueError(f"{where}: reference.name is required")
    ref_name = ref.pop("name")
    dist = data.get("disturbances", {}) or {}
    check_keys(dist, {"wind", "noise", "rotor_efficiency"}, f"{where}: disturbances")
    disturbances = DisturbanceConfig(
        wind=dataclass_from_mapping(WindConfig, dist.get("wind", {}) or {}, f"{where}: wind"),
        noise=dataclass_from_mapping(NoiseConfig, dist.get("noise", {}) or {}, f"{where}: noise"),
        rotor_efficiency=tuple(dist.get("rotor_efficiency", (1.0, 1.0))),
    )
    mis = data.get("mismatch", {}) or {}
    check_keys(mis, {"payload_mass_kg", "cable_length_m"}, f"{where}: mismatch")
    spec = ScenarioSpec(
        name=name,
        description=str(data.get("description", "")),
        reference_name=ref_name,
        reference_options=_tuples(ref),
        disturbances=disturbances,
        payload_mass_kg=mis.get("payload_mass_kg"),
        cable_length_m=tuple(mis["cable_length_m"]) if "cable_length_m" in mis else None,
        initial_offset_m=tuple(data.get("initial_offset_m", (0.0, 0.0, 0.0))),
        allow_infeasible=allow,
    )
    reference = spec.make_reference()  # validate the reference options now, not mid-run
    if not allow:
        require_feasible(reference, spec.sim_params(model_params or SystemParams()),
                         FeasibilityEnvelope.configured(), where=where)
    return spec


def scenario_names(directory: Path = SCENARIO_DIR) -> tuple[str, ...]:
    """Names of the scenario files in ``directory``."""
    return tuple(sorted(p.stem for p in Path(directory).glob("*.yaml")))


def load_scenario(name_or_path: str | Path, directory: Path = SCENARIO_DIR,
                  model_params: SystemParams | None = None) -> ScenarioSpec:
    """Load ``configs/scenarios/NAME.yaml`` (or a YAML file path); see ``scenario_from_dict``
    for the checks and ``model_params``."""
    path = Path(name_or_path)
    if path.suffix not in (".yaml", ".yml"):
        path = Path(directory) / f"{name_or_path}.yaml"
    if not path.is_file():
        raise ValueError(f"unknown scenario {str(name_or_path)!r}; available: "
                         f"{', '.join(scenario_names(directory))}")
    with open(path) as f:
        data = yaml.safe_load(f) or {}
    return scenario_from_dict(path.stem, data, where=str(path), model_params=model_params)
