"""Random (cable state, proposed command) pairs for exercising the QP safety projection.

Three named workloads, each a list of ``(q, w, u_proposed)`` tuples: ``q`` (2, 3) unit cable
directions (payload to UAV), ``w`` (2, 3) cable angular velocities (rad/s, perpendicular to
``q``) and ``u_proposed`` (2, 3) thrust vectors (N, world frame):

* ``hover``: hover formation with the cable directions tilted by up to 5 deg, |w_i| <= 0.3
  rad/s, proposals = hover thrust + Gaussian noise of 1, 5 or 15 N per axis.
* ``perturbed``: cable angles 10-80 deg from vertical, any azimuth, |w_i| <= 2 rad/s,
  proposals = hover + perturbations from 1e-2 to 3e2 N (1 in 5 a raw random vector of up to
  60 N per axis, like an untrained policy): independent cycles.
* ``sequence``: consecutive control cycles of a smoothly varying state (cables swinging
  +-15-25 deg around the formation) and proposal (hover + ~12 N per axis, sums of
  sinusoids): the control-loop case.

``benchmarks/bench_qp.py`` times the solvers on them; the safety tests check the
projection's answers on them.
"""

from __future__ import annotations

import math

import numpy as np

from slung_env.model import SystemParams

__all__ = ["WORKLOAD_NAMES", "make_workload"]

WORKLOAD_NAMES = ("hover", "perturbed", "sequence")


def _unit(theta: float, phi: float) -> np.ndarray:
    return np.array([math.sin(theta) * math.cos(phi), math.sin(theta) * math.sin(phi),
                     math.cos(theta)])


def _perp(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    return v - (v @ q) * q


def make_workload(name: str, n: int, params: SystemParams, rng: np.random.Generator,
                  ) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """``n`` tuples (q (2, 3), w (2, 3) rad/s, u_proposed (2, 3) N) of the named workload.

    Raises:
        ValueError: ``name`` is not one of ``WORKLOAD_NAMES``.
    """
    hover_q, hover_u = params.hover_cable_dirs, params.hover_thrusts_w()
    out = []
    if name == "hover":
        for _ in range(n):
            q = hover_q + rng.normal(scale=math.radians(5.0) / math.sqrt(3), size=(2, 3))
            q /= np.linalg.norm(q, axis=1, keepdims=True)
            w = np.stack([_perp(q[i], rng.normal(size=3)) for i in range(2)])
            w *= rng.uniform(0, 0.3, size=(2, 1)) / np.linalg.norm(w, axis=1, keepdims=True)
            u = hover_u + rng.normal(scale=rng.choice([1.0, 5.0, 15.0]), size=(2, 3))
            out.append((q, w, u))
    elif name == "perturbed":
        for _ in range(n):
            q = np.stack([_unit(math.radians(rng.uniform(10, 80)), rng.uniform(0, 2 * math.pi))
                          for _ in range(2)])
            w = np.stack([_perp(q[i], rng.normal(size=3)) for i in range(2)])
            w *= rng.uniform(0, 2.0, size=(2, 1)) / np.linalg.norm(w, axis=1, keepdims=True)
            d = rng.uniform(-1, 1, size=(2, 3))
            u = d * 60.0 if rng.integers(5) == 0 else hover_u + 10 ** rng.uniform(-2, 2.5) * d
            out.append((q, w, u))
    elif name == "sequence":
        # Smooth signals: sums of sinusoids (0.3-3 rad/s for the cables, 0.5-8 rad/s for
        # the proposal), so that w = q x dq is analytic and |w| stays ~1 rad/s.
        dt = 1.0 / params.rates.control_hz
        half = math.radians(params.formation_half_angle_deg)
        k = 4
        om_q = rng.uniform(0.3, 3.0, size=(4, k))
        ph_q = rng.uniform(0, 2 * math.pi, size=(4, k))
        amp_q = np.array([0.25, 0.4, 0.25, 0.4])[:, None] / k * 2  # rad
        om_u = rng.uniform(0.5, 8.0, size=(6, k))
        ph_u = rng.uniform(0, 2 * math.pi, size=(6, k))
        for step in range(n):
            t = step * dt
            ang = (amp_q * np.sin(om_q * t + ph_q)).sum(axis=1)
            dang = (amp_q * om_q * np.cos(om_q * t + ph_q)).sum(axis=1)
            q, w = np.empty((2, 3)), np.empty((2, 3))
            for i, (base_phi) in enumerate((math.pi, 0.0)):
                th, ph = half + ang[2 * i], base_phi + ang[2 * i + 1]
                dth, dph = dang[2 * i], dang[2 * i + 1]
                q[i] = _unit(th, ph)
                dq = (np.array([math.cos(th) * math.cos(ph), math.cos(th) * math.sin(ph),
                                -math.sin(th)]) * dth
                      + np.array([-math.sin(th) * math.sin(ph), math.sin(th) * math.cos(ph),
                                  0.0]) * dph)
                w[i] = np.cross(q[i], dq)
            du = (12.0 / math.sqrt(k) * np.sin(om_u * t + ph_u)).sum(axis=1).reshape(2, 3)
            out.append((q, w, hover_u + du))
    else:
        raise ValueError(f"unknown workload {name!r}; allowed: hover, perturbed, sequence")
    return out
