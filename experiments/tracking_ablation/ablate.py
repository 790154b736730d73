"""Train the ``ppo_track`` recipe (``base_2n.yaml``: at 2 N per unit action) with one
ingredient taken out.

    python experiments/tracking_ablation/ablate.py VARIANT [--timesteps N] [--seed S]

writes the variant's config to ``runs/ablation_VARIANT/variant.yaml`` and trains it there
with ``scripts/train_ppo.py`` (its validation curve is ``runs/ablation_VARIANT/curve.json``,
its curriculum decisions ``curriculum.json``). ``full`` is the recipe itself. Each variant
changes only the keys below, so the other settings stay those of ``base_2n.yaml``.
"""

from __future__ import annotations

import argparse
import copy
import subprocess
import sys
from pathlib import Path

import yaml

RECIPE = Path(__file__).with_name("base_2n.yaml")
DELETE = object()  # marks a key to remove, so the config's default applies
#: applied to every variant, ``full`` included: a validation point every 250k steps
COMMON = {"train": {"eval_freq": 250_000}}

#: variant -> {section: {key: value or DELETE}} applied to the recipe
VARIANTS: dict[str, dict[str, dict[str, object]]] = {
    "full": {},
    # the critic sees the observation only (symmetric actor-critic)
    "no_privileged_critic": {"ppo": {"privileged_critic": False}},
    # the full task from the first step
    "no_curriculum": {"curriculum": DELETE},
    # the task's default reward (alive 1.0: a step 0.5 m off pays nothing) and 3 m bound
    "no_surviving_pays": {"env": {"reward_weights": DELETE, "termination": DELETE}},
    # the env's default command interface: the thrust rate filtered from the action
    "filtered_rate": {"env": {"command_rate": "filtered"}},
    # the copied actor moves from the first update, beside an untrained critic
    "no_critic_warmup": {"ppo": {"critic_warmup_steps": 0}},
}


def variant_config(name: str) -> dict:
    """The recipe's YAML mapping with ``VARIANTS[name]`` applied."""
    cfg = copy.deepcopy(yaml.safe_load(RECIPE.read_text()))
    for section, patch in [*COMMON.items(), *VARIANTS[name].items()]:
        if patch is DELETE:
            cfg.pop(section, None)
            continue
        for key, value in patch.items():
            if value is DELETE:
                cfg[section].pop(key, None)
            else:
                cfg[section][key] = value
    return cfg


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("variant", choices=sorted(VARIANTS))
    parser.add_argument("--timesteps", type=int, default=2_000_000)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    out = Path("runs") / f"ablation_{args.variant}"
    out.mkdir(parents=True, exist_ok=True)
    config = out / "variant.yaml"
    config.write_text(yaml.safe_dump(variant_config(args.variant), sort_keys=False))
    subprocess.run([sys.executable, "scripts/train_ppo.py", "--config", str(config),
                    "--timesteps", str(args.timesteps), "--seed", str(args.seed),
                    "--out", str(out), "--no-progress"], check=True)


if __name__ == "__main__":
    main()
