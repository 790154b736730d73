"""Evaluate a controller on a named scenario: the function behind scripts/evaluate.py."""

from __future__ import annotations

from typing import Any

from slung_env.control.base import Controller
from slung_env.control.registry import make_controller
from slung_env.metrics import summarize
from slung_env.model.params import SystemParams
from slung_env.runner import RunLog, run_closed_loop
from slung_env.scenarios.scenario import ScenarioSpec, load_scenario
from slung_env.sim.simulator import Simulator

__all__ = ["evaluate"]


def evaluate(controller: str | Controller, scenario: str | ScenarioSpec, seed: int = 0,
             params: SystemParams | None = None,
             controller_config: dict[str, Any] | None = None, *,
             duration_s: float | None = None,
             label: str | None = None) -> tuple[dict[str, Any], RunLog]:
    """Run ``controller`` on ``scenario`` and summarise it (design §10 metrics).

    The one closed-loop evaluation: scripts/evaluate.py, the comparison table
    (``agents.comparison``) and the trainers' evaluation callback all call it, so their
    numbers agree for the same controller, scenario and seed.

    Args:
        controller: a name from ``slung_env.control.registry.CONTROLLER_NAMES``, or a
            ``Controller`` instance (e.g. a saved policy from ``agents.policies``; it is
            reset at the start of the run).
        scenario: a scenario name (``configs/scenarios``) or a ``ScenarioSpec``.
        seed: seeds disturbances and noise.
        params: the controller's model parameters (default ``SystemParams()``); the
            simulator uses them with the scenario's mismatch applied.
        controller_config: overrides the registered controller's YAML (names only).
        duration_s: run length (s); None runs the scenario's whole reference.
        label: the name recorded as ``summary["controller"]`` and ``log.controller`` (the
            plots' legend). Default: ``summary["controller"]`` is the registered name or the
            controller's ``name`` attribute, ``log.controller`` the controller's ``name``.

    Returns:
        (summary dict in the design §12 layout, the run's log).

    Raises:
        ValueError: unknown controller or scenario name, or ``controller_config`` given
            with a ``Controller`` instance.
    """
    model_params = params or SystemParams()
    spec = scenario if isinstance(scenario, ScenarioSpec) else load_scenario(scenario)
    if isinstance(controller, str):
        ctrl = make_controller(controller, model_params, controller_config)
        name = controller
    else:
        if controller_config is not None:
            raise ValueError("controller_config applies to a controller given by name; got a "
                             f"{type(controller).__name__} instance")
        ctrl = controller
        name = getattr(controller, "name", type(controller).__name__)
    sim = Simulator(spec.sim_params(model_params), spec.disturbances)
    log = run_closed_loop(ctrl, spec.make_reference(), sim, model_params, scenario=spec.name,
                          seed=seed, duration_s=duration_s,
                          initial_offset_m=spec.initial_offset_m)
    if label is not None:
        log.controller = label
    summary = summarize(log, model_params)
    summary["controller"] = name if label is None else label
    summary["seed"] = seed
    return summary, log
