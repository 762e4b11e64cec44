"""The docs stand alone: every link, file and section they cite exists in the repository.

Read: every tracked Markdown file, the docstrings and comments of the package, the bundled
scenarios and campaigns, and the CLI's help of every verb. Checked:

- a Markdown link to a file of the repository points at one, and its ``#anchor`` at a heading;
- a path of the repository (``docs/...``, ``configs/...``, ``tests/...``, ...) names a file or a
  directory that is there;
- a ``*.md`` file named anywhere is one of the repository's;
- a section cited as ``docs/qp.md, "Detour"`` is a heading of that file (the heading starts with
  the quoted words).
"""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest
from click.testing import CliRunner

from servoqp.cli import cli

ROOT = Path(__file__).resolve().parents[1]
TOP = (
    "docs",
    "configs",
    "src",
    "tests",
    "scripts",
    "benchmarks",
    "notebooks",
    "robot_description",
)
PATH = re.compile(r"(?<![\w./-])(?:" + "|".join(TOP) + r")/[\w./*-]*[\w/*]")
MARKDOWN_FILE = re.compile(r"(?<![\w./-])((?:[\w-]+/)*[\w-]+\.md)\b")
LINK = re.compile(r"\]\(([^)\s]+)\)")
SECTION = re.compile(r"((?:[\w-]+/)*[\w-]+\.md),? \"([^\"\n]+)\"")
GENERATED = {"runs/", "out/"}  # outputs of the documented commands, not files of the repository
WRITTEN = {"compare.md", "report.md"}  # the Markdown files servoqp writes (compare, campaign)
HISTORICAL = {"src/servoqp/controllers/hqp_kernel.py"}  # bench_hqp.py reads it from git history


def tracked() -> list[Path]:
    try:
        names = subprocess.run(
            ["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True
        ).stdout.split()
    except (OSError, subprocess.CalledProcessError):  # not a clone: the files on disk
        return [p for p in ROOT.rglob("*") if p.is_file() and ".venv" not in p.parts]
    return [ROOT / n for n in names]


FILES = tracked()
THERE = set(FILES) | {parent for p in FILES for parent in p.parents}  # files and directories
MARKDOWN = [p for p in FILES if p.suffix == ".md"]
NAMES = {p.name for p in MARKDOWN}


def headings(path: Path) -> list[str]:
    text = path.read_text(encoding="utf-8")
    text = re.sub(r"```.*?```", "", text, flags=re.S)  # no headings inside code blocks
    return [m.group(1).strip() for m in re.finditer(r"^#+ +(.+)$", text, flags=re.M)]


def slug(heading: str) -> str:
    """GitHub's anchor of a heading."""
    text = re.sub(r"[^\w\- ]", "", heading.lower().replace("`", ""))
    return text.replace(" ", "-")


def cli_text() -> str:
    """The help of the CLI and of each of its verbs, and what ``list`` prints."""
    runner = CliRunner()
    parts = [runner.invoke(cli, ["--help"]).output, runner.invoke(cli, ["list"]).output]
    parts += [runner.invoke(cli, [verb, "--help"]).output for verb in cli.commands]  # type: ignore[attr-defined]
    return "\n".join(parts)


def sources() -> dict[str, str]:
    """Every text the docs' references can be in, by where it is."""
    texts = {str(p.relative_to(ROOT)): p.read_text(encoding="utf-8") for p in MARKDOWN}
    for p in FILES:
        if p.suffix in {".py", ".yaml", ".toml"} and p.parts[len(ROOT.parts)] in {
            "src", "configs", "scripts", "benchmarks",
        }:  # fmt: skip
            texts[str(p.relative_to(ROOT))] = p.read_text(encoding="utf-8")
    texts["servoqp --help (every verb), servoqp list"] = cli_text()
    return texts


SOURCES = sources()


def resolve(name: str, where: str) -> Path | None:
    """A cited file (or a glob of files): from the repository's root, or beside its citer."""
    for base in (ROOT, (ROOT / where).parent):
        if "*" in name:
            found = sorted(p for p in base.glob(name) if p in THERE)
            if found:
                return found[0]
        elif (base / name).resolve() in THERE or (base / name) in THERE:
            return base / name
    return None


@pytest.mark.parametrize("where", sorted(SOURCES))
def test_every_cited_path_and_markdown_file_exists(where):
    text = SOURCES[where]
    missing = [
        p
        for p in PATH.findall(text)
        if p not in HISTORICAL and resolve(p.rstrip("/."), where) is None
    ]
    missing += [n for n in MARKDOWN_FILE.findall(text) if Path(n).name not in NAMES | WRITTEN]
    assert not missing, f"{where} cites what the repository does not have: {sorted(set(missing))}"


@pytest.mark.parametrize("where", sorted(p for p in SOURCES if p.endswith(".md")))
def test_every_markdown_link_and_anchor_resolves(where):
    broken = []
    for target in LINK.findall(SOURCES[where]):
        if re.match(r"^[a-z]+:", target) or any(target.startswith(g) for g in GENERATED):
            continue
        name, _, anchor = target.partition("#")
        path = (ROOT / where) if not name else resolve(name, where)
        if path is None or (
            anchor and path.suffix == ".md" and anchor not in {slug(h) for h in headings(path)}
        ):
            broken.append(target)
    assert not broken, f"{where}: broken links {broken}"


@pytest.mark.parametrize("where", sorted(SOURCES))
def test_every_cited_section_is_a_heading_of_its_file(where):
    wrong = []
    for name, title in SECTION.findall(SOURCES[where]):
        path = resolve(name, where) or resolve(f"docs/{name}", where)
        if path is None or not any(h.replace("`", "").startswith(title) for h in headings(path)):
            wrong.append(f'{name}, "{title}"')
    assert not wrong, f"{where} cites sections that are not there: {wrong}"


def test_the_checks_catch_what_they_look_for(tmp_path):
    """Each pattern finds a made-up dangling reference (so that the tests above can fail)."""
    text = 'See NOWHERE.md §1, docs/nowhere.md, [x](docs/qp.md#no-such), docs/qp.md, "Nothing".'
    assert "NOWHERE.md" in MARKDOWN_FILE.findall(text)
    assert "docs/nowhere.md" in PATH.findall(text)
    assert ("docs/qp.md", "Nothing") in SECTION.findall(text)
    assert "docs/qp.md#no-such" in LINK.findall(text)
    assert slug("Detour: round an obstacle in the way") == "detour-round-an-obstacle-in-the-way"


def test_the_license_file_is_the_one_the_package_declares():
    import tomllib

    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert project["license"] == "BSD-3-Clause"
    assert project["license-files"] == ["LICENSE"]
    assert (ROOT / "LICENSE").read_text().startswith("BSD 3-Clause License")
    readme = " ".join((ROOT / "README.md").read_text().split())
    assert "## Citing" in readme
    assert (
        "Two multi-sensor-based control strategies for driving a robot amidst obstacles" in readme
    )


@pytest.mark.parametrize("where", sorted(p for p in SOURCES if p.endswith(".md")))
def test_no_table_is_broken_by_a_blank_line(where):
    """A row after a blank line starts a new table only with its header's separator below."""
    lines = re.sub(r"```.*?```", "", SOURCES[where], flags=re.S).splitlines()
    orphans = [
        i + 1
        for i, line in enumerate(lines)
        if line.startswith("|")
        and (i == 0 or not lines[i - 1].strip())
        and not (i + 1 < len(lines) and re.match(r"^\|[\s:|-]+\|\s*$", lines[i + 1]))
    ]
    assert not orphans, f"{where}: table rows cut off from their table at lines {orphans}"
