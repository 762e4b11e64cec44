"""The one registry of task types: the Python API and the YAML loader both read it."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import TypeVar

from servoqp.exceptions import ConfigError, did_you_mean

T = TypeVar("T", bound=type)


class Registry:
    """Named types, filled by the :meth:`register` decorator when their module is imported.

    Args:
        kind: What is registered (``task``, ``constraint``), for error messages.
    """

    def __init__(self, kind: str) -> None:
        self.kind = kind
        self._types: dict[str, type] = {}

    def register(self, name: str) -> Callable[[T], T]:
        """Class decorator: ``@TASKS.register("visual_points")``."""

        def decorate(cls: T) -> T:
            if name in self._types and self._types[name] is not cls:
                raise ConfigError(f"{self.kind} type '{name}' is registered twice.")
            self._types[name] = cls
            cls.type_name = name  # type: ignore[attr-defined]
            return cls

        return decorate

    def get(self, name: str) -> type:
        """The type registered as ``name``.

        Raises:
            ConfigError: listing the registered names, with a "did you mean".
        """
        if name not in self._types:
            raise ConfigError(
                f"unknown {self.kind} type '{name}'.{did_you_mean(name, self._types)} "
                f"Known: {', '.join(sorted(self._types))}."
            )
        return self._types[name]

    def names(self) -> list[str]:
        """The registered names, sorted."""
        return sorted(self._types)

    def __iter__(self) -> Iterator[str]:
        return iter(self.names())

    def __contains__(self, name: object) -> bool:
        return name in self._types


TASKS = Registry("task")
"""Every task type, by the name scenarios use."""

CONSTRAINTS = Registry("constraint")
"""Every constraint type, by the name scenarios use (filled by :mod:`servoqp.constraints`)."""
