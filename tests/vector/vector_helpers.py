"""Helpers of the vector-env tests: run the native vector env and Gymnasium's SyncVectorEnv
of single envs side by side and compare everything they return."""

from __future__ import annotations

from typing import Any

import gymnasium
import numpy as np

import slung_env  # noqa: F401  (registers SlungLoad-v0 and -v1)

TOL = 1e-9


def make_pair(num_envs: int, autoreset_mode: str = "next_step", env_id: str = "SlungLoad-v0",
              wrappers: tuple = (), vector_wrapper: Any = None, **kwargs: Any):
    """(native vector env, SyncVectorEnv of gymnasium.make single envs), same kwargs;
    ``wrappers`` wrap each single env, ``vector_wrapper`` the native one."""
    native = gymnasium.make_vec(env_id, num_envs=num_envs,
                                vectorization_mode="vector_entry_point",
                                autoreset_mode=autoreset_mode, num_threads=2, **kwargs)
    mode = gymnasium.vector.AutoresetMode.NEXT_STEP if autoreset_mode == "next_step" else \
        gymnasium.vector.AutoresetMode.SAME_STEP
    sync = gymnasium.make_vec(env_id, num_envs=num_envs, vectorization_mode="sync",
                              vector_kwargs={"autoreset_mode": mode}, wrappers=list(wrappers),
                              **kwargs)
    if vector_wrapper is not None:
        native = vector_wrapper(native)
    return native, sync


def assert_same(a: Any, b: Any, where: str = "") -> None:
    """Recursive comparison: arrays and floats to TOL, everything else exactly."""
    if isinstance(a, dict) or isinstance(b, dict):
        assert isinstance(a, dict) and isinstance(b, dict), where
        assert set(a) == set(b), f"{where}: keys {sorted(set(a) ^ set(b))} differ"
        for key in a:
            assert_same(a[key], b[key], f"{where}.{key}")
        return
    if isinstance(a, np.ndarray) and a.dtype == object:
        assert isinstance(b, np.ndarray) and b.shape == a.shape, where
        for k, (x, y) in enumerate(zip(a, b, strict=True)):
            assert_same(x, y, f"{where}[{k}]")
        return
    if isinstance(a, (np.ndarray, float, np.floating)) and not isinstance(a, bool):
        x = np.asarray(a)
        y = np.asarray(b)
        assert x.shape == y.shape, f"{where}: shapes {x.shape} vs {y.shape}"
        assert x.dtype == y.dtype, f"{where}: dtypes {x.dtype} vs {y.dtype}"
        if x.dtype == np.bool_ or x.dtype.kind in "iu":
            assert np.array_equal(x, y), f"{where}: {x} vs {y}"
        else:
            err = np.max(np.abs(x.astype(float) - y.astype(float)), initial=0.0)
            assert err <= TOL, f"{where}: max error {err:.3e}"
        return
    if isinstance(a, tuple):
        assert isinstance(b, tuple) and len(a) == len(b), where
        for k, (x, y) in enumerate(zip(a, b, strict=True)):
            assert_same(x, y, f"{where}[{k}]")
        return
    assert a == b, f"{where}: {a!r} vs {b!r}"


def run_both(native, sync, actions: np.ndarray, seed: int) -> dict[str, int]:
    """Reset both with ``seed`` and step both through ``actions`` (T, N, A), comparing every
    return value. Returns counts of terminations and truncations seen."""
    o1, i1 = native.reset(seed=seed)
    o2, i2 = sync.reset(seed=seed)
    assert_same(o1, o2, "reset obs")
    assert_same(i1, i2, "reset info")
    seen = {"terminated": 0, "truncated": 0}
    for t, a in enumerate(actions):
        r1 = native.step(a)
        r2 = sync.step(a)
        for name, x, y in zip(("obs", "reward", "terminated", "truncated", "info"), r1, r2,
                              strict=True):
            assert_same(x, y, f"step {t} {name}")
        seen["terminated"] += int(r1[2].sum())
        seen["truncated"] += int(r1[3].sum())
    return seen
