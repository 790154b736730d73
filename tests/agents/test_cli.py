"""The training command lines: config errors and a missing train extra are named."""

import sys

import pytest

from agents.cli import train_marl_main, train_ppo_main


def test_wrong_algo_config_is_named(capsys):
    from slung_env.resources import config_file
    with pytest.raises(SystemExit) as e:
        train_ppo_main(["--config", str(config_file("training/marl_hover.yaml"))])
    assert e.value.code == 2
    assert "is an algo 'marl' config; this script trains 'ppo'" in capsys.readouterr().err


def test_missing_train_extra_is_named(monkeypatch, capsys):
    for module in ("agents.ppo", "agents.marl", "agents.training"):
        monkeypatch.delitem(sys.modules, module, raising=False)
    # None in sys.modules makes an import raise ImportError (sub-modules too, if loaded)
    for module in [m for m in sys.modules if m.split(".")[0] == "stable_baselines3"] or [
            "stable_baselines3"]:
        monkeypatch.setitem(sys.modules, module, None)
    for main in (train_ppo_main, train_marl_main):
        with pytest.raises(SystemExit) as e:
            main(["--timesteps", "10"])
        assert e.value.code == 2
        assert "pip install 'slung-env[train]'" in capsys.readouterr().err
