"""Train the ``ppo_track`` recipe with one ingredient taken out.

    python experiments/tracking_ablation/ablate.py VARIANT [--recipe 8n|2n] [--timesteps N]
        [--seed S]

``--recipe 8n`` (the default) is the one-command ``ppo_track`` recipe from the hover policy,
``experiments/fast_figure_eights/ppo_track_from_hover.yaml`` (8 N per unit action); ``2n`` is
``base_2n.yaml``, the same recipe at 2 N per unit action. Writes the variant's config to
``runs/ablation_RECIPE_VARIANT_sSEED/variant.yaml`` and trains it there with
``scripts/train_ppo.py`` (its validation curve is ``curve.json`` in that directory, its
curriculum decisions ``curriculum.json``). ``full`` is the recipe itself. Each variant
changes only the keys below, so the other settings stay the recipe's.
"""

from __future__ import annotations

import argparse
import copy
import subprocess
import sys
from pathlib import Path

import yaml

HERE = Path(__file__).parent
RECIPES = {"8n": HERE.parents[1] / "fast_figure_eights" / "ppo_track_from_hover.yaml",
           "2n": HERE / "base_2n.yaml"}
DELETE = object()  # marks a key to remove, so the config's default applies
#: applied to every variant, ``full`` included: a validation point every 250k steps
COMMON = {"train": {"eval_freq": 250_000}}

#: variant -> nested {key: value, DELETE or a nested patch} applied to the recipe
VARIANTS: dict[str, dict[str, object]] = {
    "full": {},
    # the critic sees the observation only (symmetric actor-critic)
    "no_privileged_critic": {"ppo": {"privileged_critic": False}},
    # the full task from the first step
    "no_curriculum": {"curriculum": DELETE},
    # the task's default alive bonus (1.0: a step 0.5 m off pays nothing) and 3 m bound; the
    # recipe's effort and smoothness weights stay
    "no_surviving_pays": {"env": {"reward_weights": {"alive": DELETE}, "termination": DELETE}},
    # the env's default command interface: the thrust rate filtered from the action
    "filtered_rate": {"env": {"command_rate": "filtered"}},
    # the copied actor moves from the first update, beside an untrained critic
    "no_critic_warmup": {"ppo": {"critic_warmup_steps": 0}},
}


def run_dir(recipe: str, variant: str, seed: int, root: Path = Path("runs")) -> Path:
    """Where ``ablate.py`` trains one recipe x variant x seed."""
    return root / f"ablation_{recipe}_{variant}_s{seed}"


def variant_config(name: str, recipe: str = "8n") -> dict:
    """The recipe's YAML mapping with ``VARIANTS[name]`` applied."""
    cfg = copy.deepcopy(yaml.safe_load(RECIPES[recipe].read_text()))
    _apply(cfg, COMMON)
    _apply(cfg, VARIANTS[name])
    return cfg


def _apply(mapping: dict, patch: dict) -> None:
    """Apply a nested patch in place: DELETE removes a key, a dict patches a sub-mapping."""
    for key, value in patch.items():
        if value is DELETE:
            mapping.pop(key, None)
        elif isinstance(value, dict):
            _apply(mapping.setdefault(key, {}), value)
        else:
            mapping[key] = value


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("variant", choices=sorted(VARIANTS))
    parser.add_argument("--recipe", choices=sorted(RECIPES), default="8n")
    parser.add_argument("--timesteps", type=int, default=2_000_000)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    out = run_dir(args.recipe, args.variant, args.seed)
    out.mkdir(parents=True, exist_ok=True)
    config = out / "variant.yaml"
    config.write_text(yaml.safe_dump(variant_config(args.variant, args.recipe), sort_keys=False))
    subprocess.run([sys.executable, "scripts/train_ppo.py", "--config", str(config),
                    "--timesteps", str(args.timesteps), "--seed", str(args.seed),
                    "--out", str(out), "--no-progress"], check=True)


if __name__ == "__main__":
    main()
