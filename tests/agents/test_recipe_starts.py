"""Every training recipe that starts from a saved policy names one that exists, and no
shipped policy's recipe starts from the policy it produces.

The recipes and studies name their start by a shipped name (``ppo_shielded_hover``) or a
repository path (``experiments/.../results/ppo_track_chain.zip``); a moved or replaced
policy would only show up as a failed training run an hour in. Paths are read from the
repository root, as the README's commands run. A start under ``runs/`` is the output of an
earlier stage of the same study (``experiments/rl_tracking_chain``), made by its commands.
"""

from __future__ import annotations

import functools
import json
from pathlib import Path

import pytest
import yaml

from agents.common import artefact_paths
from agents.config import load_config
from agents.policies import resolve_policy_path

ROOT = Path(__file__).resolve().parents[2]
RECIPES = sorted([*ROOT.glob("configs/training/*.yaml"), *ROOT.glob("experiments/*/*.yaml"),
                  *ROOT.glob("experiments/*/results/*.yaml")])
SHIPPED = sorted((ROOT / "agents" / "pretrained").glob("*_summary.json"))


@functools.cache
def _start(path: Path) -> str | None:
    """The recipe's ``ppo.init_from`` (None: it starts afresh, or is an RLlib config, which
    ``agents.rllib`` reads and which has no ``init_from``)."""
    if str(yaml.safe_load(path.read_text()).get("algo", "")).startswith("rllib"):
        return None
    cfg = load_config(path)
    return cfg.ppo.init_from if cfg.ppo is not None else None


def _model_file(source: str) -> Path:
    p = Path(source)
    resolved = resolve_policy_path(p if p.is_absolute() or len(p.parts) == 1 else ROOT / p)
    return artefact_paths(resolved)["model"]


def test_the_recipes_are_found():
    """The globs see the shipped recipes and the studies' configs (a moved folder would
    make the test below vacuous)."""
    names = {p.name for p in RECIPES}
    assert {"ppo_track.yaml", "mappo_track.yaml", "mappo_track_from_hover.yaml"} <= names
    assert sum(_start(p) is not None for p in RECIPES) >= 10


def _committed_start(path: Path) -> bool:
    start = _start(path)
    return start is not None and Path(start).parts[0] != "runs"


@pytest.mark.parametrize("recipe", [p for p in RECIPES if _committed_start(p)],
                         ids=lambda p: str(p.relative_to(ROOT)))
def test_a_recipe_starts_from_a_saved_policy_that_exists(recipe):
    assert _model_file(_start(recipe)).is_file(), \
        f"{recipe.relative_to(ROOT)}: ppo.init_from {_start(recipe)!r} has no model"


@pytest.mark.parametrize("summary", SHIPPED, ids=lambda p: p.name)
def test_a_shipped_policy_is_not_its_own_recipes_start(summary):
    name = summary.name[: -len("_summary.json")]
    config = json.loads(summary.read_text()).get("config")
    if config is None or not (ROOT / config).is_file():
        pytest.skip(f"{name}: no recipe file named in its summary")
    start = _start(ROOT / config)
    if start is None:
        return
    own = (ROOT / "agents" / "pretrained" / f"{name}.zip").resolve()
    assert _model_file(start).resolve() != own, \
        f"{config} starts from {start!r}, the policy it ships as {name}"
