"""Your own task and constraint types in scenario files, from your own module.

A ``type`` that names a class, ``type: package.module:Class``, or an entry point of the group
``servoqp.tasks`` (``servoqp.constraints`` for a constraint) declared by an installed package,
is imported when the scenario is built. The entry's other keys are the class's constructor
arguments, checked against its signature (names, type hints, defaults) like any key of the
schema. docs/qp.md, "Your own task in YAML", has a complete example.

Importing a module runs its code: name in a scenario only modules you trust, as you would run
a Python script.
"""

from __future__ import annotations

import functools
import importlib
import inspect
import re
import typing
from collections.abc import Mapping
from importlib.metadata import entry_points
from typing import Any

from pydantic import ConfigDict, ValidationError, create_model

from servoqp.exceptions import ConfigError

TASK_GROUP = "servoqp.tasks"
"""The entry point group of your own task types."""

CONSTRAINT_GROUP = "servoqp.constraints"
"""The entry point group of your own constraint types."""

_IMPORT_PATH = re.compile(r"[A-Za-z_]\w*(\.[A-Za-z_]\w*)*:[A-Za-z_]\w*(\.[A-Za-z_]\w*)*")

HINT = 'or your own class, package.module:Class (docs/qp.md, "Your own task in YAML")'
"""What an unknown type's message adds to the list of built-in types."""


@functools.cache
def entry_point_names(group: str) -> frozenset[str]:
    """The names the installed packages declare in an entry point ``group`` (read once)."""
    return frozenset(point.name for point in entry_points(group=group))


def is_plugin(type_name: object, group: str) -> bool:
    """Whether a ``type`` names your own class: ``module:Class`` or an entry point's name."""
    if not isinstance(type_name, str):
        return False
    return ":" in type_name or type_name in entry_point_names(group)


def load_class(type_name: str, group: str) -> type:
    """The class a ``type`` names: ``package.module:Class``, or an entry point of ``group``.

    Raises:
        ConfigError: the module cannot be imported (and how to make it importable), its import
            failed (with the exception), or it has no such class.
    """
    if ":" not in type_name:
        (point,) = entry_points(group=group, name=type_name)
        target = point.value
        origin = f"entry point '{type_name}' of group {group} = {target}"
    else:
        target, origin = type_name, f"'{type_name}'"
    if not _IMPORT_PATH.fullmatch(target):
        raise ConfigError(
            f"type = {origin}: not an import path. Allowed: package.module:Class (dotted names, "
            "one colon), or a built-in type."
        )
    module_name, _, attribute = target.partition(":")
    try:
        module = importlib.import_module(module_name)
    except ModuleNotFoundError as exc:
        if exc.name is not None and module_name.startswith(exc.name):
            raise ConfigError(
                f"type = {origin}: no module '{exc.name}' to import. Install the package that "
                "holds it, or put its folder on PYTHONPATH (PYTHONPATH=path/to/folder servoqp "
                "run ...)."
            ) from None
        raise ConfigError(f"type = {origin}: importing '{module_name}' failed: {exc}") from None
    except Exception as exc:  # the user's module: any error it raises is theirs to read
        raise ConfigError(
            f"type = {origin}: importing '{module_name}' raised {type(exc).__name__}: {exc}"
        ) from None
    found: Any = module
    for part in attribute.split("."):
        if not hasattr(found, part):
            raise ConfigError(f"type = {origin}: module '{module_name}' has no '{attribute}'.")
        found = getattr(found, part)
    if not isinstance(found, type):
        raise ConfigError(f"type = {origin}: '{attribute}' is not a class.")
    return found


def needs_of(cls: type, type_name: str, known: Mapping[str, str]) -> tuple[str, ...]:
    """What a class of your own needs from the scenario: its ``needs`` attribute, if any.

    Raises:
        ConfigError: a need that is not one of ``known`` (with the allowed ones).
    """
    needs = tuple(getattr(cls, "needs", ()))
    unknown = [need for need in needs if need not in known]
    if unknown:
        raise ConfigError(
            f"type = '{type_name}': unknown needs {unknown}. Allowed: {', '.join(known)}."
        )
    return needs


def arguments(cls: type, given: Mapping[str, Any], reserved: frozenset[str]) -> dict[str, Any]:
    """The constructor arguments of ``cls`` from a scenario's keys, checked against its signature.

    Every keyword parameter of ``cls`` but ``reserved`` (the keys servoqp reads itself, as
    ``gain`` and ``priority``) is a key: required without a default, validated against its type
    hint (none: any value). Keys that are not parameters are refused with the allowed ones.

    Raises:
        ConfigError: one line per wrong key (``height = 'abc': Input should be a number``).
    """
    from servoqp.config.loader import _describe  # the schema's own wording; loader imports us

    try:
        signature = inspect.signature(cls)
        hints = typing.get_type_hints(cls.__init__)  # type: ignore[misc]
    except (TypeError, ValueError, NameError) as exc:
        raise ConfigError(f"{cls.__name__}: its constructor cannot be read: {exc}") from None
    fields: dict[str, Any] = {}
    for parameter in signature.parameters.values():
        if parameter.kind in (parameter.VAR_POSITIONAL, parameter.VAR_KEYWORD):
            continue
        if parameter.name in reserved or parameter.kind is parameter.POSITIONAL_ONLY:
            continue
        default = ... if parameter.default is parameter.empty else parameter.default
        fields[parameter.name] = (hints.get(parameter.name, Any), default)
    listed: dict[str, Any] = fields | {name: (Any, None) for name in sorted(reserved)}
    model = create_model(  # every key allowed is listed ("Allowed keys here: ...")
        cls.__name__,
        __config__=ConfigDict(extra="forbid", arbitrary_types_allowed=True, allow_inf_nan=False),
        **listed,
    )
    try:
        checked = model.model_validate(dict(given))
    except ValidationError as exc:
        lines = [_describe(error, model) for error in exc.errors()]
        raise ConfigError(" ".join(lines)) from None
    return {name: getattr(checked, name) for name in fields if name in checked.model_fields_set}
