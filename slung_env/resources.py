"""Data files shipped with slung-env: configs and pretrained policies, found wherever it runs.

Every data file of the package is reached through this module, so a wheel installed outside
the repository finds the same files as a source checkout:

| data | in the repository | in an installed wheel |
|---|---|---|
| configs (scenarios, controllers, training, ...) | ``configs/`` | ``slung_env/_configs/`` |
| pretrained policies | ``agents/pretrained/`` | ``agents/pretrained/`` |

The top-level ``configs/`` directory is mapped into the package at build time
(``[tool.setuptools] package-dir`` in pyproject.toml). When ``slung_env`` is imported from a
source checkout (``PYTHONPATH``, ``pip install -e``) its ``configs/`` is read directly, so an
edited YAML takes effect without reinstalling; anywhere else the package data is used.

All functions return real ``pathlib.Path`` objects (file-system installs; a zip-imported
package is not supported) and raise ``FileNotFoundError`` naming the missing file.
"""

from __future__ import annotations

import importlib.resources
from pathlib import Path
from typing import Any

import yaml

__all__ = ["config_root", "config_dir", "config_file", "read_config", "pretrained_dir",
           "pretrained_file", "INSTALLED_CONFIG_DIR"]

#: Where the configs live inside the installed package (``slung_env/<this>``).
INSTALLED_CONFIG_DIR = "_configs"


def _package_dir(package: str) -> Path:
    root = importlib.resources.files(package)
    if not isinstance(root, Path):
        raise RuntimeError(f"slung-env needs a file-system install; {package!r} is loaded from "
                           f"{root!r} (a zip archive?)")
    return root


def _checkout_root() -> Path | None:
    """The repository root if ``slung_env`` is imported from a source checkout, else None."""
    root = _package_dir("slung_env").parent
    if (root / "pyproject.toml").is_file() and (root / "configs").is_dir():
        return root
    return None


def config_root() -> Path:
    """The directory holding ``scenarios/``, ``controllers/``, ``training/`` (and the rest)."""
    checkout = _checkout_root()
    root = (checkout / "configs" if checkout is not None
            else _package_dir("slung_env") / INSTALLED_CONFIG_DIR)
    if not root.is_dir():
        raise FileNotFoundError(f"slung-env's configs are missing: {root} does not exist "
                                "(a broken install? reinstall the package)")
    return root


def config_dir(relative: str) -> Path:
    """A sub-directory of the configs, e.g. ``config_dir("scenarios")``."""
    path = config_root() / relative
    if not path.is_dir():
        raise FileNotFoundError(f"no config directory {relative!r} in {config_root()}")
    return path


def config_file(relative: str) -> Path:
    """A config file, e.g. ``config_file("training/ppo_shielded_hover.yaml")``."""
    path = config_root() / relative
    if not path.is_file():
        raise FileNotFoundError(f"no config file {relative!r} in {config_root()}")
    return path


def read_config(relative: str) -> Any:
    """The parsed YAML of ``config_file(relative)`` (None for an empty file)."""
    with open(config_file(relative)) as f:
        return yaml.safe_load(f)


def pretrained_dir() -> Path:
    """The directory of the shipped policies (``agents/pretrained``)."""
    path = _package_dir("agents") / "pretrained"
    if not path.is_dir():
        raise FileNotFoundError(f"the shipped policies are missing: {path} does not exist")
    return path


def pretrained_file(name: str) -> Path:
    """A shipped policy file, e.g. ``pretrained_file("ppo_shielded_hover.zip")``."""
    path = pretrained_dir() / name
    if not path.is_file():
        available = sorted(p.name for p in pretrained_dir().glob("*.zip"))
        raise FileNotFoundError(f"no shipped policy file {name!r} in {pretrained_dir()}; "
                                f"models: {', '.join(available)}")
    return path
