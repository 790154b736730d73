"""Each shipped SB3 policy's recipe exists once, in configs/training: the loader reads it
there, the summary names it, and configs/training holds no recipe without a shipped policy."""

import dataclasses
import json
import shutil

import pytest

from agents.common import config_path
from agents.config import load_config, save_config
from agents.policies import load_policy, shipped_policies
from slung_env import resources

SHIPPED = shipped_policies()


def test_configs_training_holds_the_shipped_recipes_only():
    recipes = {p.stem for p in resources.config_dir("training").glob("*.yaml")
               if not p.name.startswith("rllib_")}  # RLlib recipes: agents.rllib.config
    assert recipes == set(SHIPPED)


@pytest.mark.parametrize("name", SHIPPED)
def test_a_shipped_policy_keeps_no_copy_of_its_recipe(name):
    model = resources.pretrained_file(f"{name}.zip")
    assert not model.with_suffix(".yaml").exists()
    recipe = resources.config_file(f"training/{name}.yaml")
    assert config_path(model) == recipe
    summary = json.loads(resources.pretrained_file(f"{name}_summary.json").read_text())
    assert summary["config"] == f"configs/training/{name}.yaml"


def test_the_loader_reads_the_recipe_and_a_trained_model_its_own_config(tmp_path):
    model, cfg, _ = load_policy("ppo_shielded_hover")
    assert cfg == load_config(resources.config_file("training/ppo_shielded_hover.yaml"))
    # a copy outside agents/pretrained is a trained model: it needs the config beside it
    copy = tmp_path / "ppo_shielded_hover.zip"
    for f in ("ppo_shielded_hover.zip", "ppo_shielded_hover_obs_norm.npz"):
        shutil.copy(resources.pretrained_file(f), tmp_path / f)
    assert config_path(copy) == tmp_path / "ppo_shielded_hover.yaml"
    with pytest.raises(FileNotFoundError, match="no training config beside it"):
        load_policy(copy)
    edited = load_config(resources.config_file("training/ppo_shielded_hover.yaml"))
    edited = dataclasses.replace(edited, train=dataclasses.replace(edited.train, seed=7))
    save_config(edited, copy.with_suffix(".yaml"))
    assert config_path(copy) == copy.with_suffix(".yaml")
    assert load_policy(copy)[1] == edited
