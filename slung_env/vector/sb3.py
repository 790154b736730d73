"""stable-baselines3 ``VecEnv`` over the native vector env (``vec_env: native`` in training).

SB3 resets a finished env in the same step and hands back the last observation in
``infos[k]["terminal_observation"]``: that is Gymnasium's ``SAME_STEP`` autoreset, so the
adapter needs the vector env built with ``autoreset_mode="same_step"`` (``make_sb3_vec_env``
does it). Per-env info dicts are what SB3 expects; building them is the one per-env loop of
a step here, so ``info_keys`` can restrict them to what a trainer reads.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import gymnasium
import numpy as np
from gymnasium.vector import AutoresetMode
from stable_baselines3.common.vec_env.base_vec_env import (
    VecEnv,
    VecEnvIndices,
    VecEnvObs,
    VecEnvStepReturn,
)

from slung_env.envs.registry import TASKS, load_entry_point
from slung_env.vector.env import SlungLoadVectorEnv
from slung_env.vector.safety import VectorSafetyProjection

__all__ = ["SB3VecEnv", "unbatch_info", "unbatch_infos", "make_sb3_vec_env"]

#: Keys of the SAME_STEP autoreset (the finished episode), not part of any sub-env's info.
_AUTORESET_KEYS = ("final_obs", "final_info")


def unbatch_info(info: dict[str, Any], k: int, keys: Sequence[str] | None = None
                 ) -> dict[str, Any]:
    """Sub-env k's info dict from a Gymnasium vector info (``_key`` masks), without the
    autoreset entries ``final_obs`` / ``final_info``.

    Args:
        info: the vector info; k: the sub-env; keys: top-level keys to keep (None: all).
    """
    masks = [v for key, v in info.items() if key.startswith("_")]
    if not masks:
        return {}
    wanted = np.zeros(len(masks[0]), dtype=np.bool_)
    wanted[k] = True
    return unbatch_infos(info, wanted, keys)[k]


def unbatch_infos(info: dict[str, Any], wanted: np.ndarray, keys: Sequence[str] | None = None
                  ) -> list[dict[str, Any]]:
    """``unbatch_info(info, k, keys)`` of every sub-env k (empty dicts where ``wanted[k]``
    is False), one pass per key: numbers become Python scalars, array entries views.

    Args:
        info: the vector info; wanted: (N,) bool; keys: top-level keys (None: all).
    """
    out: list[dict[str, Any]] = [{} for _ in range(len(wanted))]
    for key in (info if keys is None else keys):
        if key.startswith("_") or key in _AUTORESET_KEYS or key not in info:
            continue
        mask = info.get(f"_{key}")
        if mask is None:
            continue
        ids = np.flatnonzero(mask & wanted).tolist()
        if not ids:
            continue
        v = info[key]
        if isinstance(v, dict):
            sub = unbatch_infos(v, mask & wanted)
            for k in ids:
                out[k][key] = sub[k]
            continue
        # a 1-d numeric array: tolist() gives the Python scalars x.item() would
        values = v.tolist() if v.ndim == 1 and v.dtype != object else v
        for k in ids:
            out[k][key] = values[k]
    return out


class SB3VecEnv(VecEnv):
    """An SB3 ``VecEnv`` of a ``SlungLoadVectorEnv`` (optionally wrapped, e.g. shielded).

    Args:
        venv: the vector env, built with ``autoreset_mode="same_step"``.
        info_keys: top-level info keys copied into each per-env info dict (None: all).
        info_filter: optional function applied to each per-env info dict (e.g. a trainer's
            ``slim_info``), after ``info_keys``.

    Raises:
        TypeError: ``venv`` is not the native slung-load vector env.
        ValueError: its autoreset mode is not ``SAME_STEP``.
    """

    def __init__(self, venv: gymnasium.vector.VectorEnv, info_keys: Sequence[str] | None = None,
                 info_filter: Callable[[dict[str, Any]], dict[str, Any]] | None = None) -> None:
        base = getattr(venv, "unwrapped", venv)
        if not isinstance(base, SlungLoadVectorEnv):
            raise TypeError(f"SB3VecEnv adapts slung_env's native vector env; got "
                            f"{type(venv).__name__}")
        if base.autoreset_mode != AutoresetMode.SAME_STEP:
            raise ValueError("SB3VecEnv needs the vector env built with autoreset_mode="
                             f"'same_step'; got {base.autoreset_mode}")
        self.venv = venv
        self.base = base
        self.info_keys = None if info_keys is None else tuple(info_keys)
        self.info_filter = info_filter
        self._actions: np.ndarray | None = None
        self._last_info: dict[str, Any] = {}
        self._last_dones = np.zeros(base.num_envs, dtype=np.bool_)
        super().__init__(base.num_envs, base.single_observation_space, base.single_action_space)

    def step_rows(self, keys: Sequence[str]) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """The last ``step_wait``'s info entries as arrays over the N sub-envs: key ->
        (values (N, ...), present (N,) bool), the finished episode's last step where a
        sub-env autoreset, as in the per-env infos that ``step_wait`` returned (a key
        missing from both, or not among ``info_keys``, is left out; ``info_filter`` is not
        applied). For callbacks that count over all sub-envs at once instead of reading N
        dicts."""
        info, dones = self._last_info, self._last_dones
        final = info.get("final_info", {})
        rows: dict[str, tuple[np.ndarray, np.ndarray]] = {}
        for key in keys:
            if self.info_keys is not None and key not in self.info_keys:
                continue
            now, now_mask = info.get(key), info.get(f"_{key}")
            fin, fin_mask = final.get(key), final.get(f"_{key}")
            if fin is None or not dones.any():
                if now is not None:
                    rows[key] = (np.asarray(now), now_mask & ~dones)
            elif now is None:
                rows[key] = (np.asarray(fin), fin_mask & dones)
            else:
                pick = dones.reshape((-1,) + (1,) * (np.ndim(now) - 1))
                rows[key] = (np.where(pick, fin, now),
                             np.where(dones, fin_mask, now_mask))
        return rows

    def _infos(self, info: dict[str, Any], wanted: np.ndarray) -> list[dict[str, Any]]:
        ds = unbatch_infos(info, wanted, self.info_keys)
        if self.info_filter is not None:
            ds = [self.info_filter(d) if w else d for d, w in zip(ds, wanted.tolist(),
                                                                  strict=True)]
        return ds

    def reset(self) -> VecEnvObs:
        seeds = self._seeds
        options = self._options
        if any(o != options[0] for o in options):
            raise ValueError("SB3VecEnv: per-env reset options must be equal (the vector env "
                             "takes one options dict)")
        seed = None if all(s is None for s in seeds) else list(seeds)
        obs, info = self.venv.reset(seed=seed, options=dict(options[0]) or None)
        self.reset_infos = self._infos(info, np.ones(self.num_envs, dtype=np.bool_))
        self._reset_seeds()
        self._reset_options()
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = actions

    def step_wait(self) -> VecEnvStepReturn:
        obs, rewards, terminated, truncated, info = self.venv.step(self._actions)
        dones = terminated | truncated
        self._last_info, self._last_dones = info, dones
        infos = self._infos(info, ~dones)
        if dones.any():
            finals = self._infos(info.get("final_info", {}), dones)
            resets = self._infos(info, dones)
            for k in np.flatnonzero(dones).tolist():
                finals[k]["terminal_observation"] = info["final_obs"][k]
                infos[k] = finals[k]
                self.reset_infos[k] = resets[k]
        limit = (truncated & ~terminated).tolist()
        for d, t in zip(infos, limit, strict=True):
            d["TimeLimit.truncated"] = t
        return obs, rewards.astype(np.float32), dones, infos

    def close(self) -> None:
        self.venv.close()

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        """The attribute of each sub-env's core if it has one, else of the vector env."""
        idx = list(self._get_indices(indices))
        if self.base.cores and hasattr(self.base.cores[0], attr_name):
            return [getattr(self.base.cores[k], attr_name) for k in idx]
        return [getattr(self.base, attr_name)] * len(idx)

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        for k in self._get_indices(indices):
            setattr(self.base.cores[k], attr_name, value)

    def env_method(self, method_name: str, *method_args: Any, indices: VecEnvIndices = None,
                   **method_kwargs: Any) -> list[Any]:
        return [getattr(self.base.cores[k], method_name)(*method_args, **method_kwargs)
                for k in self._get_indices(indices)]

    def env_is_wrapped(self, wrapper_class: type[gymnasium.Wrapper],
                       indices: VecEnvIndices = None) -> list[bool]:
        return [False for _ in self._get_indices(indices)]

    def get_images(self) -> Sequence[np.ndarray | None]:
        return [None] * self.num_envs


def _vector_env_class(env_id: str) -> type[SlungLoadVectorEnv]:
    if env_id not in TASKS:
        raise ValueError(f"env_id must be one of {sorted(TASKS)} (the envs with a native "
                         f"vector env); got {env_id!r}")
    return load_entry_point(TASKS[env_id].vector_entry_point)


def make_sb3_vec_env(env_kwargs: dict[str, Any], num_envs: int, seed: int | None = None, *,
                     env_id: str = "SlungLoad-v0", shield: bool = False,
                     shield_config: Any = None, shield_penalty_per_n: float = 0.0,
                     hook_factories: Sequence[Callable[[Any], Any]] = (),
                     batch_hook_factories: Sequence[Callable[[Any], Any]] = (),
                     num_threads: int | None = None, info_keys: Sequence[str] | None = None,
                     info_filter: Callable[[dict[str, Any]], dict[str, Any]] | None = None
                     ) -> SB3VecEnv:
    """The trainers' native vec env: ``num_envs`` sub-envs, shielded if ``shield``.

    Args:
        env_kwargs: the env's keyword arguments.
        num_envs: N; seed: sub-env k is seeded ``seed + k`` at the first reset.
        env_id: a registered task (``slung_env.envs.registry.TASKS``): its native vector
            env, with the task's default config unless ``env_kwargs`` has a ``config``.
        shield, shield_config, shield_penalty_per_n: ``VectorSafetyProjection``, its
            ``ProjectionConfig`` (or a mapping of overrides; None: the defaults) and penalty.
        hook_factories: each is called with sub-env k's core and returns a command hook
            (unshielded envs only: per-sub-env hooks run before batch hooks).
        batch_hook_factories: each is called with the vector env and returns a batch
            command hook (``slung_env.vector.hooks``) installed after the shield.
        num_threads: batch threads (default: all CPUs of the process).
        info_keys, info_filter: as ``SB3VecEnv``.

    Raises:
        ValueError: an ``env_id`` without a native vector env, or ``hook_factories`` with
            ``shield``.
    """
    if shield and hook_factories:
        raise ValueError("hook_factories run before the shield's batch hook; with shield=True "
                         "pass batch_hook_factories")
    venv: Any = _vector_env_class(env_id)(num_envs, num_threads=num_threads,
                                          autoreset_mode=AutoresetMode.SAME_STEP,
                                          **{"config": env_id, **env_kwargs})
    if shield:
        venv = VectorSafetyProjection(venv, shield_config, penalty_per_n=shield_penalty_per_n)
    base = venv.unwrapped
    for factory in hook_factories:
        for k, core in enumerate(base.cores):
            base.add_command_hook(k, factory(core))
    for batch_factory in batch_hook_factories:
        base.add_batch_command_hook(batch_factory(base))
    out = SB3VecEnv(venv, info_keys=info_keys, info_filter=info_filter)
    if seed is not None:
        out.seed(seed)
    return out
