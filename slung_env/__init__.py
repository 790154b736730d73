"""slung-env: two quadrotors carrying one cable-suspended payload, in MuJoCo."""

__version__ = "0.1.0"

from slung_env.envs import register_envs  # noqa: E402

register_envs()


def __getattr__(name: str):
    # ``from slung_env import parallel_env`` without paying the MuJoCo/numba import of the
    # env modules on every ``import slung_env`` (PEP 562 lazy attribute).
    if name == "parallel_env":
        from slung_env.envs.multi_agent import parallel_env

        return parallel_env
    if name == "make_parallel":  # a named task's PettingZoo env
        from slung_env.envs.registry import make_parallel

        return make_parallel
    raise AttributeError(f"module 'slung_env' has no attribute {name!r}")
