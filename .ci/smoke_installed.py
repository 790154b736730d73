"""Smoke test of an installed slung-env wheel, run from a directory outside the repository.

    cd /tmp/somewhere && python /path/to/repo/.ci/smoke_installed.py

Fails (non-zero exit, AssertionError naming the step) unless, from the installed package
alone: every scenario makes a ``SlungLoad-v0`` env that steps, a shielded single-agent and
parallel env step, every registered controller evaluates, AT-DEA holds hover for a few
seconds, and the shipped ``ppo:``, ``marl:`` and ``rllib:`` policies load and fly. Each step
prints one line with its wall time.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

t_start = time.perf_counter()


def step(msg: str, t0: float) -> None:
    print(f"[smoke] {msg} ({time.perf_counter() - t0:.1f} s)", flush=True)


t0 = time.perf_counter()
import gymnasium  # noqa: E402

import slung_env  # noqa: E402
from slung_env import parallel_env, resources  # noqa: E402
from slung_env.control.registry import CONTROLLER_NAMES  # noqa: E402
from slung_env.evaluation import evaluate  # noqa: E402
from slung_env.scenarios.scenario import scenario_names  # noqa: E402
from slung_env.wrappers import SafetyProjection  # noqa: E402

here = Path(slung_env.__file__).resolve().parent
repo = Path(__file__).resolve().parents[1]
assert repo not in here.parents, f"slung_env imported from the repository ({here}), not the wheel"
assert "site-packages" in here.parts, f"slung_env is not an installed package: {here}"
assert resources.config_root() == here / resources.INSTALLED_CONFIG_DIR, resources.config_root()
shipped = {p.relative_to(resources.config_root()) for p in resources.config_root().rglob("*")
           if p.is_file() and "__pycache__" not in p.parts}
in_repo = {p.relative_to(repo / "configs") for p in (repo / "configs").rglob("*") if p.is_file()}
assert shipped == in_repo, f"configs not in the wheel: {sorted(map(str, in_repo - shipped))}"
step(f"import slung_env from {here}; its {len(shipped)} config files are the repo's", t0)

t0 = time.perf_counter()
names = scenario_names()
expected = {p.stem for p in (repo / "configs" / "scenarios").glob("*.yaml")}
assert set(names) == expected, f"installed scenarios {names} != repository's {sorted(expected)}"
for name in names:
    env = gymnasium.make("SlungLoad-v0", scenario=name)
    env.reset(seed=0)
    for _ in range(5):
        _, reward, term, trunc, _ = env.step(np.zeros(env.action_space.shape, np.float32))
        assert np.isfinite(reward) and not term, (name, reward, term)
    env.close()
step(f"{len(names)} scenarios make and step: {', '.join(names)}", t0)

t0 = time.perf_counter()
env = SafetyProjection(gymnasium.make("SlungLoad-v0", scenario="figure8"))
env.reset(seed=1)
rng = np.random.default_rng(0)
for _ in range(50):
    _, _, term, _, info = env.step(rng.uniform(-1, 1, env.action_space.shape).astype(np.float32))
    assert "safety_correction_norm_n" in info and not term
penv = SafetyProjection(parallel_env(scenario="staircase"))
obs, _ = penv.reset(seed=2)
for _ in range(50):
    obs, _, terms, _, _ = penv.step({a: np.zeros(penv.action_space(a).shape, np.float32)
                                     for a in penv.agents})
    assert not any(terms.values())
step("shielded single-agent (figure8) and parallel (staircase) envs step", t0)

t0 = time.perf_counter()
for name in CONTROLLER_NAMES:
    s, _ = evaluate(name, "staircase", duration_s=0.5)
    assert s["cycles"] == 100 and s["terminated"] is None, (name, s["cycles"], s["terminated"])
hover, log = evaluate("at-dea", "hover", duration_s=5.0)
assert hover["terminated"] is None and hover["cycles"] == 1000, hover
# From the 0.35 m initial offset (0.2 m per axis) AT-DEA closes in: measured 0.07 m at most
# over the last second, 0.04 m at 5 s.
err = np.linalg.norm(log.payload_pos - log.payload_ref, axis=1)
assert err[-200:].max() < err[0] / 3 and err[-1] < 0.1, (err[0], err[-200:].max(), err[-1])
step(f"{len(CONTROLLER_NAMES)} controllers evaluate; at-dea hover error {err[0]:.3f} m -> "
     f"{err[-1]:.3f} m in 5 s", t0)

t0 = time.perf_counter()
from agents.policies import evaluate_any, shipped_policies  # noqa: E402

assert {"ppo_shielded_hover", "marl_hover"} <= set(shipped_policies()), shipped_policies()
for spec in ("ppo:ppo_shielded_hover", "marl:marl_hover", "rllib:rllib_marl_hover"):
    s, _ = evaluate_any(spec, "hover", seed=0)
    assert s["terminated"] is None and s["cycles"] == 4000, (spec, s["terminated"])
    assert max(s["rmse_m"].values()) < 0.5, (spec, s["rmse_m"])
    step(f"{spec} flies hover: RMSE "
         + ", ".join(f"{a} {v:.3f}" for a, v in s["rmse_m"].items()) + " m", t0)
    t0 = time.perf_counter()

bindir = Path(sys.executable).parent
for script in ("slung-evaluate", "slung-reproduce", "slung-train-ppo", "slung-train-marl",
               "slung-train-rllib", "slung-robustness"):
    r = subprocess.run([str(bindir / script), "--help"], capture_output=True, text=True,
                       env={**os.environ, "PYTHONPATH": ""})
    assert r.returncode == 0 and "usage:" in r.stdout, (script, r.returncode, r.stderr[-2000:])
r = subprocess.run([str(bindir / "slung-evaluate"), "--controller", "pd", "--scenario",
                    "hover", "--json", "pd_hover.json"], capture_output=True, text=True)
assert r.returncode == 0 and Path("pd_hover.json").is_file(), r.stderr[-2000:]
step("console scripts: --help of all six, slung-evaluate pd on hover", t0)
print(f"[smoke] installed-package smoke test passed in {time.perf_counter() - t_start:.0f} s")
