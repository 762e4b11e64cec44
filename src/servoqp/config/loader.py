"""Read a scenario YAML and report every error with the file, the key path and what is allowed."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel, ValidationError

from servoqp.config.schema import ScenarioConfig
from servoqp.exceptions import ConfigError, did_you_mean


def _key_path(loc: tuple[Any, ...]) -> str:
    """``('scene', 'obstacles', 0, 'circle', 'radius')`` -> ``scene.obstacles[0].radius``.

    Tagged-union members (the ``type`` or ``law`` value pydantic inserts) are dropped.
    """
    parts: list[str] = []
    for item in loc:
        if isinstance(item, int):
            parts.append(f"[{item}]")
        elif item in (
            "circle",
            "polygon",
            "method1",
            "law15",
            "law16",
            "paper15-qp",
            "paper16-qp",
            "hqp",
        ):
            continue
        else:
            parts.append(("." if parts else "") + str(item))
    return "".join(parts) or "(top level)"


def _model_at(loc: tuple[Any, ...]) -> type[BaseModel] | None:
    """The model class whose fields are allowed at ``loc`` (for "did you mean")."""
    from servoqp.config import schema

    model: Any = ScenarioConfig
    tags = {
        "circle": schema.CircleConfig,
        "polygon": schema.PolygonConfig,
        "method1": schema.Method1Config,
        "law15": schema.Law15Config,
        "law16": schema.Law16Config,
        "paper15-qp": schema.Paper15QPConfig,
        "paper16-qp": schema.Paper16QPConfig,
        "hqp": schema.HQPConfig,
    }
    for item in loc:
        if isinstance(item, int):
            continue
        if item in tags:
            model = tags[item]
            continue
        if not (isinstance(model, type) and issubclass(model, BaseModel)):
            return None
        field = model.model_fields.get(str(item))
        if field is None:
            field = next((f for f in model.model_fields.values() if f.alias == item), None)
        if field is None:
            return None
        annotation = field.annotation
        inner = getattr(annotation, "__args__", ())
        candidates = [annotation, *inner]
        nested = [c for c in candidates if isinstance(c, type) and issubclass(c, BaseModel)]
        model = nested[0] if nested else annotation
    return model if isinstance(model, type) and issubclass(model, BaseModel) else None


def _allowed_keys(model: type[BaseModel]) -> list[str]:
    return [f.alias or name for name, f in model.model_fields.items()]


def _describe(error: Mapping[str, Any]) -> str:
    loc = tuple(error["loc"])
    path = _key_path(loc)
    kind = error["type"]
    value = error.get("input")
    if kind == "extra_forbidden":
        parent = _model_at(loc[:-1])
        allowed = _allowed_keys(parent) if parent is not None else []
        hint = did_you_mean(str(loc[-1]), allowed)
        listing = f" Allowed keys here: {', '.join(allowed)}." if allowed else ""
        return f"{path}: unknown key.{hint}{listing}"
    if kind == "missing":
        parent = _model_at(loc[:-1])
        described = ""
        if parent is not None:
            field = parent.model_fields.get(str(loc[-1]))
            if field is not None and field.description:
                described = f" ({field.description})"
        return f"{path}: missing{described}."
    if kind in ("union_tag_invalid", "union_tag_not_found"):
        context = error.get("ctx", {})
        expected = context.get("expected_tags", "")
        return f"{path}: {error['msg']}; allowed: {expected}."
    field_doc = ""
    parent = _model_at(loc[:-1]) if loc else None
    if parent is not None and loc:
        field = parent.model_fields.get(str(loc[-1]))
        if field is None:
            field = next((f for f in parent.model_fields.values() if f.alias == loc[-1]), None)
        if field is not None and field.description:
            field_doc = f" [{field.description}]"
    return f"{path} = {value!r}: {error['msg']}.{field_doc}"


def scenario_from_mapping(data: Any, source: str = "scenario") -> ScenarioConfig:
    """Validate a parsed mapping.

    Raises:
        ConfigError: listing every error as ``source: key.path: what is wrong``.
    """
    if not isinstance(data, Mapping):
        raise ConfigError(f"{source}: a scenario is a mapping of keys, got {type(data).__name__}.")
    try:
        return ScenarioConfig.model_validate(data)
    except ValidationError as exc:
        lines = [f"{source}: {_describe(e)}" for e in exc.errors()]
        header = f"{source}: {len(lines)} error(s) in the scenario:"
        raise ConfigError("\n  ".join([header, *lines]), errors=lines) from None


def load_scenario(path: str | Path) -> ScenarioConfig:
    """Read and validate a scenario YAML file.

    Raises:
        ConfigError: the file is missing, is not YAML, or does not match the schema.
    """
    file = Path(path)
    if not file.is_file():
        raise ConfigError(f"Scenario file not found: {file}.")
    try:
        data = yaml.safe_load(file.read_text(encoding="utf-8"))
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or str(exc)
        raise ConfigError(f"{file}: not valid YAML{where}: {problem}.") from None
    return scenario_from_mapping(data if data is not None else {}, str(file))
