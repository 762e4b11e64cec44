"""Campaigns: scenes drawn from their own seeds, rows committed as runs finish, a kill resumed
with nothing lost or repeated, the same rows on a process pool, Dask and Ray, reproducers that
replay, and success judged by the definition of docs/campaigns.md."""

from __future__ import annotations

import itertools
import json
import math
import os
import re
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from servoqp.campaigns.campaign import WINDOW, plan, run_campaign, schedule, wilson
from servoqp.campaigns.runs import evaluate, sign_changes_per_second
from servoqp.campaigns.scenes import SceneSampler, passable
from servoqp.campaigns.spec import CampaignSpec, SuccessConfig, load_campaign
from servoqp.campaigns.store import CampaignStore, without_paths
from servoqp.config.loader import scenario_from_mapping
from servoqp.exceptions import ConfigError
from servoqp.sim.scenario import build_scenario

ROOT = Path(__file__).resolve().parents[1]

TINY = {
    "name": "tiny",
    "base": str(ROOT / "configs" / "paper_method2.yaml"),
    "seed": 3,
    "scenes": 2,
    "distribution": {
        "target_distance": [4.0, 5.0],
        "heading_deg": [-20.0, 20.0],
        "obstacles": {"count": [1, 2], "radius": [0.1, 0.2], "lateral": [-0.3, 0.3]},
    },
    # short runs: the campaigns' machinery is what is tested here, not the laws
    "success": {"budget_s": 10.0, "budget_per_m_s": 2.0},
    "controllers": {"hqp": {"law": "hqp"}, "law15": {"law": "law15"}},
    "obstacle_free": False,
}


def write(tmp_path: Path, **changes) -> Path:
    data = json.loads(json.dumps(TINY)) | changes
    file = tmp_path / "campaign.yaml"
    file.write_text(yaml.safe_dump(data, sort_keys=False))  # the levels in their order
    return file


def stored(spec_file: Path, out: Path) -> list[dict]:
    """The rows of the campaign of ``spec_file`` in ``out``'s store (closed again)."""
    spec, base = load_campaign(spec_file)
    store = CampaignStore(out / "campaign.sqlite", SceneSampler(spec, base).digest())
    try:
        return store.rows()
    finally:
        store.close()


def comparable(rows):
    return [{k: v for k, v in row.items() if k != "wall_time"} for row in rows]


def servoqp(*args, **kwargs):
    return subprocess.run(
        [sys.executable, "-m", "servoqp", *map(str, args)], capture_output=True, text=True,
        check=False, timeout=300, **kwargs,
    )  # fmt: skip


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The tiny campaign on one process: its rows."""
    tmp = tmp_path_factory.mktemp("reference")
    spec, base = load_campaign(write(tmp))
    store = run_campaign(spec, base, tmp / "out", workers=1, quiet=True)
    rows = store.rows()
    store.close()
    return rows


def test_a_spec_names_its_mistakes(tmp_path):
    with pytest.raises(
        ConfigError,
        match=r"distribution\.obstacles: count: \[low, high\] with low <= high, got \[4, 1\]",
    ):
        load_campaign(write(tmp_path, distribution={"obstacles": {"count": [4, 1]}}))
    with pytest.raises(ConfigError, match=r"controllers\.hqp: a controller section with its law"):
        load_campaign(write(tmp_path, controllers={"hqp": {"lambda": 0.1}}))
    with pytest.raises(ConfigError, match=r"scenes = 0: Input should be greater than or equal"):
        load_campaign(write(tmp_path, scenes=0))
    spec, base = load_campaign(write(tmp_path, controllers={"x": {"law": "hqp", "lamda": 1}}))
    with pytest.raises(ConfigError, match=r"controllers\.x: .*controller\.lamda: unknown key"):
        plan(spec, base)


def test_a_controller_mistake_is_said_once_with_the_file_by_campaign_and_check(tmp_path):
    bad = {"hqp": {"law": "hqp"}, "law16": {"law": "law16", "d0": 0.6, "d_minus": 0.9}}
    spec_file = write(tmp_path, controllers=bad)
    said = "controllers.law16: controller: the envelopes need d_minus < d0"
    for args, where in (
        (("campaign", spec_file, "--out", tmp_path / "out", "--quiet"), f"error: {spec_file}: "),
        (("check", spec_file), f"{spec_file}: invalid: "),
    ):
        result = servoqp(*args)
        assert result.returncode == 2, result.stderr
        assert "Traceback" not in result.stderr
        assert f"{where}{said}" in result.stderr, result.stderr
        assert result.stderr.count("controllers.law16") == 1, result.stderr
    assert not (tmp_path / "out").exists()
    result = servoqp("check", write(tmp_path))  # a good one: checked as a campaign, not a scenario
    assert result.returncode == 0, result.stderr
    assert "ok (campaign: 2 scenes x 2 controllers, 4 runs)" in result.stdout


def test_a_million_scenes_are_drawn_as_their_runs_are_taken(tmp_path, monkeypatch):
    """``scenes: 1000000`` drew every scene before the first run (nothing in --out after 120 s).
    Scenes are now drawn as an engine takes their runs: the first runs need the first scenes."""
    drawn = []
    draw = SceneSampler.draw
    monkeypatch.setattr(SceneSampler, "draw", lambda self, i: drawn.append(i) or draw(self, i))
    spec, base = load_campaign(write(tmp_path, scenes=1_000_000, obstacle_free=3))
    runs = schedule(spec, base)
    assert runs.total == 2 * 1_000_000 + 2 * 3  # two controllers, three obstacle-free scenes
    assert len(drawn) == 1 + len(runs.dropped)  # the first scene, its controllers checked
    first = list(itertools.islice(runs, 2 * WINDOW))  # 4 runs a scene while obstacle-free
    assert len({job.scene for job in first}) == 2 * WINDOW // 4
    assert len(drawn) == 2 * WINDOW // 4 + len(runs.dropped)
    rows = []
    store = tmp_path / "out"

    def jobs_seen(todo, workers, address):  # an engine that runs nothing: what is handed to it
        for job in itertools.islice(todo, 5):
            rows.append(job.key)
            yield job.head() | {"success": 0, "reason": "", "status": "completed", "path": []}

    monkeypatch.setitem(
        __import__("servoqp.campaigns.campaign", fromlist=["ENGINE"]).ENGINE, "local", jobs_seen
    )
    drawn.clear()
    run_campaign(spec, base, store, quiet=True).close()
    assert len(rows) == 5
    assert len(drawn) <= 12  # two scenes and the few dropped among them, not a million


@pytest.mark.parametrize(
    ("distribution", "message"),
    [  # each allocated GiB in the passage search (or raised) before it was refused
        (
            {"target_distance": [1e5, 1e5]},
            r"target_distance\[1\] = 100000\.0: Input should be less",
        ),
        ({"target_distance": [900.0, 900.0]}, r"the passage search's grid would hold up to "),
        ({"obstacles": {"lateral": [-1e4, 1e4]}}, r"lateral\[0\] = -10000\.0: Input should be"),
        ({"obstacles": {"lateral": [-400.0, 400.0]}}, r"at most 1e\+07: a smaller scene"),
        (
            {"obstacles": {"radius": [1e300, 1e300]}},
            r"radius\[0\] = 1e\+300: Input should be less",
        ),
        ({"obstacles": {"passage": 100.0}}, r"passage 100 m\); at most 1e\+07"),
    ],
)
def test_a_distribution_the_passage_search_cannot_hold_is_refused_up_front(
    tmp_path, distribution, message
):
    with pytest.raises(ConfigError, match=message):
        load_campaign(write(tmp_path, distribution=distribution))


def test_a_large_scene_without_the_search_is_accepted(tmp_path):
    spec, _ = load_campaign(write(tmp_path, distribution={
        "target_distance": [900.0, 900.0], "obstacles": {"passage": None}}))  # fmt: skip
    assert spec.distribution.passage_cells() == 0


@pytest.mark.parametrize("name", ["a/b", "../up", ".hidden", "x" * 65, "sp ace"])
def test_a_name_that_cannot_be_a_file_name_is_refused_up_front(tmp_path, name):
    """A controller or fault level named with '/' ran every scene, then failed writing its
    reproducer (exit 2, no report)."""
    controllers = {name: {"law": "hqp"}}
    with pytest.raises(ConfigError, match=r"a name of letters, digits, '_', '-' and '\.'"):
        load_campaign(write(tmp_path, controllers=controllers))
    with pytest.raises(ConfigError, match=r"fault_levels\..*: a name of letters"):
        load_campaign(write(tmp_path, fault_levels={name: {}}))


@pytest.mark.parametrize("key", ["scenes", "controllers"])
def test_a_key_given_twice_is_refused_naming_both_lines(tmp_path, key):
    """YAML keeps the last of two equal keys; a campaign refuses them (the base scenario too)."""
    file = write(tmp_path)
    lines = file.read_text(encoding="utf-8").splitlines()
    at = next(i for i, line in enumerate(lines) if line.startswith(f"{key}:"))
    block = [lines[at], *itertools.takewhile(lambda line: line.startswith(" "), lines[at + 1 :])]
    file.write_text("\n".join([*lines, *block]) + "\n", encoding="utf-8")
    with pytest.raises(
        ConfigError,
        match=rf"the key '{key}' appears twice in one mapping, at line {at + 1}, column 1 and at "
        rf"line {len(lines) + 1}, column 1",
    ):
        load_campaign(file)


def test_each_scene_is_its_own_seed_and_keeps_its_clearances(tmp_path):
    spec, base = load_campaign(write(tmp_path, scenes=40, distribution={
        "obstacles": {"count": [3, 5], "radius": [0.1, 0.4]}}))  # fmt: skip
    sampler = SceneSampler(spec, base)
    scenes = [sampler.draw(i) for i in range(40)]
    assert sampler.draw(17) == scenes[17]  # drawn again, alone: the same
    fewer = SceneSampler(spec.model_copy(update={"scenes": 3}), base)
    assert fewer.draw(2) == scenes[2]  # the number of scenes changes nothing
    o = spec.distribution.obstacles
    for scene in scenes:
        target = np.array(scene.mapping["scene"]["target"]["center"])
        circles = [
            (np.array(c["center"]), c["radius"]) for c in scene.mapping["scene"]["obstacles"]
        ]
        for i, (centre, r) in enumerate(circles):
            assert np.linalg.norm(centre) >= r + sampler.base_radius + o.start_clearance - 1e-6
            assert np.linalg.norm(centre - target) >= r + o.target_clearance - 1e-6
            for other, s in circles[:i]:
                assert np.linalg.norm(centre - other) >= r + s + o.gap - 1e-6
        assert 6.0 <= scene.distance <= 14.0
        assert scene.mapping["simulation"]["duration"] >= spec.success.budget(scene.distance)
    assert len({s.obstacles for s in scenes}) > 1


def log_of(t, x, v, omega, error, visible=None):
    n = len(t)
    return {
        "t": t, "x": x, "y": np.zeros(n), "v_cmd": v, "omega_cmd": omega,
        "feature_error": error, "visible": np.ones(n) if visible is None else visible,
        "clearance": np.full(n, 0.3), "d": np.full(n, 0.8),
    }  # fmt: skip


def test_success_and_each_reason_of_failure():
    """The definition, on logs made for it: converged; stuck; chattering; lost; not converged."""
    dt, success = 0.01, SuccessConfig(feature_error=0.05)
    t = np.arange(0.0, 60.0, dt)
    smooth = np.exp(-0.1 * t)
    x = 3.0 * (1.0 - smooth)
    good = evaluate(log_of(t, x, 0.3 * smooth, 0.0 * t, smooth * 0.5), "completed", dt, success)
    assert good["success"] == 1
    assert good["time_to_converge"] == pytest.approx(-10.0 * math.log(0.1), abs=0.02)
    assert good["chatter_per_s"] == 0.0
    held = np.where(t < 30.0, x, x[int(30 / dt)])  # the base stops at 30 s, far from the goal
    stuck = evaluate(log_of(t, held, 0 * t, 0 * t, 0.3 + 0 * t), "completed", dt, success)
    assert stuck["reason"] == "stuck"
    sign = np.where(np.arange(len(t)) % 2 == 0, 0.05, -0.05)  # v changes sign at every step
    chatter = evaluate(log_of(t, x, sign, 0 * t, smooth * 0.5), "completed", dt, success)
    assert chatter["reason"] == "chattering"
    assert chatter["chatter_per_s"] == pytest.approx(100.0, rel=0.01)
    lost = evaluate(log_of(t, x, 0.3 * smooth, 0 * t, smooth * 0.5, visible=(t < 50).astype(float)),
                    "completed", dt, success)  # fmt: skip
    assert lost["reason"] == "target_lost"
    slow = evaluate(log_of(t, x, 0.3 * smooth, 0 * t, 0.2 + 0 * t), "completed", dt, success)
    assert slow["reason"] == "not_converged"
    crash = evaluate(log_of(t, x, 0.3 * smooth, 0 * t, smooth), "collided", dt, success)
    assert crash["reason"] == "collided"
    assert sign_changes_per_second(np.full(100, 1e-4) * (-1) ** np.arange(100), dt) == 0.0


def test_the_wilson_interval():
    low, high = wilson(95, 100)
    assert (round(low, 4), round(high, 4)) == (0.8882, 0.9785)  # the textbook's numbers
    assert wilson(0, 10)[0] == 0.0
    assert math.isnan(wilson(0, 0)[0])


def test_a_process_pool_gives_the_rows_of_one_process(reference, tmp_path):
    spec, base = load_campaign(write(tmp_path))
    store = run_campaign(spec, base, tmp_path / "out", workers=2, quiet=True)
    assert comparable(store.rows()) == comparable(reference)
    assert len(reference) == 4
    assert all(r["status"] == "completed" for r in reference)


def test_a_killed_campaign_resumes_with_nothing_lost_or_repeated(reference, tmp_path):
    spec_file = write(tmp_path)
    out = tmp_path / "out"
    process = subprocess.Popen(
        [sys.executable, "-m", "servoqp", "campaign", str(spec_file), "--out", str(out),
         "--workers", "1", "--quiet"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE,
    )  # fmt: skip
    db = out / "campaign.sqlite"
    deadline = time.monotonic() + 120.0
    while time.monotonic() < deadline:
        if db.exists():
            try:
                with sqlite3.connect(db) as connection:
                    if connection.execute("SELECT COUNT(*) FROM runs").fetchone()[0] >= 2:
                        break
            except sqlite3.OperationalError:  # the file is there, its table not yet
                pass
        time.sleep(0.05)
    process.send_signal(signal.SIGKILL)
    process.wait(timeout=30)
    with sqlite3.connect(db) as connection:
        written = connection.execute("SELECT COUNT(*) FROM runs").fetchone()[0]
    assert 2 <= written < 4  # killed in the middle
    again = servoqp("campaign", spec_file, "--out", out)
    assert again.returncode == 2
    assert "holds a campaign already: --resume" in again.stderr
    resumed = servoqp("campaign", spec_file, "--out", out, "--resume", "--quiet", "--workers", "1")
    assert resumed.returncode == 0, resumed.stderr
    spec, base = load_campaign(spec_file)
    store = CampaignStore(db, SceneSampler(spec, base).digest())
    assert comparable(store.rows()) == comparable(reference)  # in key order, once each
    busy = servoqp("campaign", spec_file, "--out", out, "--resume")  # while this holds it
    assert busy.returncode == 2
    assert f"is in use by another campaign (pid {os.getpid()})" in busy.stderr
    store.close()
    changed = write(tmp_path, seed=4)
    other = servoqp("campaign", changed, "--out", out, "--resume")
    assert other.returncode == 2
    assert "holds another campaign" in other.stderr


@pytest.mark.parametrize(
    ("kind", "message"),
    [
        ("truncated", "is not a campaign store SQLite can read"),
        ("text", "is not a campaign store SQLite can read"),
        ("directory", "is a directory, not a campaign store"),
        ("foreign", "is an SQLite file of something else (its tables: photos)"),
        ("layout", "holds runs of another layout (2 columns)"),
    ],
)
def test_a_bad_store_is_refused_in_one_line(reference, tmp_path, kind, message):
    """A store that is not one (it raised a traceback): one line naming it and what to do."""
    spec_file = write(tmp_path)
    out = tmp_path / "out"
    out.mkdir()
    db = out / "campaign.sqlite"
    if kind == "truncated":  # a store of the campaign's rows, cut short
        spec, base = load_campaign(spec_file)
        good = CampaignStore(tmp_path / "good.sqlite", SceneSampler(spec, base).digest())
        for row in reference:
            good.add(row)
        good.close()
        db.write_bytes((tmp_path / "good.sqlite").read_bytes()[:1500])
    elif kind == "text":
        db.write_text("not a database at all\n" * 100)
    elif kind == "directory":
        db.mkdir()
    else:
        with sqlite3.connect(db) as connection:
            table = "photos (name TEXT)" if kind == "foreign" else "runs (scene, controller)"
            connection.execute(f"CREATE TABLE {table}")
            if kind == "layout":
                connection.execute("CREATE TABLE meta (key, value)")
    result = servoqp("campaign", spec_file, "--out", out, "--resume", "--quiet")
    assert result.returncode == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert message in lines[0]
    assert "move it away or give another --out" in lines[0]
    assert "Traceback" not in result.stderr


@pytest.mark.parametrize(
    ("engine", "address", "message"),
    [
        ("ray", "127.0.0.1:1", "cannot reach the ray cluster (Connection refused"),
        ("dask", "tcp://127.0.0.1:1", "cannot reach the dask cluster (Connection refused"),
        ("ray", "nowhere", "HOST:PORT (ray) or tcp://HOST:PORT (dask)"),
        ("local", "127.0.0.1:1", "for --engine dask or ray"),
    ],
)
def test_an_unreachable_cluster_is_refused_and_leaves_nothing(tmp_path, engine, address, message):
    """Ray hung past 150 s on a wrong address; Dask gave up after 30 s, leaving an empty store
    that blocked a rerun. Refused in one line, before anything is written."""
    out = tmp_path / "out"
    result = servoqp("campaign", write(tmp_path), "--out", out, "--engine", engine,
                     "--address", address, "--quiet")  # fmt: skip
    assert result.returncode == 2, result.stderr
    assert message in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1
    assert not out.exists()


def test_the_digest_holds_the_base_scenario_and_the_robot_files(tmp_path):
    """--resume digested the campaign's text only: after the base was edited (v 0.9 to 0.1, dt
    0.01 to 0.02) it mixed old and new rows. The digest now holds the base as resolved and the
    robot's description files: an edit of either makes a resume refused (holds another)."""
    base = tmp_path / "base.yaml"
    original = (ROOT / "configs" / "paper_method2.yaml").read_text()
    base.write_text(original)
    spec, where = load_campaign(write(tmp_path, base=str(base)))
    first = SceneSampler(spec, where).digest()
    assert SceneSampler(spec, where).digest() == first  # the same base: the same campaign
    for old, new in (("v: 0.9", "v: 0.1"), ("dt: 0.01", "dt: 0.02")):
        assert old in original
        base.write_text(original.replace(old, new, 1))
        assert SceneSampler(spec, where).digest() != first, new
    base.write_text(original)
    files = SceneSampler(spec, where).robot_files()
    assert any(f.suffix == ".urdf" for f in files), files
    urdf = tmp_path / "robot.urdf"  # a copy of the robot's URDF, named by a planar config
    source = next(f for f in files if f.suffix == ".urdf")
    urdf.write_text(source.read_text())
    planar = tmp_path / "planar.yaml"
    planar_source = next(f for f in files if f.suffix == ".yaml")
    planar.write_text(planar_source.read_text().replace(source.name, str(urdf)))
    assert str(urdf) in planar.read_text()
    data = yaml.safe_load(original)
    data.setdefault("robot", {})["planar_config"] = str(planar)
    base.write_text(yaml.safe_dump(data))
    copied = SceneSampler(spec, where).digest()
    assert urdf in SceneSampler(spec, where).robot_files()
    urdf.write_text(source.read_text().replace("<robot", "<!-- edited -->\n<robot", 1))
    assert SceneSampler(spec, where).digest() != copied  # the same base text, another URDF


def test_workers_are_bounded_by_the_cores(tmp_path):
    """--workers 100000 forked over 3,000 processes on a 2-core machine: refused up front."""
    cores = os.cpu_count() or 1
    out = tmp_path / "out"
    result = servoqp("campaign", write(tmp_path), "--out", out, "--workers", cores + 1)
    assert result.returncode == 2, result.stderr
    assert f"--workers {cores + 1}: 1 to {cores}, the machine's {cores} cores" in result.stderr
    assert "(a local process pool: more processes than cores" in result.stderr
    assert not out.exists()
    dask = servoqp("campaign", write(tmp_path), "--out", out, "--workers", cores + 1,
                   "--engine", "dask")  # fmt: skip
    assert dask.returncode == 2
    assert "(a local dask cluster: more processes than cores" in dask.stderr


def test_dask_gives_the_rows_of_one_process(reference, tmp_path):
    pytest.importorskip("distributed")
    from distributed import LocalCluster

    spec, base = load_campaign(write(tmp_path))
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster:  # fmt: skip
        store = run_campaign(spec, base, tmp_path / "out", engine="dask",
                             address=cluster.scheduler_address, quiet=True)  # fmt: skip
        assert comparable(store.rows()) == comparable(reference)


def test_ray_gives_the_rows_of_one_process(reference, tmp_path):
    pytest.importorskip("ray")
    spec, base = load_campaign(write(tmp_path))
    store = run_campaign(spec, base, tmp_path / "out", engine="ray", workers=2, quiet=True)
    assert comparable(store.rows()) == comparable(reference)


def test_the_report_and_a_reproducer_that_replays_the_numbers(tmp_path):
    """A threshold no run meets: every run fails (not_converged) and has its reproducer."""
    spec_file = write(tmp_path, scenes=1, success={"feature_error": 1e-6, "budget_s": 20.0,
                                                    "budget_per_m_s": 2.0})  # fmt: skip
    out = tmp_path / "out"
    result = servoqp("campaign", spec_file, "--out", out, "--quiet", "--workers", "2")
    assert result.returncode == 0, result.stderr
    report = (out / "report.md").read_text()
    assert "| hqp | 0/1 (0.0 %) |" in report
    assert "not_converged 1" in report
    for figure in ("success", "min_clearance", "time_to_converge", "path_length", "gallery"):
        assert (out / "figures" / f"{figure}.png").stat().st_size > 1000
    rows = {r["controller"]: r for r in stored(spec_file, out)}
    reproducer = out / "reproducers" / "scene00000-law15.yaml"
    replay = servoqp("run", reproducer, "--out", tmp_path / "replay", "--quiet", "--no-figures")
    assert replay.returncode == 0, replay.stderr
    metrics = json.loads((tmp_path / "replay" / "summary.json").read_text())["metrics"]
    assert metrics["final_feature_error"] == rows["law15"]["final_error"]
    assert metrics["min_clearance"] == rows["law15"]["min_clearance"]
    assert without_paths([rows["law15"]])[0]["reason"] == "not_converged"
    # the figures read as counts and plans: whole runs on a histogram's axis (one run each
    # here, where the axis would count in fifths), the gallery's scene filling its panel
    import matplotlib.pyplot as plt

    from servoqp.campaigns.report import _gallery_figure, _histogram_figure

    by_controller = {name: [rows[name]] for name in rows}
    histogram = _histogram_figure(list(rows), by_controller, "path_length", "path length, m")
    ticks = histogram.axes[0].get_yticks()
    assert len(ticks) >= 2
    assert np.all(ticks == np.round(ticks))
    spec, base = load_campaign(spec_file)
    jobs = {job.key: job for job in plan(spec, base, scenes=1)[0]}
    gallery = _gallery_figure(list(rows.values()), jobs)
    for ax in gallery.axes:
        low, high = ax.get_ylim()
        assert ax.dataLim.height > 0.6 * (high - low)  # no empty band above or below
    plt.close("all")


@pytest.mark.parametrize(
    "name",
    ["clutter", "clutter_faults", "clutter_hard", "clutter_tall", "tiago_clutter",
     "pioneer_clutter"],
)  # fmt: skip
def test_the_bundled_campaigns_are_valid(name):
    spec, base = load_campaign(name)  # by name, as a user would
    assert isinstance(spec, CampaignSpec)
    first = plan(spec, base, scenes=1).jobs
    assert {job.controller for job in first} == set(spec.controllers)
    assert {job.fault_level for job in first} == set(spec.fault_levels)


def test_fault_levels_each_run_every_scene_and_the_report_has_their_table(tmp_path):
    levels = {"none": {}, "frames": {"sensors": {"camera": {"dropout": 0.2}}}}
    spec_file = write(tmp_path, scenes=1, controllers={"hqp": {"law": "hqp"}}, fault_levels=levels)
    out = tmp_path / "out"
    result = servoqp("campaign", spec_file, "--out", out, "--quiet", "--workers", "2")
    assert result.returncode == 0, result.stderr
    rows = {r["fault_level"]: r for r in stored(spec_file, out)}
    assert set(rows) == {"none", "frames"}
    assert rows["none"]["fault_fraction"] == 0.0
    assert abs(rows["frames"]["fault_fraction"] - 0.2) < 0.05
    assert math.isfinite(rows["frames"]["final_error"])  # judged on the measured steps
    report = (out / "report.md").read_text()
    table = report.split("## Success by fault level")[1]
    assert "| controller | `none` | `frames` |" in table
    none, frames = (
        f"{rows[level]['success']}/1 ({100 * rows[level]['success']} %"
        for level in ("none", "frames")
    )
    assert f"| hqp | {none}" in table
    assert f" | {frames}" in table
    with pytest.raises(ConfigError, match=r"fault_levels\.bad: controller: a level sets sensors"):
        load_campaign(write(tmp_path, fault_levels={"bad": {"controller": {}}}))


def test_a_way_through_is_found_or_its_absence_proved():
    """``passable``: a ring of obstacles about the goal closes it; a gap of one wide enough for
    the clearance opens it; a gap narrower than twice the clearance does not."""
    goal, clearance = (0.0, 0.0), 0.6
    ring = [(3.0 * math.cos(a), 3.0 * math.sin(a), 0.3) for a in np.linspace(0, 2 * math.pi, 13)]
    assert not passable(ring[:-1], (6.0, 0.0), goal, clearance)  # 12 circles, 1.55 m apart
    assert passable(ring[:-1], (1.0, 0.0), goal, clearance)  # inside the ring with the goal
    assert passable(ring[1:-1], (6.0, 0.0), goal, clearance)  # one taken away: a 3.1 m gap
    # a ring of touching circles (radius 1 m, 6 m about the goal) with one gap, the only way
    # in: 2 * 0.6 + 0.1 m between the two circles passes, 2 * 0.6 - 0.1 m does not
    for gap, expected in ((1.3, True), (1.1, False)):
        angles = [0.0, 2.0 * math.asin((2.0 + gap) / 12.0)]
        while angles[-1] + 2.0 * math.asin(2.0 / 12.0) < 2.0 * math.pi - 0.05:
            angles.append(angles[-1] + 2.0 * math.asin(2.0 / 12.0))
        walls = [(6.0 * math.cos(a), 6.0 * math.sin(a), 1.0) for a in angles]
        assert passable(walls, (12.0, 0.0), goal, clearance) is expected
    # a closed corridor 3 m wide between two walls of circles (0.25 m, at y = +-1.75 m): a
    # point keeping 0.6 m goes along y in [-0.9, 0.9]; a board hung from the upper wall down
    # to y_low leaves it y <= y_low - 0.6, a way where y_low - 0.6 > -0.9
    corridor = [(x, y, 0.25) for x in np.arange(-6.0, 6.5, 0.5) for y in (-1.75, 1.75)]
    corridor += [(x, y, 0.25) for x in (-6.0, 6.0) for y in np.arange(-1.25, 1.5, 0.5)]
    assert passable(corridor, (-5.0, 0.0), (5.0, 0.0), clearance)
    for y_low, expected in ((0.0, True), (-0.5, False)):
        board = (0.0, 0.5 * (1.5 + y_low), 0.4, 0.5 * (1.5 - y_low), 0.0)  # x, y, half sides
        assert passable(corridor, (-5.0, -0.8), (5.0, -0.8), clearance, [board]) is expected
        turned = (0.0, 0.5 * (1.5 + y_low), 0.5 * (1.5 - y_low), 0.4, math.pi / 2)  # the same
        assert passable(corridor, (-5.0, -0.8), (5.0, -0.8), clearance, [turned]) is expected


def test_impassable_scenes_are_dropped_counted_and_the_next_drawn(tmp_path):
    spec, base = load_campaign(write(tmp_path, scenes=6, distribution={
        "target_distance": [4.0, 5.0], "heading_deg": [-20.0, 20.0],
        "obstacles": {"count": [5, 5], "radius": [0.4, 0.4], "lateral": [-0.8, 0.8],
                      "gap": 0.0, "passage": 1.0}}))  # fmt: skip
    sampler = SceneSampler(spec, base)
    kept, dropped = sampler.scenes()
    assert len(kept) == 6
    assert dropped  # some drawn walls close the way
    assert sorted([s.index for s in kept] + dropped) == list(range(6 + len(dropped)))
    assert all(s.passable for s in kept)
    assert not any(sampler.draw(i).passable for i in dropped)
    runs, also_dropped = plan(spec, base)
    assert also_dropped == dropped
    assert {j.scene for j in runs} == {s.index for s in kept}
    every = SceneSampler(
        spec.model_copy(update={"distribution": spec.distribution.model_copy(update={
            "obstacles": spec.distribution.obstacles.model_copy(update={"passage": None})})}),
        base,
    )  # fmt: skip
    assert every.scenes()[1] == []
    closed = spec.distribution.obstacles.model_copy(update={"passage": 30.0})
    walled = SceneSampler(
        spec.model_copy(update={"distribution": spec.distribution.model_copy(
            update={"obstacles": closed})}), base,
    )  # fmt: skip
    with pytest.raises(ConfigError, match="no way through"):
        walled.scenes()


def test_a_part_of_a_campaign_runs_and_the_rest_follows_into_the_same_store(tmp_path):
    spec_file = write(tmp_path, scenes=2, obstacle_free=1)
    spec, base = load_campaign(spec_file)
    runs = plan(spec, base).jobs
    assert sorted((j.scene, j.controller, j.obstacle_free) for j in runs) == sorted(
        [(s, c, False) for s in (0, 1) for c in ("hqp", "law15")]
        + [(0, c, True) for c in ("hqp", "law15")]
    )  # the first scene only without its obstacles
    out = tmp_path / "out"
    first = servoqp("campaign", spec_file, "--out", out, "--quiet", "--controllers", "law15",
                    "--scenes", "1")  # fmt: skip
    assert first.returncode == 0, first.stderr
    second = servoqp("campaign", spec_file, "--out", out, "--quiet", "--resume",
                     "--controllers", "hqp")  # fmt: skip
    assert second.returncode == 0, second.stderr
    with sqlite3.connect(out / "campaign.sqlite") as db:
        keys = sorted(db.execute("SELECT scene, controller, obstacle_free FROM runs"))
    assert keys == [(0, "hqp", 0), (0, "hqp", 1), (0, "law15", 0), (0, "law15", 1),
                    (1, "hqp", 0)]  # fmt: skip
    report = (out / "report.md").read_text()
    assert "On the 1 scenes every controller ran (scenes 0-0), side by side" in report
    for bad, message in (
        (["--controllers", "nope"], "--controllers: nope not in the campaign"),
        (["--scenes", "3"], "--scenes 3: the campaign has 1 to 2 scenes"),
    ):
        wrong = servoqp("campaign", spec_file, "--out", out, "--quiet", "--resume", *bad)
        assert wrong.returncode == 2, wrong.stderr
        assert message in wrong.stderr
        assert "Traceback" not in wrong.stderr


def test_a_reader_of_the_store_never_blocks_its_writer(tmp_path, reference):
    """A script that reads the store while the campaign runs (a long read, as a pandas query
    of many rows) must not make a row's commit fail: the store is in WAL mode."""
    from servoqp.campaigns.store import CampaignStore

    store = CampaignStore(tmp_path / "c.sqlite", "digest")
    store.add(reference[0])
    reader = sqlite3.connect(tmp_path / "c.sqlite")
    reader.execute("BEGIN")
    assert reader.execute("SELECT COUNT(*) FROM runs").fetchone()[0] == 1  # a read under way
    start = time.monotonic()
    store.add(reference[1])  # committed while the reader holds its snapshot
    assert time.monotonic() - start < 5.0
    assert reader.execute("SELECT COUNT(*) FROM runs").fetchone()[0] == 1  # its snapshot
    reader.rollback()
    assert reader.execute("SELECT COUNT(*) FROM runs").fetchone()[0] == 2
    reader.close()
    store.close()


def test_the_rates_figure_takes_every_run_succeeding_or_failing(tmp_path):
    """10 of 10 (and 0 of 10): the Wilson interval's end meets the rate up to round-off."""
    from servoqp.campaigns.report import _rates_figure

    rows = {"all": [{"success": 1}] * 10, "none": [{"success": 0}] * 10}
    _rates_figure(["all", "none"], rows, tmp_path / "success.png")
    assert (tmp_path / "success.png").stat().st_size > 1000


@pytest.mark.parametrize("name", ["tiago_clutter", "pioneer_clutter"])
def test_scenes_on_any_robot_of_the_shape_point_its_camera_and_keep_its_footprint_clear(name):
    """TIAGo (its head's pan) and the Pioneer (its pan head): at each drawn start the camera
    looks along +x at the target, the base turned by the drawn heading, and no obstacle is
    nearer the base's origin than the footprint's circle and the start clearance."""
    pytest.importorskip("example_robot_data")
    spec, base = load_campaign(name)
    sampler = SceneSampler(spec, base)
    robot = sampler._scenario.robot
    assert sampler.base_radius == pytest.approx(float(np.max(np.hypot(*robot.footprint.T))))
    o = spec.distribution.obstacles
    for index in range(12):
        scene = sampler.draw(index)
        controller = next(iter(spec.controllers.values()))
        config = scenario_from_mapping(scene.mapping | {"controller": controller}, name)
        built = build_scenario(config, sampler.base_file.parent)
        q0 = built.q0
        pose = built.sensors.camera.pose(q0)
        axis = pose[:3, 2]  # the optical axis (OpenCV's z) of both cameras
        assert axis[0] == pytest.approx(1.0, abs=1e-6)
        heading = math.radians(scene.mapping["initial"]["theta_deg"])
        low, high = spec.distribution.heading_deg
        assert math.radians(low) <= heading <= math.radians(high)
        assert robot.base_pose(q0)[2] == pytest.approx(heading)
        target = np.array(scene.mapping["scene"]["target"]["center"])
        assert target[1] == pytest.approx(pose[1, 3], abs=1e-6)  # straight ahead of it
        assert target[0] - pose[0, 3] == pytest.approx(scene.distance, abs=1e-6)
        for c in scene.mapping["scene"]["obstacles"]:
            clear = np.hypot(*c["center"]) - c["radius"] - sampler.base_radius
            assert clear >= o.start_clearance - 1e-6


def test_headings_beyond_the_camera_joint_are_refused_naming_it(tmp_path):
    pytest.importorskip("example_robot_data")
    data = yaml.safe_load((ROOT / "configs" / "campaigns" / "tiago_clutter.yaml").read_text())
    data["base"] = str(ROOT / "configs" / "tiago_clutter.yaml")
    data["distribution"]["heading_deg"] = [-80.0, 10.0]
    file = tmp_path / "campaign.yaml"
    file.write_text(yaml.safe_dump(data))
    spec, base = load_campaign(file)
    with pytest.raises(
        ConfigError,
        match=r"heading_deg -80 turns head_1_joint to 80.0 deg .* "
        r"limits are \[-75.0, 75.0\] deg: headings within \[-75.0, 75.0\]",
    ):
        SceneSampler(spec, base)


def test_a_robot_without_a_footprint_is_refused(tmp_path):
    """The Pioneer's URDF without its collision elements: no outline to keep clear."""
    urdf = (ROOT / "robot_description" / "pioneer_pan.urdf").read_text()
    bare = tmp_path / "pioneer.urdf"
    bare.write_text(re.sub(r"<collision>.*?</collision>", "", urdf, flags=re.S))
    scenario = yaml.safe_load((ROOT / "configs" / "pioneer_method1.yaml").read_text())
    scenario["robot"]["urdf"] = str(bare)
    (tmp_path / "base.yaml").write_text(yaml.safe_dump(scenario))
    file = write(tmp_path, base="base.yaml", controllers={"method1": {"law": "method1"}})
    spec, base = load_campaign(file)
    with pytest.raises(ConfigError, match=r"has no collision geometry: declare robot\.footprint"):
        SceneSampler(spec, base)


def test_the_drawn_joints_replace_the_base_scenarios_in_either_unit(tmp_path):
    """A base scenario that starts TIAGo's head in radians: the scene says the drawn angle
    once, in degrees (both would be refused as the same joint given twice)."""
    pytest.importorskip("example_robot_data")
    scenario = yaml.safe_load((ROOT / "configs" / "tiago_clutter.yaml").read_text())
    scenario["initial"] = {"x": 1.0, "joints": {"head_1_joint": 0.3}}
    (tmp_path / "base.yaml").write_text(yaml.safe_dump(scenario))
    data = yaml.safe_load((ROOT / "configs" / "campaigns" / "tiago_clutter.yaml").read_text())
    data["base"] = "base.yaml"
    (tmp_path / "campaign.yaml").write_text(yaml.safe_dump(data))
    spec, base = load_campaign(tmp_path / "campaign.yaml")
    scene = SceneSampler(spec, base).draw(0)
    initial = scene.mapping["initial"]
    assert initial["joints"] == {}
    assert initial["x"] == 0.0  # the start at the origin
    heading = initial["theta_deg"]
    assert initial["joints_deg"] == {"head_1_joint": pytest.approx(-heading, abs=1e-6)}


def test_tall_obstacles_and_shelves_are_drawn_clear_of_the_robot_and_every_link_judged(tmp_path):
    """Heights drawn with the circles, and shelves whose board and legs keep start_clearance
    from every link of the robot at the start (a tall obstacle where the arm reaches would be
    in it), the legs the circles' clearances; every link checked in each scene's runs."""
    from servoqp.robot.collision import CollisionGeometry, box, cylinder

    tall = json.loads(json.dumps(TINY))
    tall["distribution"] = {
        "target_distance": [6.0, 10.0],
        "obstacles": {"count": [2, 4], "radius": [0.1, 0.3], "height": [0.3, 1.5],
                      "along": [0.05, 0.8]},
        "overhangs": {"count": [1, 2]},
    }  # fmt: skip
    (tmp_path / "tall.yaml").write_text(yaml.safe_dump(tall))
    spec, base = load_campaign(tmp_path / "tall.yaml")
    assert spec.checks_links()
    assert not load_campaign(write(tmp_path))[0].checks_links()
    sampler = SceneSampler(spec, base)
    geometry = CollisionGeometry.from_robot(sampler._scenario.robot)
    h = spec.distribution.overhangs
    shelves = circles = 0
    for index in range(20):
        drawn = sampler.draw(index).mapping | {"controller": {"law": "hqp"}}
        assert drawn["simulation"]["link_collisions"] is True
        obstacles = drawn["scene"]["obstacles"]
        built = build_scenario(scenario_from_mapping(drawn, "tall.yaml"), ROOT / "configs")
        solids = []
        for o in obstacles:
            if o["type"] == "box":
                shelves += 1
                assert h.height[0] <= o["center"][2] - 0.5 * h.thickness <= h.height[1]
                solids.append(box("board", o["center"], o["size"], math.radians(o["yaw_deg"])))
            else:
                circles += o["radius"] > h.leg_radius
                assert 0.3 <= o["height"] <= 1.5 or o["radius"] == h.leg_radius
                solids.append(cylinder("circle", o["center"], o["radius"], 0.0, o["height"]))
        near = geometry.with_obstacles(solids, self_collision=False)
        assert near.proximities(built.q0, 1.0).closest()[1] >= 0.5 - 1e-9
        assert built.links is not None  # every link against every obstacle, in the scenario
        assert len(built.links.pairs) == geometry.robot_objects * len(obstacles)
    assert shelves >= 20
    assert circles >= 40


def test_a_campaigns_sensors_are_merged_over_its_bases(tmp_path):
    """``sensors`` in a campaign: merged key by key into the base scenario's for every scene (the
    base's other laser keys kept); a wrong key is refused, saying it came from the campaign."""
    spec, base = load_campaign(write(tmp_path, sensors={"laser": {"band_m": [0.35, 0.55]}}))
    drawn = SceneSampler(spec, base).draw(0).mapping
    assert drawn["sensors"]["laser"]["band_m"] == [0.35, 0.55]
    assert drawn["sensors"]["laser"]["max_range"] == 10.0  # paper_method2.yaml's, kept
    spec, base = load_campaign(write(tmp_path, sensors={"laser": {"band": [0.35, 0.55]}}))
    with pytest.raises(ConfigError, match=r"sensors \(merged into paper_method2\.yaml\): .*band"):
        SceneSampler(spec, base)
