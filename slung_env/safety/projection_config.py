"""Settings and per-cycle report of the QP safety projection (``slung_env.safety``).

``ProjectionConfig`` takes every default from one file, ``configs/controllers/safety.yaml``
(loaded by ``load_safety_config``): the fusion controllers and ``SafetyProjection`` build
their projector from it, so the paper's controller and a shielded env enforce the same
constraint set. The physical limits themselves come from ``SystemParams.limits``.
"""

from __future__ import annotations

import dataclasses
import enum
import functools
import math
from collections.abc import Mapping
from typing import Any, NamedTuple

import numpy as np
import yaml

from slung_env.config import check_keys, dataclass_from_mapping
from slung_env.resources import config_dir

__all__ = ["ProjectionConfig", "ProjectionInfo", "ProjectionStatus", "SAFETY_CONFIG_FILE",
           "load_safety_config"]

BACKENDS = ("piqp", "daqp")
REFINEMENTS = ("daqp", "none")
SAFETY_CONFIG_FILE = "safety.yaml"  # under configs/controllers


def load_safety_config(path: Any = None) -> dict[str, Any]:
    """The safety configuration file as a mapping of ``ProjectionConfig`` fields.

    Args:
        path: a YAML file; None reads ``safety.yaml`` beside the controller configs
            (``slung_env.resources.config_dir("controllers")``). Its ``notes`` entry is dropped.

    Raises:
        ValueError: the file is not a mapping, has unknown keys or misses a field.
    """
    if path is None:
        path = config_dir("controllers") / SAFETY_CONFIG_FILE
    data = yaml.safe_load(path.read_text() if hasattr(path, "read_text")
                          else open(path).read()) or {}
    where = f"safety config {path}"
    names = [f.name for f in dataclasses.fields(ProjectionConfig)]
    check_keys(data, [*names, "notes"], where)
    data = {k: v for k, v in data.items() if k != "notes"}
    missing = [n for n in names if n not in data]
    if missing:
        raise ValueError(f"{where}: missing key(s) {missing} (the file holds every default)")
    return data


@functools.lru_cache(maxsize=1)
def _file_defaults() -> dict[str, Any]:
    data = load_safety_config()
    return {k: tuple(v) if isinstance(v, list) else v for k, v in data.items()}


def _from_file(name: str) -> Any:
    """A dataclass field whose default is the safety config file's value of ``name``."""
    return dataclasses.field(default_factory=lambda: _file_defaults()[name])


class ProjectionStatus(enum.StrEnum):
    """Which stage of the fallback chain produced the command."""

    SOLVED = "solved"
    RELAXED = "relaxed"
    CLIPPED = "clipped"
    INVALID_INPUT = "invalid_input"


def _check(cond: bool, field: str, allowed: str, value: Any) -> None:
    if not cond:
        raise ValueError(f"ProjectionConfig.{field} must be {allowed}; got {value!r}")


def _pos(x: Any) -> bool:
    return (isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)
            and x > 0)


@dataclasses.dataclass(frozen=True)
class ProjectionConfig:
    """Settings of the safety projection (validated; ``from_dict`` rejects unknown keys).

    Every field defaults to its value in ``configs/controllers/safety.yaml``
    (``load_safety_config``), the one safety configuration shared by the fusion controllers
    and the safety wrapper; pass fields to override them.

    Attributes:
        backend: ``"piqp"`` (interior point) or ``"daqp"`` (dual active set,
            warm-started from the previous cycle's working set).
        facets: tilt-cone facet count N of the thrust polyhedron (>= 3).
        cap_rings: vertex rings of the polyhedral thrust cap (>= 1).
        cap_facets: facets K per cap ring (>= 3; None: = facets). The cap (|u_i| <= f_max)
            binds only near full thrust, so it may get fewer facets than the tilt cone.
        rho: slack weight; under ``H = I`` one N of slack costs as much as sqrt(rho) N of
            correction. Large = soft rows nearly hard.
        weights: default diagonal of H: 3 values (x, y, z, shared by both UAVs) or 6.
        cbf: include the cable-angle ECBF rows.
        cbf_k0_per_s2, cbf_k1_per_s: ECBF gains in ``ddh + k1 dh + k0 h >= 0``; real negative
            poles required (``k1^2 >= 4 k0``), the exponential-CBF condition.
        tension_max_hard: ``T_i <= T_max`` hard (design §6) or soft.
        skip_if_feasible: return an already-feasible ``u_nom`` without calling the solver.
        eps_abs: solver tolerance on the scaled problem (piqp ``eps_abs`` and ``eps_rel``,
            daqp ``primal_tol``); 1e-9 scaled is 3.4e-8 N at the default f_max.
        eps_gap: piqp's duality-gap tolerance (abs and rel, scaled).
        refine: what follows a solved piqp answer: ``"daqp"`` (daqp, an exact dual
            active-set solver, started from the active set piqp identified: an exact
            vertex/face solution and duals; piqp's answer is kept if daqp fails) or
            ``"none"``. Ignored by the daqp backend.
        daqp_first: piqp backend: first solve with daqp (from an empty working set) and
            take its answer when it reports the optimum (unique: the QP is strictly
            convex, so it is the one piqp + refinement finds); piqp (+ ``refine``) only
            when it does not. Ignored by the daqp backend.
        max_iter: solver iteration limit per stage.
        feasibility_tol_n: an answer violating a hard row by more than this (N) is rejected
            and the fallback chain continues.
        active_tol_n: a row is reported active when ``g_r - s_r >= -active_tol_n`` (N).
        invalid_input: ``"raise"`` (ValueError naming the field) or ``"fallback"``.
    """

    backend: str = _from_file("backend")
    facets: int = _from_file("facets")
    cap_rings: int = _from_file("cap_rings")
    cap_facets: int | None = _from_file("cap_facets")
    rho: float = _from_file("rho")
    weights: tuple[float, ...] = _from_file("weights")
    cbf: bool = _from_file("cbf")
    cbf_k0_per_s2: float = _from_file("cbf_k0_per_s2")
    cbf_k1_per_s: float = _from_file("cbf_k1_per_s")
    tension_max_hard: bool = _from_file("tension_max_hard")
    skip_if_feasible: bool = _from_file("skip_if_feasible")
    eps_abs: float = _from_file("eps_abs")
    eps_gap: float = _from_file("eps_gap")
    refine: str = _from_file("refine")
    daqp_first: bool = _from_file("daqp_first")
    max_iter: int = _from_file("max_iter")
    feasibility_tol_n: float = _from_file("feasibility_tol_n")
    active_tol_n: float = _from_file("active_tol_n")
    invalid_input: str = _from_file("invalid_input")

    def __post_init__(self) -> None:
        _check(self.backend in BACKENDS, "backend", f"one of {BACKENDS}", self.backend)
        for name, low in (("facets", 3), ("cap_rings", 1), ("max_iter", 1)):
            v = getattr(self, name)
            _check(isinstance(v, int) and not isinstance(v, bool) and v >= low, name,
                   f"an integer >= {low}", v)
        _check(self.cap_facets is None or (isinstance(self.cap_facets, int)
                                           and not isinstance(self.cap_facets, bool)
                                           and self.cap_facets >= 3),
               "cap_facets", "None or an integer >= 3", self.cap_facets)
        for name in ("rho", "cbf_k0_per_s2", "cbf_k1_per_s", "eps_abs", "eps_gap",
                     "feasibility_tol_n", "active_tol_n"):
            _check(_pos(getattr(self, name)), name, "a finite number > 0", getattr(self, name))
        _check(self.cbf_k1_per_s ** 2 >= 4.0 * self.cbf_k0_per_s2, "cbf_k1_per_s",
               f">= 2 sqrt(cbf_k0_per_s2) = {2 * math.sqrt(self.cbf_k0_per_s2):.4g} "
               "(real negative ECBF poles)", self.cbf_k1_per_s)
        try:
            w = tuple(self.weights)
        except TypeError:
            w = ()
        _check(len(w) in (3, 6) and all(_pos(x) for x in w), "weights",
               "3 or 6 finite numbers > 0", self.weights)
        object.__setattr__(self, "weights", tuple(float(x) for x in w))
        for name in ("cbf", "tension_max_hard", "skip_if_feasible", "daqp_first"):
            _check(isinstance(getattr(self, name), bool), name, "a bool", getattr(self, name))
        _check(self.refine in REFINEMENTS, "refine", f"one of {REFINEMENTS}", self.refine)
        _check(self.invalid_input in ("raise", "fallback"), "invalid_input",
               "'raise' or 'fallback'", self.invalid_input)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> ProjectionConfig:
        """Build from a mapping (e.g. parsed YAML); unknown keys raise ``ValueError``."""
        return dataclass_from_mapping(cls, data, "ProjectionConfig")

    def default_hessian(self) -> np.ndarray:
        """(6, 6) default H = diag(weights) (weights on N^2)."""
        w = self.weights if len(self.weights) == 6 else self.weights * 2
        return np.diag(np.asarray(w, dtype=float))


class ProjectionInfo(NamedTuple):
    """Per-cycle report of the projection.

    Row-indexed arrays follow ``SafetyProjector.names`` (m named rows); ``slack_n``
    follows ``SafetyProjector.soft_names``. All arrays are fresh (safe to keep).

    Attributes:
        status: which stage produced the command (``ProjectionStatus``).
        solved: True iff the full QP's optimum was returned (incl. the feasible fast path).
        fallback: None, ``"relaxed_qp"``, ``"actuator_clip"`` or ``"hover_command"``.
        solver_status: raw status of the full-QP attempt: ``"PIQP_SOLVED"``,
            ``"PIQP_MAX_ITER_REACHED"``, ``"DAQP_EXITFLAG_1"``, ...; ``"skipped"`` on the
            fast path, ``"not_run"`` when the state was unusable.
        backend: ``"piqp"`` or ``"daqp"``.
        iterations: solver iterations summed over the stages run.
        solve_time_s: wall time (s) in solver update + solve calls, all stages.
        active: (m,) bool, rows with ``g_r(u*) - s_r >= -active_tol_n`` (a soft row counts
            its slack).
        active_names: names of the active rows.
        duals: (m,) multipliers mu_r >= 0 of the rows (N), with
            ``H (u* - u_nom) + A^T mu = 0`` and ``mu_r = rho s_r`` on soft rows at a QP
            optimum; zero on the fast path, the clip and for rows a stage dropped.
        slack_n: (n_soft,) slacks s >= 0 (N, thrust-equivalent violation).
        correction_norm: |u* - u_nom| (N).
        hard_violation_n: max over hard rows of max(A_r u* - b_r, 0) (N).
        constraint_values_n: (m,) g(x, u*) = A u* - b (N); the ``g <= 0`` convention.
        a_ineq: (m, 6) rows A of this cycle (for Upsilon = A^T diag(mu) A).
        b_ineq: (m,) right-hand sides b (N).
        message: empty, or why a fallback ran / which input field was invalid.
    """

    status: ProjectionStatus
    solved: bool
    fallback: str | None
    solver_status: str
    backend: str
    iterations: int
    solve_time_s: float
    active: np.ndarray
    active_names: tuple[str, ...]
    duals: np.ndarray
    slack_n: np.ndarray
    correction_norm: float
    hard_violation_n: float
    constraint_values_n: np.ndarray
    a_ineq: np.ndarray
    b_ineq: np.ndarray
    message: str = ""


