"""The progress display: a bar on a terminal, plain lines under a pipe or in CI."""

from __future__ import annotations

import io

from servoqp.progress import LineProgress, on_terminal, progress_bar
from test_run_outputs import servoqp

from paper_runs import CONFIGS


class Terminal(io.StringIO):
    def isatty(self):
        return True


def test_a_line_each_quarter_and_no_carriage_return():
    out = io.StringIO()
    bar = LineProgress(1000, "scene", "step", stream=out)
    for _ in range(10):
        bar.update(100)
    lines = out.getvalue().splitlines()
    assert [line.split(" (")[0] for line in lines] == [
        "scene: 30 %", "scene: 50 %", "scene: 80 %", "scene: 100 %",
    ]  # fmt: skip
    assert "\r" not in out.getvalue()
    assert lines[-1].startswith("scene: 100 % (1000/1000 steps, ")


def test_a_campaign_line_ends_with_the_rates():
    out = io.StringIO()
    bar = LineProgress(4, "clutter", "run", stream=out)
    bar.set_postfix_str("hqp 1/1")
    bar.update(1)
    assert out.getvalue().strip().endswith("hqp 1/1")


def test_where_the_bar_goes(monkeypatch):
    monkeypatch.delenv("CI", raising=False)
    assert on_terminal(Terminal())
    assert not on_terminal(io.StringIO())
    monkeypatch.setenv("CI", "true")
    assert not on_terminal(Terminal())
    assert isinstance(progress_bar(10, "x", "step"), LineProgress)  # stderr under pytest, or CI
    silent = progress_bar(10, "x", "step", enabled=False)
    silent.update(10)
    assert silent.total == 0


def test_a_run_under_a_pipe_writes_lines_not_a_bar(tmp_path):
    result = servoqp("run", CONFIGS / "paper_method1.yaml", "--out", tmp_path / "out",
                     "--no-figures")  # fmt: skip
    assert result.returncode == 0, result.stderr
    assert "\r" not in result.stderr
    progress = [line for line in result.stderr.splitlines() if " % (" in line]
    assert len(progress) == 4
    assert progress[-1].startswith("paper_method1: 100 % (7000/7000 steps")
    assert not [line for line in result.stderr.splitlines() if not line.strip()]  # no blank
