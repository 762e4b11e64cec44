"""Read a scenario YAML and report every error with the file, the key path and what is allowed."""

from __future__ import annotations

import codecs
from collections.abc import Mapping
from pathlib import Path
from types import UnionType
from typing import Annotated, Any, Literal, Union, get_args, get_origin

import yaml
from pydantic import BaseModel, ValidationError

from servoqp.config import plugins
from servoqp.config.schema import ScenarioConfig
from servoqp.exceptions import ConfigError, did_you_mean


def _unwrap(annotation: Any) -> Any:
    """``Annotated[X, ...]`` and ``X | None`` -> ``X``."""
    while True:
        if get_origin(annotation) is Annotated:
            annotation = get_args(annotation)[0]
            continue
        args = get_args(annotation)
        if get_origin(annotation) in (Union, UnionType) and type(None) in args:
            rest = [a for a in args if a is not type(None)]
            if len(rest) == 1:
                annotation = rest[0]
                continue
        return annotation


def _members(annotation: Any) -> list[Any]:
    """The members of a union (the annotation itself if it is not one)."""
    if get_origin(annotation) in (Union, UnionType):
        return list(get_args(annotation))
    return [annotation]


def _is_model(annotation: Any) -> bool:
    return isinstance(annotation, type) and issubclass(annotation, BaseModel)


def _tag(model: type[BaseModel]) -> set[str]:
    """The discriminator values a tagged-union member answers to (``law``, ``type``)."""
    tags: set[str] = set()
    for key in ("law", "type"):
        field = model.model_fields.get(key)
        if field is not None and get_origin(field.annotation) is Literal:
            tags.update(str(a) for a in get_args(field.annotation))
    return tags


def _field(model: type[BaseModel], key: str) -> Any:
    field = model.model_fields.get(key)
    if field is None:
        field = next((f for f in model.model_fields.values() if f.alias == key), None)
    return field


def _walk(root: type[BaseModel], loc: tuple[Any, ...]) -> tuple[str, type[BaseModel] | None]:
    """The key path of a pydantic error location, and the model whose fields are allowed there.

    ``('controller', 'qp', 'tasks', 2, 'frame', 'gain')`` -> ``controller.tasks[2].gain``: the
    tags pydantic inserts for union members (``qp``, ``frame``, ``list[...]``) are dropped by
    following the schema, so that a field named like a tag (``joint`` of a joint task) stays.
    """
    parts: list[str] = []
    current: Any = root
    for item in loc:
        current = _unwrap(current)
        members = [_unwrap(m) for m in _members(current)]
        if len(members) > 1 and isinstance(item, str):
            chosen = next(
                (m for m in members if _is_model(m) and (item in _tag(m) or item == m.__name__)),
                None,
            )
            if chosen is not None:
                current = chosen
                continue
            if "[" in item or item in {getattr(m, "__name__", "") for m in members}:
                current = next((m for m in members if get_origin(m) is list), None)
                continue
        if isinstance(item, int):
            parts.append(f"[{item}]")
            inner = get_args(current)
            current = inner[0] if get_origin(current) in (list, tuple) and inner else None
            continue
        parts.append(("." if parts else "") + str(item))
        field = _field(current, str(item)) if _is_model(current) else None
        current = field.annotation if field is not None else None
    current = _unwrap(current)
    return "".join(parts) or "(top level)", current if _is_model(current) else None


def _allowed_keys(model: type[BaseModel]) -> list[str]:
    return [f.alias or name for name, f in model.model_fields.items()]


def _describe(error: Mapping[str, Any], root: type[BaseModel]) -> str:
    loc = tuple(error["loc"])
    if error["type"] == "value_error" and (not loc or isinstance(error.get("input"), Mapping)):
        # a check across keys names them: no need to print the section back
        message = str(error["msg"]).removeprefix("Value error, ")
        return f"{message}." if not loc else f"{_walk(root, loc)[0]}: {message}."
    path, _ = _walk(root, loc)
    kind = error["type"]
    value = error.get("input")
    if kind == "extra_forbidden":
        parent = _walk(root, loc[:-1])[1]
        allowed = _allowed_keys(parent) if parent is not None else []
        hint = did_you_mean(str(loc[-1]), allowed)
        listing = f" Allowed keys here: {', '.join(allowed)}." if allowed else ""
        return f"{path}: unknown key.{hint}{listing}"
    if kind == "missing":
        parent = _walk(root, loc[:-1])[1]
        described = ""
        if parent is not None:
            field = parent.model_fields.get(str(loc[-1]))
            if field is not None and field.description:
                described = f" ({field.description})"
        return f"{path}: missing{described}."
    if kind in ("union_tag_invalid", "union_tag_not_found"):
        context = error.get("ctx", {})
        expected = str(context.get("expected_tags", ""))
        tag = context.get("tag")
        names = [t.strip(" '") for t in expected.split(",") if t.strip(" '")]
        own = [name for name in names if name.startswith("Plugin")]  # your own class's member
        names = [name for name in names if name not in own]
        hint = did_you_mean(str(tag), names) if tag else ""
        key = str(context.get("discriminator", "")).strip("'")
        key = "type" if not key or key.endswith("()") else key  # a function picks by type
        what = f" = {tag!r}: unknown" if tag else ": missing"
        listing = f" Allowed: {', '.join(names)}" if names else ""
        return f"{path}.{key}{what}.{hint}{listing}{f', {plugins.HINT}' if own else ''}."
    field_doc = ""
    parent = _walk(root, loc[:-1])[1] if loc else None
    if parent is not None and loc:
        field = parent.model_fields.get(str(loc[-1]))
        if field is None:
            field = next((f for f in parent.model_fields.values() if f.alias == loc[-1]), None)
        if field is not None and field.description:
            field_doc = f" [{field.description}]"
    return f"{path} = {_short(value)}: {error['msg']}.{field_doc}"


def _short(value: Any, limit: int = 60) -> str:
    """``repr(value)``, cut to ``limit`` characters (a value can be a 400-digit number)."""
    text = repr(value)
    return text if len(text) <= limit else f"{text[: limit - 15]}... ({len(text)} characters)"


MOVED: dict[tuple[str, ...], str] = {
    ("camera",): "sensors.camera (frame, axes, intrinsics, interaction)",
    ("laser",): "sensors.laser (frame, reference_point, fov_deg, ...)",
    ("initial_state",): "initial (x, y, theta_deg, and joints_deg: {q1: ..., q5: ...})",
    ("initial", "base_pose"): "initial.x, initial.y, initial.theta_deg (deg)",
}
"""Keys of earlier scenario files, and where they are now."""


def _moved(data: Mapping[str, Any]) -> list[str]:
    found = []
    for path, now in MOVED.items():
        node: Any = data
        for key in path:
            node = node.get(key) if isinstance(node, Mapping) else None
        if node is not None:
            found.append(f"{'.'.join(path)}: moved to {now}.")
    return found


def scenario_from_mapping(data: Any, source: str = "scenario") -> ScenarioConfig:
    """Validate a parsed mapping: a scenario of the paper's robot, or of any robot.

    Raises:
        ConfigError: listing every error as ``source: key.path: what is wrong``.
    """
    if not isinstance(data, Mapping):
        raise ConfigError(f"{source}: a scenario is a mapping of keys, got {type(data).__name__}.")
    robot = data.get("robot")
    kind = robot.get("type", "paper") if isinstance(robot, Mapping) else "paper"
    if kind not in ("paper", "urdf"):
        hint = did_you_mean(str(kind), ["paper", "urdf"])
        raise ConfigError(
            f"{source}: robot.type = {kind!r}: unknown robot type.{hint} Allowed: paper (the "
            "paper's wheeled base and camera arm, the default), urdf (any robot)."
        )
    moved = [f"{source}: {line}" for line in _moved(data)]
    if moved:
        header = f"{source}: {len(moved)} error(s) in the scenario:"
        raise ConfigError("\n  ".join([header, *moved]), errors=moved)
    try:
        return ScenarioConfig.model_validate(data)
    except ValidationError as exc:
        raise validation_error(exc, ScenarioConfig, source) from None


def validation_error(exc: ValidationError, root: type[BaseModel], source: str) -> ConfigError:
    """A schema's errors as one :class:`ConfigError`: ``source: key.path: what is wrong``.

    One error: one line. Several: a header, then one line each.
    """
    lines = [f"{source}: {_describe(e, root)}" for e in exc.errors()]
    if len(lines) == 1:
        return ConfigError(lines[0], errors=lines)
    what = {"ScenarioConfig": "scenario", "CampaignSpec": "campaign"}.get(root.__name__, "file")
    header = f"{source}: {len(lines)} error(s) in the {what}:"
    return ConfigError("\n  ".join([header, *lines]), errors=lines)


MAX_FILE_BYTES = 1 << 20
"""The largest scenario file read, bytes (a scenario is a few KiB)."""

MAX_DEPTH = 64
"""The deepest nesting of lists and mappings a scenario file may have."""

MAX_VALUES = 100_000
"""The most values a scenario file may hold once its YAML aliases are expanded."""

_WIDE_BOMS = {
    codecs.BOM_UTF32_LE: "UTF-32", codecs.BOM_UTF32_BE: "UTF-32",
    codecs.BOM_UTF16_LE: "UTF-16", codecs.BOM_UTF16_BE: "UTF-16",
}  # fmt: skip


def _text(file: Path) -> str:
    """A scenario file's text: UTF-8 (a BOM allowed), of a scenario's size, not binary."""
    size = file.stat().st_size
    if size > MAX_FILE_BYTES:
        raise ConfigError(
            f"{file}: {size} bytes; a scenario file is at most {MAX_FILE_BYTES} bytes (1 MiB)."
        )
    raw = file.read_bytes()
    for bom, encoding in _WIDE_BOMS.items():  # UTF-32 first: its LE BOM begins as UTF-16's
        if raw.startswith(bom):
            raise ConfigError(f"{file}: the file is encoded in {encoding}; save it as UTF-8.")
    if b"\x00" in raw:
        raise ConfigError(f"{file}: a binary file (it holds NUL bytes), not a YAML scenario.")
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ConfigError(
            f"{file}: not UTF-8 text (byte 0x{raw[exc.start]:02x} at offset {exc.start}); a "
            "scenario is a UTF-8 YAML file."
        ) from None


def _check_size(text: str, file: Path) -> None:
    """Refuse YAML too deep or too large, from the parser's events alone (nothing built).

    Nested deeper than :data:`MAX_DEPTH`, or of more than :data:`MAX_VALUES` values with its
    aliases expanded (an alias bomb: each alias counts as the values of its anchor).
    """
    depth = 0
    anchors: dict[str, int] = {}
    opened: list[tuple[str | None, int]] = []  # each open collection: its anchor, values before it
    values = 0
    for event in yaml.parse(text, Loader=yaml.SafeLoader):
        if isinstance(event, yaml.CollectionStartEvent):
            depth += 1
            if depth > MAX_DEPTH:
                line = event.start_mark.line + 1 if event.start_mark else 0
                raise ConfigError(
                    f"{file}: nested deeper than {MAX_DEPTH} levels (at line {line}); a "
                    "scenario is a few levels of keys and lists."
                )
            opened.append((event.anchor, values))
            values += 1
        elif isinstance(event, yaml.CollectionEndEvent):
            depth -= 1
            anchor, before = opened.pop()
            if anchor is not None:
                anchors[anchor] = values - before
        elif isinstance(event, yaml.ScalarEvent):
            values += 1
            if event.anchor is not None:
                anchors[event.anchor] = 1
        elif isinstance(event, yaml.AliasEvent):
            values += anchors.get(event.anchor or "", 1)
        if values > MAX_VALUES:
            raise ConfigError(
                f"{file}: more than {MAX_VALUES} values once its YAML aliases are expanded; a "
                "scenario holds a few hundred."
            )


class _DuplicateKey(yaml.YAMLError):
    """A mapping that holds one key twice (both lines named)."""

    def __init__(self, key: Any, first: str, second: str) -> None:
        super().__init__(
            f"the key '{key}' appears twice in one mapping, at {first} and at {second}; keep "
            "one (YAML would silently keep the last)"
        )


class _UniqueKeyLoader(yaml.SafeLoader):
    """PyYAML's safe loader, refusing a key given twice in one mapping."""

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict[Any, Any]:
        seen: dict[Any, str] = {}
        for key_node, _ in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":  # `<<: *anchor`: keys may override it
                continue
            key = self.construct_object(key_node, deep=deep)
            mark = key_node.start_mark
            line = f"line {mark.line + 1}, column {mark.column + 1}"
            try:
                if key in seen:
                    raise _DuplicateKey(key, seen[key], line)
                seen[key] = line
            except TypeError:  # an unhashable key: PyYAML's own error says so below
                continue
        return super().construct_mapping(node, deep=deep)


BUNDLED = Path(__file__).resolve().parent.parent / "configs"
"""The bundled scenarios (``configs/`` of the repository, shipped with the package)."""


def find_file(path: str | Path, kind: str = "scenario") -> Path:
    """``path``, or the bundled file of that name when ``path`` is a bare name that names no file.

    ``paper_method2`` (or ``paper_method2.yaml``) is ``configs/paper_method2.yaml`` of the
    package, from any directory and after any install; a ``campaign`` is looked for in
    ``configs/campaigns/``. A path that exists, or that has a directory in it, is kept as it is.

    Raises:
        ConfigError: neither the file nor a bundled one of that name, with the bundled names.
    """
    file = Path(path)
    if file.is_file():
        return file
    folder = BUNDLED / "campaigns" if kind == "campaign" else BUNDLED
    bare = len(file.parts) == 1 and file.suffix in ("", ".yaml")
    bundled = folder / f"{file.stem}.yaml"
    if bare and bundled.is_file():
        return bundled
    names = sorted(p.stem for p in folder.glob("*.yaml"))
    hint = (
        f"{did_you_mean(file.stem, names)} The bundled ones: {', '.join(names)}." if bare else ""
    )
    raise ConfigError(f"{kind.capitalize()} file not found: {file}.{hint}")


def load_scenario(path: str | Path) -> ScenarioConfig:
    """Read and validate a scenario YAML file.

    The file is refused, with what was wrong, when it is larger than :data:`MAX_FILE_BYTES`,
    not UTF-8 text, nested deeper than :data:`MAX_DEPTH` or of more than :data:`MAX_VALUES`
    values once its aliases are expanded.

    Raises:
        ConfigError: the file is missing, is not YAML, or does not match the schema.
    """
    file = find_file(path)
    data = load_yaml(file)
    return scenario_from_mapping(data if data is not None else {}, str(file))


def load_yaml(file: Path) -> Any:
    """A YAML file's content, read within the limits of :func:`load_scenario`.

    Raises:
        ConfigError: the file is missing, too large, not UTF-8, too deep, an alias bomb, or
            not YAML.
    """
    if not file.is_file():
        raise ConfigError(f"File not found: {file}.")
    text = _text(file)
    try:
        _check_size(text, file)
        return yaml.load(text, Loader=_UniqueKeyLoader)  # a SafeLoader, duplicates refused
    except _DuplicateKey as exc:
        raise ConfigError(f"{file}: {exc}.") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or str(exc)
        raise ConfigError(f"{file}: not valid YAML{where}: {problem}.") from None
