"""Closed-loop runner: simulator + controller + reference at the control rate.

One loop for every controller and scenario, logging what ``slung_env.metrics`` and
``slung_env.viz`` need into a ``RunLog`` of preallocated arrays.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from slung_env.control.base import Controller
from slung_env.model.params import SystemParams
from slung_env.scenarios import PayloadReference, formation_reference
from slung_env.sim.simulator import Simulator
from slung_env.sim.state import SystemState

__all__ = ["RunLog", "run_closed_loop"]


@dataclasses.dataclass
class RunLog:
    """Per-cycle record of one closed-loop run (N cycles, index k at time k dt).

    Positions in m, forces in N, times in s. QP fields are NaN / -1 when the
    controller has no projection layer.
    """

    controller: str
    scenario: str
    params: SystemParams
    dt_s: float
    metrics_start_s: float
    time_s: np.ndarray            # (N,)
    payload_pos: np.ndarray       # (N, 3)
    payload_ref: np.ndarray       # (N, 3)
    cable_dir: np.ndarray         # (N, 2, 3)
    cable_ref: np.ndarray         # (N, 2, 3) quasi-static formation reference
    uav_pos: np.ndarray           # (N, 2, 3)
    tension_n: np.ndarray         # (N, 2) measured (true, noise-free)
    slack: np.ndarray             # (N, 2) bool
    thrust_cmd: np.ndarray        # (N, 2, 3) command sent to the inner loop
    thrust_nominal: np.ndarray    # (N, 2, 3) before the safety projection
    controller_time_s: np.ndarray  # (N,) wall time of compute()
    ok: np.ndarray                # (N,) bool, controller's own health flag
    qp_time_s: np.ndarray         # (N,)
    qp_iterations: np.ndarray     # (N,) int
    qp_active: np.ndarray         # (N,) bool, any constraint active / command corrected
    qp_slack_n: np.ndarray        # (N,) max slack used
    qp_fallback: np.ndarray       # (N,) bool
    qp_correction_n: np.ndarray   # (N,) |u* - u_nom|
    qpos: np.ndarray              # (N, nq) MuJoCo generalised positions (replay, video)
    sim_params: SystemParams | None = None  # what the simulator ran (differs under mismatch)
    cycles: int = 0               # cycles actually run (< N if terminated early)
    terminated: str | None = None  # reason of an early stop

    def trimmed(self) -> RunLog:
        """The log cut to the cycles that ran."""
        n = self.cycles
        out = dataclasses.replace(self)
        for f in dataclasses.fields(self):
            v = getattr(self, f.name)
            if isinstance(v, np.ndarray):
                setattr(out, f.name, v[:n])
        return out


def _empty_log(controller: str, scenario: str, params: SystemParams, n: int,
               metrics_start_s: float, nq: int = 0) -> RunLog:
    nan = np.nan
    return RunLog(
        controller=controller, scenario=scenario, params=params,
        dt_s=params.rates.control_dt_s, metrics_start_s=metrics_start_s,
        time_s=np.zeros(n), payload_pos=np.zeros((n, 3)), payload_ref=np.zeros((n, 3)),
        cable_dir=np.zeros((n, 2, 3)), cable_ref=np.zeros((n, 2, 3)),
        uav_pos=np.zeros((n, 2, 3)), tension_n=np.zeros((n, 2)),
        slack=np.zeros((n, 2), bool), thrust_cmd=np.zeros((n, 2, 3)),
        thrust_nominal=np.zeros((n, 2, 3)), controller_time_s=np.zeros(n),
        ok=np.ones(n, bool), qp_time_s=np.full(n, nan), qp_iterations=np.full(n, -1),
        qp_active=np.zeros(n, bool), qp_slack_n=np.full(n, nan),
        qp_fallback=np.zeros(n, bool), qp_correction_n=np.full(n, nan),
        qpos=np.zeros((n, nq)),
    )


def _projection_info(diagnostics: Any) -> Any:
    """The ProjectionInfo inside a controller's diagnostics, if any (duck-typed)."""
    if diagnostics is None:
        return None
    if hasattr(diagnostics, "solve_time_s") and hasattr(diagnostics, "iterations"):
        return diagnostics
    return getattr(diagnostics, "projection", None)


def run_closed_loop(controller: Controller, reference: PayloadReference, sim: Simulator,
                    model_params: SystemParams | None = None, *, scenario: str = "",
                    seed: int | np.random.Generator = 0, duration_s: float | None = None,
                    initial_offset_m: np.ndarray | None = None,
                    stop: Callable[[float, SystemState, Simulator], str | None] | None = None
                    ) -> RunLog:
    """Run ``controller`` on ``sim`` tracking ``reference``.

    Args:
        controller: any ``Controller``.
        reference: payload reference; its ``duration_s`` sets the run length unless
            ``duration_s`` is given.
        sim: simulator (built from the *true* parameters).
        model_params: the controller's model parameters, used for the formation reference
            in the log (default: ``sim.params``).
        scenario: name recorded in the log.
        seed: seeds the simulator's disturbances and noise (a Generator is used as it is:
            an env's ``np_random`` after its episode draws, ``slung_env.distribution``).
        initial_offset_m: (3,) start the formation this far from the reference (m).
        stop: called after every step with the time (s) and the true state reached; a
            returned reason ends the run (an env's termination, ``slung_env.distribution``).

    Returns:
        The trimmed ``RunLog``; ``terminated`` names a simulator warning or the reason
        ``stop`` returned, if either occurred.
    """
    params = model_params or sim.params
    dt = params.rates.control_dt_s
    total = reference.duration_s if duration_s is None else duration_s
    n = int(round(total / dt))
    log = _empty_log(getattr(controller, "name", type(controller).__name__), scenario,
                     params, n, reference.metrics_start_s, sim.model.nq)
    log.sim_params = sim.params
    start = reference.sample(0.0)[0]
    if initial_offset_m is not None:
        start = start + np.asarray(initial_offset_m, dtype=float)
    state = sim.reset(rng=np.random.default_rng(seed), payload_pos_w=start)
    controller.reset(sim.measured_state(state))
    for k in range(n):
        t = k * dt
        measured = sim.measured_state(state)
        t0 = time.perf_counter()
        out = controller.compute(t, measured, reference)
        log.controller_time_s[k] = time.perf_counter() - t0
        derivs = reference.sample(t)
        log.time_s[k] = t
        log.payload_pos[k] = state.payload_pos_w
        log.payload_ref[k] = derivs[0]
        log.cable_dir[k] = state.cable_dir
        log.cable_ref[k] = formation_reference(derivs, params)[0]
        log.uav_pos[k] = state.uav_pos_w
        log.tension_n[k] = state.tension_n
        log.slack[k] = state.slack
        log.qpos[k] = sim.data.qpos
        log.thrust_cmd[k] = out.thrust_w
        log.thrust_nominal[k] = out.nominal_thrust_w
        log.ok[k] = out.ok
        info = _projection_info(out.diagnostics)
        if info is not None:
            log.qp_time_s[k] = info.solve_time_s
            log.qp_iterations[k] = info.iterations
            log.qp_correction_n[k] = info.correction_norm
            log.qp_active[k] = info.correction_norm > 1e-6 or bool(np.any(info.active))
            slack = np.asarray(info.slack_n)
            log.qp_slack_n[k] = float(slack.max()) if slack.size else 0.0
            log.qp_fallback[k] = info.fallback is not None
        log.cycles = k + 1
        state = sim.step(out.thrust_w, getattr(out, "thrust_rate_w", None),
                         getattr(out, "thrust_gain", None))
        if sim.warning is not None:
            log.terminated = sim.warning
            break
        if stop is not None:
            reason = stop(t + dt, state, sim)
            if reason is not None:
                log.terminated = reason
                break
    return log.trimmed()
