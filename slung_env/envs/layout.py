"""Named layouts of flat float arrays (observation, task constants, task outputs).

The env's numba kernels read and write flat vectors; a ``FlatLayout`` names their blocks
once, so no kernel or test spells an index by hand. Each block's start is an int attribute
(``layout.tension_0`` -> 39), which numba folds into a constant when the kernel reads it
through a module-level name.
"""

from __future__ import annotations

from typing import NamedTuple

__all__ = ["Field", "FlatLayout"]


class Field(NamedTuple):
    """One block of a flat vector: ``vector[start:stop]``, ``kind`` free-form (e.g. how the
    block transforms under a mirror)."""

    name: str
    start: int
    stop: int
    kind: str = ""

    @property
    def size(self) -> int:
        return self.stop - self.start


class FlatLayout:
    """Consecutive named blocks of a flat vector.

    Args:
        fields: ``(name, size)`` or ``(name, size, kind)`` in order.

    Attributes:
        fields: tuple of ``Field``; size: total length; ``<name>``: the block's start index.
    """

    def __init__(self, fields: list[tuple[str, int] | tuple[str, int, str]]) -> None:
        start = 0
        out = []
        for spec in fields:
            name, n = spec[0], int(spec[1])
            kind = spec[2] if len(spec) > 2 else ""
            if hasattr(self, name) or n < 1:
                raise ValueError(f"layout field {name!r}: duplicate name or size {n} < 1")
            out.append(Field(name, start, start + n, kind))
            setattr(self, name, start)
            start += n
        self.fields: tuple[Field, ...] = tuple(out)
        self.size = start

    def slice(self, name: str) -> slice:
        """``slice(start, stop)`` of the block ``name``."""
        f = self[name]
        return slice(f.start, f.stop)

    def __getitem__(self, name: str) -> Field:
        for f in self.fields:
            if f.name == name:
                return f
        raise KeyError(f"no field {name!r}; have {[f.name for f in self.fields]}")

    def names(self) -> tuple[str, ...]:
        return tuple(f.name for f in self.fields)
