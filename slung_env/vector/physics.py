"""The physics of the native vector env: N simulations in ``mujoco.batch`` with the inner
attitude loop between substeps, and the state read-out.

Two ways to use T threads (``threading``):

- ``"batch"`` (default): one persistent ``Batch`` with ``nthread = T``; every ``Batch.step``
  (one per substep) is a barrier over its threads.
- ``"partition"``: the N simulations are split into T contiguous parts, each a
  persistent single-thread ``Batch``; part p runs its whole control step (substeps x
  (``kernels.inner_loop_all`` + ``Batch.step``), then ``kernels.read_all``) on its own
  Python thread (``Batch`` and the kernels release the GIL). The parts meet once per control
  step.

Both give the same numbers (``mujoco.batch`` is bit-identical to ``mj_step`` at any thread
count; tested). Which is faster depends on the load (docs/vector.md): on the idle 2-core
machine one batch was faster (the partition pays a Python thread hand-off every control
step); with the other core busy the partition was (a descheduled thread then stalls one
meeting per control step instead of five).
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from typing import Any

import mujoco
import mujoco.batch
import numpy as np

from slung_env.sim.simulator import Simulator, tendon_limit_forces
from slung_env.vector import kernels as K

__all__ = ["THREADING_MODES", "BatchedPhysics"]

THREADING_MODES = ("partition", "batch")
_INTEGRATION = mujoco.mjtState.mjSTATE_INTEGRATION


class _Part:
    """Simulations lo..hi-1 in one persistent ``Batch`` with their bound fields."""

    def __init__(self, model: mujoco.MjModel, lo: int, hi: int, nthread: int) -> None:
        self.lo, self.hi = lo, hi
        self.batch = b = mujoco.batch.Batch(model, hi - lo, nthread=nthread, persistent=True)
        self.qpos, self.qvel, self.act = b.bind("qpos"), b.bind("qvel"), b.bind("act")
        self.ctrl, self.xfrc, self.time = b.bind("ctrl"), b.bind("xfrc_applied"), b.bind("time")
        self.qfrc_c, self.ten_j, self.ncon = (b.bind("qfrc_constraint"), b.bind("ten_J"),
                                              b.bind("ncon"))


class BatchedPhysics:
    """N simulations of one simulator layout, stepped one control period at a time.

    Args:
        sims: the N sub-envs' ``Simulator`` objects (their models are the batch's per-sim
            models; their constants, the same for all, configure the inner loop).
        num_threads: T >= 1; threading: ``"partition"`` or ``"batch"`` (module docstring).
    """

    def __init__(self, sims: list[Simulator], num_threads: int, threading: str) -> None:
        if threading not in THREADING_MODES:
            raise ValueError(f"threading must be one of {THREADING_MODES}; got {threading!r}")
        n = len(sims)
        sim = sims[0]
        self.n = n
        self.models = [s.model for s in sims]
        if threading == "batch" or num_threads == 1:
            bounds = [(0, n, num_threads)]
        else:
            cuts = np.linspace(0, n, min(num_threads, n) + 1).round().astype(int)
            bounds = [(int(a), int(b), 1) for a, b in zip(cuts[:-1], cuts[1:], strict=True)]
        self.parts = [_Part(sim.model, lo, hi, t) for lo, hi, t in bounds]
        self._part_of = np.zeros(n, np.int64)
        for p, part in enumerate(self.parts):
            self._part_of[part.lo:part.hi] = p
        self.set_models()
        self._pool = ThreadPoolExecutor(len(self.parts) - 1) if len(self.parts) > 1 else None

        m = sim.model
        if [m.tendon(f"cable{i}").id for i in range(2)] != [0, 1]:
            raise RuntimeError("the cables must be tendons 0 and 1 (sparsity rows)")
        self._j = (np.array(m.ten_J_rowadr[:2], np.int64), np.array(m.ten_J_rownnz[:2], np.int64),
                   np.array(m.ten_J_colind, np.int64))
        self._tendon_ids = sim._tendon_ids
        self._adr = (sim._payload_qadr, sim._payload_vadr, sim._uav_qadr, sim._uav_vadr)
        self._loop = (sim._inertia, sim._k_att, sim._k_rate, sim._mixer, sim._rotor_min,
                      sim._rotor_max)
        self.body_ids = sim._body_ids
        self.substeps = sim.substeps
        self.physics_dt_s = sim.physics_dt_s
        self.ncon = np.zeros(n, np.int64)
        self._accel_adr = [int(a) for a in sim._accel_adr]
        self._sensordata: list[np.ndarray] | None = None
        self._scratch = [mujoco.MjData(m) for _ in self.parts]
        self._contact = [False] * len(self.parts)

    # ------------------------------------------------------------------ per simulation
    def _locate(self, k: int) -> tuple[_Part, int]:
        part = self.parts[self._part_of[k]]
        return part, k - part.lo

    def load(self, k: int, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """Make simulation k continue from ``data``'s integration state."""
        part, j = self._locate(k)
        mujoco.mj_getState(model, data, part.batch.state[j], _INTEGRATION)

    def warning_counts(self, k: int) -> np.ndarray:
        """(nwarning,) MuJoCo warning counts of simulation k (they persist across loads)."""
        part, j = self._locate(k)
        return part.batch.warning[j, :, 1]

    def time(self, k: int) -> float:
        part, j = self._locate(k)
        return float(part.time[j])

    def set_wind(self, k: int, force_w: np.ndarray) -> None:
        """(3 bodies, 3) applied wind forces of simulation k (payload, uav0, uav1)."""
        part, j = self._locate(k)
        part.xfrc[j, self.body_ids, :3] = force_w

    def set_winds(self, forces_w: np.ndarray, mask: np.ndarray) -> None:
        """(N, 3 bodies, 3) wind forces of the simulations in ``mask`` (N,) bool."""
        for part in self.parts:
            rows = np.flatnonzero(mask[part.lo:part.hi])
            if rows.size:
                part.xfrc[rows[:, None], self.body_ids[None, :], :3] = forces_w[part.lo + rows]

    def set_models(self) -> None:
        """Re-read the per-sim models (after an in-place edit)."""
        for part in self.parts:
            part.batch.set_models(self.models[part.lo:part.hi])

    # ------------------------------------------------------------------ all simulations
    def enable_accelerometers(self) -> None:
        """Export each simulation's ``sensordata`` after every step (for
        ``accelerometers``; off by default: the copy costs time every substep)."""
        if self._sensordata is None:
            self._sensordata = [p.batch.bind("sensordata") for p in self.parts]

    def accelerometers(self, out: np.ndarray) -> np.ndarray:
        """(N, 2, 3) each UAV's accelerometer reading of the last physics step (m/s^2,
        body; ``Simulator.state``'s ``uav_specific_force_b``), written into ``out``.

        Raises:
            RuntimeError: ``enable_accelerometers`` was not called.
        """
        if self._sensordata is None:
            raise RuntimeError("call enable_accelerometers() before accelerometers()")
        for part, sd in zip(self.parts, self._sensordata, strict=True):
            for i, adr in enumerate(self._accel_adr):
                out[part.lo:part.hi, i] = sd[:, adr:adr + 3]
        return out

    def warning_counts_all(self) -> np.ndarray:
        """(N, nwarning) MuJoCo warning counts of all simulations (a copy)."""
        return np.concatenate([p.batch.warning[:, :, 1] for p in self.parts])

    def any_warning(self, base: np.ndarray, state_ok: np.ndarray, skip: np.ndarray) -> bool:
        """True if some simulation not in ``skip`` has counts above ``base`` (N, nwarning)
        or a non-finite state."""
        return any(K.any_warning(p.batch.warning, base[p.lo:p.hi], state_ok[p.lo:p.hi],
                                 skip[p.lo:p.hi]) for p in self.parts)

    def step(self, u: np.ndarray, du: np.ndarray, yaw: np.ndarray, skip: np.ndarray | None,
             tensions: np.ndarray, buf: np.ndarray, state_ok: np.ndarray,
             interpolate: np.ndarray | None = None) -> None:
        """One control period of every simulation not in ``skip`` (N,) bool (None: all).

        Args:
            u, du: (N, 2, 3) thrust commands and rates (N, N/s); ``u`` is held over the
                period, except where ``interpolate`` (N,) bool is set: there it moves by
                ``du`` per second across the substeps (``Simulator.step`` with a rate).
            yaw: (N, 2) yaw references (rad).
            tensions, buf, state_ok: (N, 2), (N, 64), (N,) read-out (``kernels.read_all``).
        """
        if interpolate is not None and not interpolate.any():
            interpolate = None
        args = (u, du, yaw, skip, tensions, buf, state_ok, interpolate)
        if self._pool is None:
            self._advance(0, *args)
        else:
            futures = [self._pool.submit(self._advance, p, *args)
                       for p in range(1, len(self.parts))]
            self._advance(0, *args)
            for f in futures:
                f.result()
        for p, part in enumerate(self.parts):
            self.ncon[part.lo:part.hi] = part.ncon
            if self._contact[p]:
                # contacts add constraint rows on the UAVs: read tensions from efc_force
                for j in np.flatnonzero(part.ncon):
                    d = part.batch.get_data(int(j), self._scratch[p])
                    tendon_limit_forces(d.efc_type, d.efc_id, d.efc_force, self._tendon_ids,
                                        tensions[part.lo + j])
                lo, hi = part.lo, part.hi
                K.read_states(part.qpos, part.qvel, part.act, *self._adr, tensions[lo:hi],
                              buf[lo:hi], state_ok[lo:hi])

    def _advance(self, p: int, u: np.ndarray, du: np.ndarray, yaw: np.ndarray,
                 skip: np.ndarray | None, tensions: np.ndarray, buf: np.ndarray,
                 state_ok: np.ndarray, interpolate: np.ndarray | None) -> None:
        """Part p's control period: substeps x (inner loop, batch step), then read-out."""
        part = self.parts[p]
        lo, hi = part.lo, part.hi
        ids = None
        if skip is not None:
            ids = np.flatnonzero(~skip[lo:hi])
        u_sub = u[lo:hi]
        if interpolate is not None:
            u_sub = u_sub.copy()
        if ids is None or ids.size:
            for k in range(self.substeps):
                if interpolate is not None and k:
                    K.interpolate_commands(u_sub, du[lo:hi], self.physics_dt_s,
                                           interpolate[lo:hi])
                K.inner_loop_all(part.qpos, part.qvel, self._adr[2], self._adr[3], u_sub,
                                 du[lo:hi], yaw[lo:hi], *self._loop, part.ctrl)
                part.batch.step(ids)
        contact = K.read_all(part.qpos, part.qvel, part.act, part.qfrc_c, part.ten_j, *self._j,
                             *self._adr, part.ncon, tensions[lo:hi], buf[lo:hi],
                             state_ok[lo:hi])
        self._contact[p] = contact

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True)
            self._pool = None

    def __getstate__(self) -> Any:
        raise TypeError("BatchedPhysics holds MuJoCo batches and threads: build it in the "
                        "process that uses it")
