"""Write docs/configuration.md: every key of a scenario file, its type, default and unit.

Run: ``.venv/bin/python scripts/config_reference.py [--check]``. The page is generated from the
schema itself (``servoqp.config``), so it cannot drift from what the loader accepts;
``--check`` exits 1 if the committed page is not what the schema gives (the tests run it).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from pydantic import TypeAdapter

from servoqp.config.schema import ScenarioConfig
from servoqp.constraints import CONSTRAINTS
from servoqp.tasks import TASKS
from servoqp.tasks.registry import NEEDS

ROOT = Path(__file__).resolve().parent.parent
PAGE = ROOT / "docs" / "configuration.md"

HEADER = """# Scenario files: every key

Generated from the schema by `scripts/config_reference.py`; `servoqp schema` exports the same
schema as JSON for editors. One schema, `ScenarioConfig`, for every robot: the paper's (`robot.type: paper`, the default)
or any URDF (`robot.type: urdf`); a key that does not fit the robot is refused with its path
(a paper law on a URDF robot, a frame for the paper's own camera). Unknown keys are errors; every error names the file and the key path (`controller.tasks[2].gain`). Lengths are in
m, times in s, angles in degrees where the key ends in `_deg` and in rad elsewhere, gains in 1/s.

Tasks (`controller.tasks`, `law: qp`) and constraints (`controller.constraints`) are lists of
mappings whose `type` picks the entry below; nested tasks (`stack`, `blend`) take the same forms.

For completion and checking in an editor, export the schema and name it on the file's first
line (YAML language server, as in VS Code's YAML extension):

```yaml
# yaml-language-server: $schema=servoqp.schema.json
```

with `servoqp schema --out servoqp.schema.json`; `servoqp check FILE` runs the same checks and
the ones the schema cannot express (frames and joints of the robot, obstacle indices).
"""


TASK_UNION = "a task: any of the `*Spec` task types"
CONSTRAINT_UNION = "a constraint: any of the constraint `*Spec` types"


def _union(options: list[dict[str, Any]]) -> str:
    refs = [o.get("$ref", "").rsplit("/", 1)[-1] for o in options]
    if len(refs) > 4 and all(r.endswith("Spec") for r in refs):
        return CONSTRAINT_UNION if "JointLimitsSpec" in refs else TASK_UNION
    return " or ".join(_type(o) for o in options)


def _type(prop: dict[str, Any]) -> str:
    if "$ref" in prop:
        name = prop["$ref"].rsplit("/", 1)[-1]
        return f"[{name}](#{name.lower()})"
    if "const" in prop:
        return f"`{prop['const']}`"
    if "enum" in prop:
        return " \\| ".join(f"`{v}`" for v in prop["enum"])
    if "anyOf" in prop:
        return _union(prop["anyOf"])
    if "oneOf" in prop:
        return _union(prop["oneOf"])
    kind = prop.get("type", "any")
    if kind == "array":
        items = prop.get("prefixItems")
        if items:
            return "[" + ", ".join(_type(p) for p in items) + "]"
        return f"list of {_type(prop.get('items', {}))}"
    if kind == "object" and "additionalProperties" in prop:
        return f"mapping to {_type(prop['additionalProperties'])}"
    return str(kind)


def _default(prop: dict[str, Any], required: bool) -> str:
    if required:
        return "required"
    if "default" not in prop:
        return "see its type"
    return f"`{json.dumps(prop['default'])}`".replace("|", "\\|")


def _needs(model: dict[str, Any]) -> str:
    """What a task or constraint type needs from the scenario (the registry's declaration)."""
    kind = model.get("properties", {}).get("type", {}).get("const")
    if kind is None:
        return ""
    for registry in (TASKS, CONSTRAINTS):
        if kind in registry:
            return "; ".join(NEEDS[need] for need in registry.needs(kind))
    return ""


def page() -> str:
    """The Markdown page."""
    schema = TypeAdapter(ScenarioConfig).json_schema(by_alias=True)
    lines = [HEADER]
    for name in sorted(schema["$defs"]):
        model = schema["$defs"][name]
        lines.append(f"## {name}\n")
        lines.append(model.get("description", "").strip() + "\n")
        needs = _needs(model)
        if needs:
            lines.append(f"Needs {needs}.\n")
        lines.append("| key | type | default | meaning |")
        lines.append("|---|---|---|---|")
        required = set(model.get("required", []))
        for key, prop in model.get("properties", {}).items():
            meaning = prop.get("description", "").replace("|", "\\|").replace("\n", " ")
            lines.append(
                f"| `{key}` | {_type(prop)} | {_default(prop, key in required)} | {meaning} |"
            )
        lines.append("")
    return "\n".join(lines).rstrip() + "\n"


def main() -> None:
    """Write the page, or check it."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="Exit 1 if the page is stale.")
    args = parser.parse_args()
    text = page()
    if args.check:
        if not PAGE.is_file() or PAGE.read_text(encoding="utf-8") != text:
            print(f"{PAGE} is stale: run python scripts/config_reference.py", file=sys.stderr)
            sys.exit(1)
        return
    PAGE.write_text(text, encoding="utf-8")
    print(f"written {PAGE}")


if __name__ == "__main__":
    main()
