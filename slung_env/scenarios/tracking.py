"""The tracking reference distribution (design §13): one feasible random reference per episode.

``TrackingSampler(config).sample(rng)`` draws a family by ``config.weights``, then draws that
family's parameters from the env's ``np_random`` until the reference passes
``check_reference`` with ``config.envelope`` (design §13's margins: 85 % thrust, 35 deg tilt,
3 deg inside the cable-angle band, tensions in [T_min, T_max], checked at >= 50 Hz along the
whole path) and stays away from every held-out scenario. Rejected draws are counted per
family and per cause (``stats``).

Families (ranges in ``TrackingConfig``):

- ``waypoints``: ``WaypointsReference`` through random points; each move lasts
  ``sqrt(D * SIGMA_PEAK_ACCELERATION / a)`` for its length D and a peak acceleration a drawn
  in the configured range (at least ``min_move_s``), each waypoint is held for a random time;
  the sequence stops once it fills ``duration_s`` and the last hold stretches to fill it.
- ``lissajous``: ``LissajousReference`` with random amplitudes, period, k, phases, centre and
  ramp; each axis's amplitude is capped so its steady peak acceleration ``A W^2`` stays below
  ``peak_acceleration_m_s2``.
- ``hover``: ``HoverReference`` at a random point, with a random initial payload offset.

Held out: the references of the scripted scenarios (``configs/scenarios``) are never sampled:
a draw whose path stays within ``held_out_distance_m`` of one of them over their common time
span is rejected.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import time
from collections.abc import Iterable

import numpy as np

from slung_env.model.params import SystemParams
from slung_env.scenarios.feasibility import FeasibilityReport, check_reference
from slung_env.scenarios.path_references import (
    SIGMA_PEAK_ACCELERATION,
    LissajousReference,
    WaypointsReference,
)
from slung_env.scenarios.references import HoverReference, PayloadReference
from slung_env.scenarios.scenario import SCENARIO_DIR, load_scenario, scenario_names
from slung_env.scenarios.tracking_config import (
    FAMILIES,
    TRACKING_CONFIG_FILE,
    TrackingConfig,
    load_tracking_config,
)

__all__ = ["TrackingDraw", "FamilyStats", "TrackingSampler", "scripted_references",
           "rejection_statistics"]

#: Sampling period (s) of the held-out comparison, which only has to tell the same path from
#: another one.
_HELD_OUT_DT_S = 0.05


@dataclasses.dataclass(frozen=True)
class TrackingDraw:
    """One episode's task.

    Attributes:
        reference: the payload reference (starts at rest).
        family: ``waypoints``, ``lissajous`` or ``hover``.
        initial_offset_m: (3,) payload offset from the reference's start (m); non-zero only
            for hovers.
        attempts: draws it took (1 = the first was accepted).
        report: the feasibility check of the accepted reference.
    """

    reference: PayloadReference
    family: str
    initial_offset_m: tuple[float, float, float]
    attempts: int
    report: FeasibilityReport


@dataclasses.dataclass
class FamilyStats:
    """Counts of one family's draws (mutable; reset with ``TrackingSampler.reset_stats``).

    Attributes:
        accepted: references handed out.
        infeasible: draws that broke the envelope.
        held_out: draws too close to a held-out scenario.
        limits: how often each limit was broken (a draw may break several).
    """

    accepted: int = 0
    infeasible: int = 0
    held_out: int = 0
    limits: dict[str, int] = dataclasses.field(default_factory=dict)

    @property
    def draws(self) -> int:
        return self.accepted + self.infeasible + self.held_out

    @property
    def rejection_rate(self) -> float:
        """Rejected / all draws (nan before the first draw)."""
        return (self.infeasible + self.held_out) / self.draws if self.draws else math.nan


def scripted_references(directory: str | None = None) -> tuple[PayloadReference, ...]:
    """The distinct references of the scripted scenarios (the held-out set)."""
    root = SCENARIO_DIR if directory is None else directory
    refs: list[PayloadReference] = []
    for name in scenario_names(root):
        ref = load_scenario(name, root).make_reference()
        if ref not in refs:
            refs.append(ref)
    return tuple(refs)


class TrackingSampler:
    """Draws feasible tracking references.

    Args:
        config: the distribution.
        params: the system the envelope is checked for (``SystemParams()`` if None).
        held_out: references never to produce (default: ``scripted_references()``).
    """

    def __init__(self, config: TrackingConfig | None = None, params: SystemParams | None = None,
                 held_out: Iterable[PayloadReference] | None = None) -> None:
        self.config = config or TrackingConfig()
        self.params = params or SystemParams()
        refs = scripted_references() if held_out is None else tuple(held_out)
        self._held_out = [(ref.sample_many(np.arange(0.0, ref.duration_s, _HELD_OUT_DT_S))[:, 0])
                          for ref in refs]
        self.stats: dict[str, FamilyStats] = {}
        self.reset_stats()
        self._draw = {"waypoints": self._draw_waypoints, "lissajous": self._draw_lissajous,
                      "hover": self._draw_hover}

    def reset_stats(self) -> None:
        self.stats = {f: FamilyStats() for f in FAMILIES}

    # ------------------------------------------------------------------ drawing
    def sample(self, rng: np.random.Generator) -> TrackingDraw:
        """One feasible reference (and initial offset) from ``rng``.

        Raises:
            RuntimeError: ``config.max_attempts`` draws of the chosen family were all
                rejected (the message gives the causes).
        """
        family = FAMILIES[int(rng.choice(len(FAMILIES), p=self.config.weights.probabilities()))]
        stats = self.stats[family]
        for attempt in range(1, self.config.max_attempts + 1):
            reference, offset = self._draw[family](rng)
            report = check_reference(reference, self.params, self.config.envelope)
            if not report.feasible:
                stats.infeasible += 1
                for v in report.violations:
                    stats.limits[v.limit] = stats.limits.get(v.limit, 0) + 1
                continue
            if self.is_held_out(reference):
                stats.held_out += 1
                continue
            stats.accepted += 1
            return TrackingDraw(reference, family, offset, attempt, report)
        raise RuntimeError(
            f"tracking distribution: {self.config.max_attempts} draws of the {family} family "
            f"were all rejected ({stats.infeasible} infeasible so far, by limit "
            f"{stats.limits}; {stats.held_out} too close to a held-out scenario); widen the "
            "envelope or reshape the family's ranges")

    def is_held_out(self, reference: PayloadReference) -> bool:
        """True if ``reference`` follows a held-out path within ``held_out_distance_m``."""
        tol = self.config.held_out_distance_m
        start = reference.sample(0.0)[0]
        mine = None
        for path in self._held_out:
            if np.linalg.norm(start - path[0]) >= tol:  # already apart at t = 0: cheap exit
                continue
            n = min(path.shape[0], int(math.ceil(reference.duration_s / _HELD_OUT_DT_S)))
            if mine is None or mine.shape[0] < n:
                mine = reference.sample_many(np.arange(n) * _HELD_OUT_DT_S)[:, 0]
            if np.linalg.norm(mine[:n] - path[:n], axis=1).max() < tol:
                return True
        return False

    def _draw_waypoints(self, rng: np.random.Generator) -> tuple[PayloadReference, tuple]:
        fam = self.config.waypoints
        duration = self.config.duration_s
        count = int(rng.integers(fam.count[0], fam.count[1] + 1))
        lo = np.array([fam.xy_m[0], fam.xy_m[0], fam.z_m[0]])
        hi = np.array([fam.xy_m[1], fam.xy_m[1], fam.z_m[1]])
        points = [rng.uniform(lo, hi)]
        holds = [float(rng.uniform(*fam.hold_s))]
        moves: list[float] = []
        t = holds[0]
        while len(points) < count and t < duration:
            nxt = rng.uniform(lo, hi)
            dist = float(np.linalg.norm(nxt - points[-1]))
            peak = float(rng.uniform(*fam.peak_acceleration_m_s2))
            moves.append(max(fam.min_move_s, math.sqrt(dist * SIGMA_PEAK_ACCELERATION / peak)))
            points.append(nxt)
            holds.append(float(rng.uniform(*fam.hold_s)))
            t += moves[-1] + holds[-1]
        holds[-1] += max(0.0, duration - t)
        ref = WaypointsReference(waypoints_m=np.array(points), move_s=tuple(moves),
                                 hold_s=tuple(holds))
        return ref, (0.0, 0.0, 0.0)

    def _draw_lissajous(self, rng: np.random.Generator) -> tuple[PayloadReference, tuple]:
        fam = self.config.lissajous
        period = float(rng.uniform(*fam.period_s))
        k = int(fam.frequency_ratios[int(rng.integers(len(fam.frequency_ratios)))])
        w = 2.0 * math.pi / period
        amp = []
        for (low, high), om in ((fam.amplitude_xy_m, w), (fam.amplitude_xy_m, k * w),
                                (fam.amplitude_z_m, w)):
            cap = min(high, fam.peak_acceleration_m_s2 / om**2)
            amp.append(float(rng.uniform(low, max(low, cap))))
        center = (float(rng.uniform(*fam.center_xy_m)), float(rng.uniform(*fam.center_xy_m)),
                  float(rng.uniform(*fam.center_z_m)))
        ramp = float(rng.uniform(*fam.ramp_s))
        ref = LissajousReference(
            amplitude_m=tuple(amp), phase_rad=tuple(rng.uniform(0.0, 2.0 * math.pi, 3)),
            center_m=center, period_s=period, frequency_ratio=k,
            num_periods=(self.config.duration_s - ramp) / period, ramp_s=ramp)
        return ref, (0.0, 0.0, 0.0)

    def _draw_hover(self, rng: np.random.Generator) -> tuple[PayloadReference, tuple]:
        fam = self.config.hover
        point = (float(rng.uniform(*fam.xy_m)), float(rng.uniform(*fam.xy_m)),
                 float(rng.uniform(*fam.z_m)))
        half = fam.initial_offset_m
        offset = tuple(float(v) for v in rng.uniform(-half, half, 3))
        return HoverReference(position_m=point, duration_s=self.config.duration_s), offset


def rejection_statistics(config: TrackingConfig | None = None, draws: int = 1000, seed: int = 0
                         ) -> dict[str, dict[str, object]]:
    """Per family: accepted, rejected (infeasible, held out), rejection rate and the limits
    broken, over ``draws`` accepted draws from ``default_rng(seed)``."""
    sampler = TrackingSampler(config)
    rng = np.random.default_rng(seed)
    for _ in range(draws):
        sampler.sample(rng)
    return {f: {"accepted": s.accepted, "infeasible": s.infeasible, "held_out": s.held_out,
                "rejection_rate": s.rejection_rate, "limits": dict(s.limits)}
            for f, s in sampler.stats.items()}


def main(argv: list[str] | None = None) -> None:
    """Print the rejection statistics of a tracking config (``python -m
    slung_env.scenarios.tracking [--config YAML] [--draws N] [--seed S]``)."""
    parser = argparse.ArgumentParser(description=main.__doc__.splitlines()[0])
    parser.add_argument("--config", default=str(TRACKING_CONFIG_FILE))
    parser.add_argument("--draws", type=int, default=1000)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    t0 = time.perf_counter()
    table = rejection_statistics(load_tracking_config(args.config), args.draws, args.seed)
    wall = time.perf_counter() - t0
    print(f"{'family':<10} {'accepted':>8} {'infeasible':>10} {'held out':>8} {'rejected':>8}"
          "  limits broken")
    for fam, row in table.items():
        print(f"{fam:<10} {row['accepted']:>8} {row['infeasible']:>10} {row['held_out']:>8} "
              f"{row['rejection_rate']:>8.1%}  {row['limits']}")
    print(f"{wall / args.draws * 1e3:.2f} ms per accepted draw (rejections included)")


if __name__ == "__main__":
    main()
