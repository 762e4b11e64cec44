"""The one registry of task types: the Python API and the YAML loader both read it."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import TypeVar

from servoqp.exceptions import ConfigError, did_you_mean

T = TypeVar("T", bound=type)

NEEDS: dict[str, str] = {
    "laser": "a laser: the paper robot's, or on any robot sensors.laser (a frame of the robot, "
    "its z axis up); or keep away from obstacles with an obstacle_distance task",
    "target": "a camera and a target: the paper robot's, or on any robot sensors.camera and "
    "scene.target",
    "camera": "a camera: the paper robot's, or on any robot sensors.camera",
    "frame": "a frame of the robot (its frame key)",
    "joint": "a joint of the robot (its joint key)",
}
"""What a task or constraint type may need from the scenario, and how a scenario gives it."""


class Registry:
    """Named types, filled by the :meth:`register` decorator when their module is imported.

    Args:
        kind: What is registered (``task``, ``constraint``), for error messages.
    """

    def __init__(self, kind: str) -> None:
        self.kind = kind
        self._types: dict[str, type] = {}

    def register(self, name: str, needs: tuple[str, ...] = ()) -> Callable[[T], T]:
        """Class decorator: ``@TASKS.register("distance", needs=("laser",))``.

        Args:
            name: The type's name in scenarios.
            needs: What it needs from the scenario (keys of :data:`NEEDS`): a scenario that
                lacks one is refused at load, with the key path and how to give it.
        """
        unknown = [need for need in needs if need not in NEEDS]
        if unknown:
            raise ConfigError(f"{self.kind} type '{name}': unknown needs {unknown}.")

        def decorate(cls: T) -> T:
            if name in self._types and self._types[name] is not cls:
                raise ConfigError(f"{self.kind} type '{name}' is registered twice.")
            self._types[name] = cls
            cls.type_name = name  # type: ignore[attr-defined]
            cls.needs = tuple(needs)  # type: ignore[attr-defined]
            return cls

        return decorate

    def needs(self, name: str) -> tuple[str, ...]:
        """What the type registered as ``name`` needs from a scenario (keys of :data:`NEEDS`)."""
        return tuple(getattr(self.get(name), "needs", ()))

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
