"""Controllers by name, each built from the model parameters and an optional config."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import yaml

from slung_env import resources
from slung_env.config import check_keys
from slung_env.control.adaptation import AdaptationConfig
from slung_env.control.base import Controller
from slung_env.control.dea import DEAConfig, DEAController
from slung_env.control.fusion import FusionController
from slung_env.control.hover_pd import HoverPD
from slung_env.control.pd import CascadedPD, PDGains
from slung_env.control.robust import RobustFusionController
from slung_env.control.thrust_estimation import ThrustEstimationConfig
from slung_env.model.params import SystemParams
from slung_env.safety import ProjectionConfig

__all__ = ["CONTROLLER_NAMES", "make_controller", "load_controller_config", "CONFIG_DIR"]

CONFIG_DIR = resources.config_dir("controllers")


def _hover_pd(params: SystemParams, config: Mapping[str, Any]) -> Controller:
    return HoverPD(params, **config)


def _dea_nominal(params: SystemParams, config: Mapping[str, Any]) -> Controller:
    return DEAController(params, DEAConfig.from_dict(config) if config else None)


def _pd(params: SystemParams, config: Mapping[str, Any]) -> Controller:
    return CascadedPD(params, PDGains.from_dict(config))


def _fusion(params: SystemParams, config: Mapping[str, Any], adaptive: bool,
            force_thrust_estimation: bool = False) -> Controller:
    check_keys(config, ("dea", "projection", "adaptation", "thrust_estimation"),
               "fusion config")
    adaptation = None
    if adaptive:
        adaptation = AdaptationConfig.from_dict(config.get("adaptation", {}) or {})
    fusion = FusionController(
        params,
        DEAConfig.from_dict(config["dea"]) if config.get("dea") else None,
        ProjectionConfig.from_dict(config["projection"]) if config.get("projection") else None,
        adaptation,
    )
    estimation = ThrustEstimationConfig.from_dict(config.get("thrust_estimation", {}) or {})
    if force_thrust_estimation:
        estimation = dataclasses.replace(estimation, enabled=True)
    return RobustFusionController(fusion, estimation) if estimation.enabled else fusion


def _dea(params: SystemParams, config: Mapping[str, Any]) -> Controller:
    return _fusion(params, config, adaptive=False)


def _at_dea(params: SystemParams, config: Mapping[str, Any]) -> Controller:
    return _fusion(params, config, adaptive=True)


def _at_dea_robust(params: SystemParams, config: Mapping[str, Any]) -> Controller:
    return _fusion(params, config, adaptive=True, force_thrust_estimation=True)


_FACTORIES: dict[str, Callable[[SystemParams, Mapping[str, Any]], Controller]] = {
    "hover-pd": _hover_pd,
    "dea-nominal": _dea_nominal,
    "pd": _pd,
    "dea": _dea,
    "at-dea": _at_dea,
    "at-dea-robust": _at_dea_robust,
}
# Config file of each controller under configs/controllers (None: no file).
_CONFIG_FILES = {"hover-pd": None, "dea-nominal": "dea.yaml", "pd": "pd.yaml",
                 "dea": "fusion.yaml", "at-dea": "fusion.yaml", "at-dea-robust": "fusion.yaml"}

CONTROLLER_NAMES: tuple[str, ...] = tuple(_FACTORIES)


def _read_yaml(path: Path) -> dict[str, Any]:
    with open(path) as f:
        data = yaml.safe_load(f) or {}
    if not isinstance(data, dict):
        raise ValueError(f"{path}: a controller config must be a mapping; got {data!r}")
    return data


def load_controller_config(name: str, path: str | Path | None = None) -> dict[str, Any]:
    """The controller's YAML config (``configs/controllers/...``), or {} if it has none.

    The fusion controllers (``dea``, ``at-dea``, ``at-dea-robust``) share ``fusion.yaml``;
    its ``dea`` entry defaults to the content of ``dea.yaml`` so the DEA gains live in one
    file.
    """
    if path is None:
        file = _CONFIG_FILES.get(name)
        if file is None:
            return {}
        path = CONFIG_DIR / file
    data = _read_yaml(Path(path))
    if name in ("dea", "at-dea", "at-dea-robust") and "dea" not in data:
        data["dea"] = _read_yaml(CONFIG_DIR / "dea.yaml")
    return data


def make_controller(name: str, params: SystemParams,
                    config: Mapping[str, Any] | None = None) -> Controller:
    """Build controller ``name``; ``config`` defaults to its YAML file's content."""
    if name not in _FACTORIES:
        raise ValueError(f"unknown controller {name!r}; available: {', '.join(CONTROLLER_NAMES)}")
    cfg = load_controller_config(name) if config is None else dict(config)
    return _FACTORIES[name](params, cfg)
