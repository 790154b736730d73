"""Strict parsing of configuration mappings (parsed YAML) into frozen dataclasses.

Every config class of the package is built through these two functions, so every
unknown key is refused the same way: a ``ValueError`` naming the key, where it was
found, and the allowed keys.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import yaml

__all__ = ["check_keys", "dataclass_from_mapping"]


def check_keys(data: Any, allowed: Iterable[str], where: str) -> None:
    """Raise ``ValueError`` unless ``data`` is a mapping whose keys are all in ``allowed``."""
    if not isinstance(data, Mapping):
        raise ValueError(f"{where} must be a mapping; got {data!r}")
    allowed = set(allowed)
    unknown = sorted(set(data) - allowed)
    if unknown:
        raise ValueError(f"{where}: unknown key(s) {unknown}; allowed: {sorted(allowed)}")


def dataclass_from_mapping(cls: type, data: Any, where: str | None = None) -> Any:
    """An instance of dataclass ``cls`` from a mapping; YAML lists become tuples.

    The dataclass's own ``__post_init__`` validates the values.
    """
    check_keys(data, (f.name for f in dataclasses.fields(cls)), where or cls.__name__)
    return cls(**{k: tuple(v) if isinstance(v, list) else v for k, v in data.items()})


def read_yaml_file(path: Any, what: str) -> dict:
    """The mapping in the YAML file ``path`` ({} for an empty file).

    Raises:
        ValueError: the file does not exist (the message names ``what`` and the path).
    """
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"{what} {str(path)!r} does not exist")
    with open(path) as f:
        return yaml.safe_load(f) or {}
