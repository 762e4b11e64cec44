"""The 3-D viewer: the robot drawn where the model puts it, the HTML file rendered by a real
browser (headless Chromium), ``run --viewer`` and ``show``.

The browser test needs Debian's ``chromium`` (``.ci/run`` installs it); where it cannot be found
the test is skipped with a message saying so.
"""

from __future__ import annotations

import json
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import yaml
from PIL import Image

from servoqp.runs.runner import load, run_scenario
from servoqp.sim.summary import envelopes
from servoqp.viz.meshcat_scene import ROOT, open_visualizer, robot_visual
from servoqp.viz.viewer import VIEWER_FILE, scene_viewer
from test_run_outputs import servoqp

from paper_runs import CONFIGS

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


@pytest.fixture(scope="module")
def vis():
    visualizer = open_visualizer()
    yield visualizer
    visualizer.window.server_proc.kill()


def short(tmp_path, name, duration):
    data = yaml.safe_load((CONFIGS / f"{name}.yaml").read_text())
    data["simulation"]["duration"] = duration
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.mark.parametrize("name", ["paper_method2", "panda_camera"])
def test_the_drawn_robot_is_the_controlled_model(name):
    """Every frame of the viewer's model sits where the controlled model puts it."""
    scenario = load(CONFIGS / f"{name}.yaml")
    robot = scenario.robot
    visual = robot_visual(robot, getattr(scenario, "package_dirs", ()))
    data = visual.model.createData()
    rng = np.random.default_rng(7)
    assert len(visual.visual_model.geometryObjects) > 3
    for _ in range(5):
        q = scenario.q0 + (rng.normal(0, 0.2, len(scenario.q0)) if name == "paper_method2" else 0)
        pin.framesForwardKinematics(visual.model, data, q)
        checked = 0
        for frame in robot.model.frames:
            if not visual.model.existFrame(frame.name):
                continue
            expected = robot.frame_placement(q, frame.name)
            actual = data.oMf[visual.model.getFrameId(frame.name)]
            np.testing.assert_allclose(actual.homogeneous, expected.homogeneous, atol=1e-12)
            checked += 1
        assert checked >= 5


def test_the_animation_follows_the_run(vis, tmp_path):
    """Frame k shows state k (sampled): the camera frustum at the camera pose, the robot's
    bodies where Pinocchio places them."""
    scenario = load(short(tmp_path, "paper_method2", 4.0))
    states = run_scenario(scenario).result.states
    viewer = scene_viewer(vis, scenario, states, envelopes(scenario))
    replay = viewer.animate(states, scenario.params.dt)
    assert len(states) == 401  # 400 steps and the state after the last
    assert replay.frames == 135  # one in 3 (30 frames/s): 0, 3, ..., 399, and the last
    assert replay.indices[-1] == 400
    assert replay.fps == pytest.approx(100 / 3)
    clips = {"/".join(path.entries): clip for path, clip in replay.animation.clips.items()}
    camera = clips[f"meshcat/{ROOT}/camera"].tracks["position"]
    for frame, index in enumerate(replay.indices):
        assert camera.frames[frame] == frame
        np.testing.assert_allclose(
            camera.values[frame], scenario.shape.camera_pose(states[index])[:3, 3], atol=1e-12
        )
    visual = viewer.visual
    data = visual.model.createData()
    geometry_data = pin.GeometryData(visual.visual_model)
    bodies = [c for p, c in clips.items() if p.startswith(f"meshcat/{ROOT}/robot/visuals/")]
    assert len(bodies) == len(visual.visual_model.geometryObjects)
    frame = 100
    pin.forwardKinematics(visual.model, data, states[replay.indices[frame]])
    pin.updateGeometryPlacements(visual.model, data, visual.visual_model, geometry_data)
    for index, geometry in enumerate(visual.visual_model.geometryObjects):
        track = clips[f"meshcat/{ROOT}/robot/visuals/{geometry.name}"].tracks["position"]
        expected = geometry_data.oMg[index].translation
        np.testing.assert_allclose(track.values[frame], expected, atol=1e-12)
    html = vis.static_html()
    assert "MeshCat.Viewer" in html
    assert html.count("handle_command_bytearray") > 20  # robot, scene, animation


@pytest.mark.skipif(CHROMIUM is None, reason="chromium is not installed (.ci/run installs it)")
def test_headless_chromium_draws_the_html_viewer(tmp_path):
    """The self-contained HTML opens without a server and draws the scene (not a blank canvas).

    The same page with an empty scene is the reference: the run's page must differ from it on a
    large part of the canvas (the robot, the obstacle and its envelopes, the target, the trails).
    """
    config = short(tmp_path, "paper_method2", 10.0)
    result = servoqp("run", config, "--out", tmp_path / "run", "--viewer", "html", "--quiet",
                     "--no-figures")  # fmt: skip
    assert result.returncode == 0, result.stderr
    page = tmp_path / "run" / VIEWER_FILE
    assert f"3-D viewer: {page}" in result.stdout
    text = page.read_text(encoding="utf-8")
    assert "<script src=" not in text  # self-contained: the viewer's JavaScript is inline
    empty_vis = open_visualizer()
    try:
        empty = tmp_path / "empty.html"
        empty.write_text(empty_vis.static_html(), encoding="utf-8")
    finally:
        empty_vis.window.server_proc.kill()
    drawn = screenshot(page, tmp_path / "run.png", tmp_path)
    reference = screenshot(empty, tmp_path / "empty.png", tmp_path)
    assert drawn.shape == reference.shape == (600, 800, 3)
    assert reference.std() > 5  # WebGL worked: the background gradient and the grid
    changed = np.any(np.abs(drawn.astype(int) - reference.astype(int)) > 30, axis=2)
    assert changed.mean() > 0.01, f"only {changed.mean():.2%} of the canvas changed"


def screenshot(page, png, tmp_path):
    profile = tmp_path / f"profile-{png.stem}"
    command = [
        CHROMIUM, "--headless", "--no-sandbox", "--enable-unsafe-swiftshader",
        "--use-angle=swiftshader", "--disable-background-networking", "--no-first-run",
        "--disable-component-update", f"--user-data-dir={profile}", "--window-size=800,600",
        "--virtual-time-budget=5000", f"--screenshot={png}", page.as_uri(),
    ]  # fmt: skip
    subprocess.run(command, capture_output=True, timeout=120, check=False)
    assert png.is_file(), "chromium wrote no screenshot"
    return np.asarray(Image.open(png).convert("RGB"))


def test_show_replays_a_finished_run_as_html(tmp_path):
    config = short(tmp_path, "panda_camera", 1.0)
    run = servoqp("run", config, "--out", tmp_path / "run", "--quiet", "--no-figures")
    assert run.returncode == 0, run.stderr
    assert not (tmp_path / "run" / VIEWER_FILE).exists()  # outputs.viewer: none by default
    result = servoqp("show", tmp_path / "run", "--html", tmp_path / "replay.html")
    assert result.returncode == 0, result.stderr
    assert "panda_camera: 100 steps written to" in result.stdout
    assert (tmp_path / "replay.html").stat().st_size > 100_000


def test_show_refuses_a_directory_that_is_not_a_run(tmp_path):
    result = servoqp("show", tmp_path)
    assert result.returncode == 2
    assert "not the output directory of a finished run" in result.stderr
    assert "Traceback" not in result.stderr


def test_run_with_the_live_viewer_prints_its_address_and_ends(tmp_path):
    """Without a terminal it neither waits for a browser nor for Ctrl-C, and stops its server."""
    config = short(tmp_path, "paper_method2", 2.0)
    result = servoqp("run", config, "--out", tmp_path / "run", "--viewer", "meshcat", "--quiet",
                     "--no-figures")  # fmt: skip
    assert result.returncode == 0, result.stderr
    assert "meshcat viewer: http://127.0.0.1:" in result.stdout
    assert (tmp_path / "run" / "summary.json").is_file()


def test_the_live_viewer_can_follow_the_wall_clock(tmp_path):
    """--realtime holds a 1.5 s run back to 1.5 s of wall time (it computes in about 0.1 s)."""
    config = short(tmp_path, "paper_method2", 1.5)
    result = servoqp("run", config, "--out", tmp_path / "run", "--viewer", "meshcat",
                     "--realtime", "--quiet", "--no-figures")  # fmt: skip
    assert result.returncode == 0, result.stderr
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["metrics"]["wall_time_s"] >= 1.35


def test_realtime_needs_the_live_viewer(tmp_path):
    result = servoqp("run", CONFIGS / "paper_method2.yaml", "--realtime", "--out", tmp_path / "r")
    assert result.returncode == 2
    assert "--realtime paces the live viewer" in result.stderr
    assert not (tmp_path / "r").exists()


def test_a_long_run_is_sampled_within_the_frame_budget(vis):
    """120 s at 100 Hz: at most MAX_FRAMES frames, evenly spaced, the last state included."""
    from servoqp.viz.meshcat_scene import MAX_FRAMES

    scenario = load(CONFIGS / "paper_method2.yaml")
    states = np.tile(scenario.q0, (12000, 1))
    replay = scene_viewer(vis, scenario, None, {}).animate(states, 0.01)
    assert replay.frames <= MAX_FRAMES
    assert replay.indices[-1] == 11999
    assert len(set(np.diff(replay.indices[:-1]))) == 1
    assert replay.fps == pytest.approx(1.0 / (0.01 * replay.indices[1]))


def test_show_without_a_terminal_needs_html_or_a_time_to_serve(tmp_path):
    config = short(tmp_path, "paper_method2", 1.0)
    assert (
        servoqp("run", config, "--out", tmp_path / "run", "--quiet", "--no-figures").returncode
        == 0
    )
    result = servoqp("show", tmp_path / "run")  # stdin is no terminal here
    assert result.returncode == 2
    assert "no terminal to keep the viewer up at; give --html FILE" in result.stderr
    assert "--serve-for SECONDS" in result.stderr


def port_is_free(port):
    import socket

    with socket.socket() as s:
        try:
            s.bind(("127.0.0.1", port))
        except OSError:
            return False
    return True


def default_sigint() -> None:
    """In the child: Ctrl-C as at a terminal. A suite started in the background of a script
    (``cmd &`` without job control) inherits SIGINT ignored, and Python keeps it so."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_DFL)


@pytest.mark.parametrize("signum", ["SIGINT", "SIGTERM", "SIGHUP"])
def test_the_meshcat_server_ends_with_the_command_on_a_signal(tmp_path, signum):
    """``show --serve-for 60`` stopped by a signal: it exits at once, its meshcat server with it
    (no process left, the web port free for the next viewer)."""
    import re
    import signal
    import sys
    import time

    config = short(tmp_path, "paper_method2", 1.0)
    assert (
        servoqp("run", config, "--out", tmp_path / "run", "--quiet", "--no-figures").returncode
        == 0
    )
    process = subprocess.Popen(
        [sys.executable, "-m", "servoqp", "show", str(tmp_path / "run"), "--serve-for", "60"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, preexec_fn=default_sigint,
    )  # fmt: skip
    line = ""
    deadline = time.monotonic() + 60
    while "Replay in the viewer" not in line and time.monotonic() < deadline:
        line = process.stdout.readline()
    port = int(re.search(r"http://127\.0\.0\.1:(\d+)", line).group(1))
    assert not port_is_free(port)  # served
    children = subprocess.run(
        ["pgrep", "-P", str(process.pid)], capture_output=True, text=True, check=False
    ).stdout.split()
    assert children  # the meshcat server
    process.send_signal(getattr(signal, signum))
    code = process.wait(timeout=20)
    assert code == (0 if signum == "SIGINT" else 128 + getattr(signal, signum))  # Ctrl-C: done
    assert "Traceback" not in process.stderr.read()

    def gone(child):
        status = Path("/proc") / child / "status"
        try:
            return "zombie" in status.read_text().lower()
        except FileNotFoundError:
            return True

    deadline = time.monotonic() + 10  # a loaded machine: the server's exit takes a moment
    while time.monotonic() < deadline and not (all(map(gone, children)) and port_is_free(port)):
        time.sleep(0.1)
    assert all(map(gone, children)), "the meshcat server outlived the command"
    assert port_is_free(port)


def on_screen(points, view, width=800, height=600, fov_deg=75.0):
    """Where three.js draws world points: the pixel ``(column, row)`` of each.

    meshcat's default camera is a ``PerspectiveCamera(75, width / height)`` whose orbit
    controls look at the scene's ``target`` from ``eye``, world ``z`` up
    (:attr:`~servoqp.viz.meshcat_scene.SceneViewer.view`). Written from three.js's projection,
    sharing nothing with the viewer's code.
    """
    target, eye = view
    forward = (target - eye) / np.linalg.norm(target - eye)
    right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    rel = np.atleast_2d(points) - eye
    depth = rel @ forward
    half = np.tan(np.radians(fov_deg) / 2)
    x = rel @ right / (depth * half * width / height)
    y = rel @ up / (depth * half)
    return np.column_stack(((x + 1) / 2 * width, (1 - y) / 2 * height))


def disc(image, centre, radius):
    """The pixels of ``image`` within ``radius`` of ``centre`` (column, row)."""
    rows, columns = np.mgrid[-radius : radius + 1, -radius : radius + 1]
    keep = rows**2 + columns**2 <= radius**2
    r = np.clip(np.round(centre[1]).astype(int) + rows[keep], 0, image.shape[0] - 1)
    c = np.clip(np.round(centre[0]).astype(int) + columns[keep], 0, image.shape[1] - 1)
    return image[r, c]


def grey(pixels):
    """The obstacles' and the base's lit grey (the background is blue, the grid thin)."""
    spread = pixels.max(axis=-1) - pixels.min(axis=-1)
    return (spread < 25) & (pixels.mean(axis=-1) > 90) & (pixels.mean(axis=-1) < 210)


def dark(pixels):
    """The base's trail (``style.BASE_TRAIL``), not the background's navy."""
    return (pixels.max(axis=-1) < 70) & (np.abs(pixels[..., 0] - pixels[..., 2]) < 25)


def orange(pixels):
    """The arm (and the camera's frustum)."""
    r, g, b = pixels[..., 0], pixels[..., 1], pixels[..., 2]
    return (r > 180) & (g > 80) & (g < 170) & (b < 110)


@pytest.mark.skipif(CHROMIUM is None, reason="chromium is not installed (.ci/run installs it)")
def test_the_robot_the_obstacle_the_trail_and_the_image_read_at_three_steps(tmp_path):
    """The clutter wall's run drawn at the start, in the swerve and at the end, by headless
    Chromium from the default view. Each object's pixels are looked for where the browser's
    camera projects it (:func:`on_screen`): the base's grey at the base, and nowhere it is at
    the other two steps; the arm's orange along the arm; each obstacle's grey at its middle,
    gone when the obstacles are taken away; the trail's dark line along the path, wherever the
    robot (0.6 m round its base) does not stand over it; and the camera image's white pane."""
    from servoqp.viz import style

    built = load(CONFIGS / "clutter.yaml")
    sim = built.simulator()
    states = sim.run(built.q0).states
    bands = envelopes(built)
    steps = [0, 4500, len(states) - 1]  # the start; round the wall (45 s); the end
    robot, camera = built.robot, built.sensors.camera.frame
    shots, views = [], []
    for k in steps:
        vis = open_visualizer()
        try:
            viewer = scene_viewer(vis, built, states, bands)
            viewer.display(states[k])
            views.append(viewer.view)
            page = tmp_path / f"step{k}.html"
            page.write_text(viewer.static_html(), encoding="utf-8")
            if k == steps[1]:
                vis[f"{ROOT}/obstacles"].delete()
                bare = tmp_path / "bare.html"
                bare.write_text(vis.static_html(), encoding="utf-8")
        finally:
            vis.window.server_proc.kill()
        shots.append(screenshot(page, tmp_path / f"step{k}.png", tmp_path).astype(int))
    view = views[0]
    assert all(np.array_equal(v[0], view[0]) and np.array_equal(v[1], view[1]) for v in views)
    bases = [on_screen([*states[k][:2], 0.2], view)[0] for k in steps]  # the body, 0.2 m up
    path = np.array([robot.base_pose(q)[:2] for q in states])
    along = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))])
    every = np.searchsorted(along, np.arange(0.0, along[-1], 0.1))  # a point each 0.1 m
    trail = on_screen(np.column_stack([path[every], np.full(len(every), 0.05)]), view)  # as drawn
    middles = [on_screen([*o.center, h / 2], view)[0]
               for o, h in zip(built.scene.obstacles, built.scene.obstacle_heights, strict=True)]  # fmt: skip
    for i, (k, image) in enumerate(zip(steps, shots, strict=True)):
        assert grey(disc(image, bases[i], 4)).mean() > 0.9, f"step {k}: no base at its place"
        for j, elsewhere in enumerate(bases):  # the robot is drawn where the state puts it
            if j != i:
                assert grey(disc(image, elsewhere, 4)).mean() < 0.2, f"step {k}: a base at {j}"
        arm = robot.frame_pose(states[k], camera)[:3, 3]
        middle = (np.array([*states[k][:2], 0.4]) + arm) / 2
        assert orange(disc(image, on_screen(middle, view)[0], 6)).sum() > 15, f"step {k}: arm"
        for j, centre in enumerate(middles):
            assert grey(disc(image, centre, 3)).mean() > 0.9, f"step {k}: obstacle {j} unseen"
        bare_ground = np.linalg.norm(path[every] - states[k][:2], axis=1) > 0.6  # robot not over
        seen = np.array([dark(disc(image, point, 3)).any() for point in trail[bare_ground]])
        assert seen.mean() > 0.95, f"step {k}: the trail seen at {seen.mean():.0%} of the path"
        white = np.min(image, axis=2) > 225
        assert white.sum() > 2000, f"step {k}: no camera image pane"
    without = screenshot(bare, tmp_path / "bare.png", tmp_path).astype(int)
    for j, centre in enumerate(middles):  # the grey there was the obstacle's
        assert grey(disc(without, centre, 3)).mean() < 0.2, f"obstacle {j}: grey without it"
    obstacles = np.any(np.abs(shots[1] - without) > 30, axis=2)
    assert obstacles.sum() > 1500, "the obstacles are not seen"
    assert style.BASE_TRAIL == 0x1B1B1B  # the dark trail the test looks for


def detected(duration, features="detection"):
    """The method-2 scene with the camera from pixels (a frame every 10 steps)."""
    from servoqp.config.loader import scenario_from_mapping
    from servoqp.sim.scenario import build_scenario

    data = yaml.safe_load((CONFIGS / "paper_method2.yaml").read_text())
    data["simulation"]["duration"] = duration
    data["sensors"]["camera"] = {"features": features, "frame_rate_hz": 10.0}
    return build_scenario(scenario_from_mapping(data, "detected.yaml"), CONFIGS)


def test_an_animation_shows_one_camera_frame_at_a_time(vis):
    """A detection run's animation: up to PANE_FRAMES rendered frames on the pane, evenly
    over the run, and at every animation frame exactly one of them visible."""
    from servoqp.viz.meshcat_scene import PANE_FRAMES

    scenario = detected(1.0)
    states = np.tile(scenario.q0, (12000, 1))
    states[:, 0] += np.linspace(0.0, 3.0, len(states))  # the camera moves: the frames differ
    viewer = scene_viewer(vis, scenario, None, {})
    replay = viewer.animate(states, 0.01)
    clips = {path.lower().split("/image/frames/")[1]: clip
             for path, clip in replay.animation.clips.items()
             if "/image/frames/" in path.lower()}  # fmt: skip
    assert len(clips) == PANE_FRAMES
    keys = {int(j): {key["time"]: key["value"] for key in clip.lower()["tracks"][0]["keys"]}
            for j, clip in clips.items()}  # fmt: skip
    for clip in clips.values():
        (track,) = clip.lower()["tracks"]
        assert (track["name"], track["type"]) == (".visible", "boolean")
    for frame in range(replay.frames):  # each frame's visibility: its last key at or before
        shown = [j for j, k in keys.items()
                 if k[max(time for time in k if time <= frame)]]  # fmt: skip
        assert len(shown) == 1, (frame, shown)
    starts = sorted(min(time for time, value in k.items() if value) for k in keys.values())
    assert starts[0] == 0
    assert starts[-1] == replay.frames - 1


@pytest.mark.skipif(CHROMIUM is None, reason="chromium is not installed (.ci/run installs it)")
def test_the_image_pane_shows_the_rendered_frame_where_the_camera_renders_one(tmp_path):
    """At the end of 60 s of method 2, headless Chromium: from pixels, the pane is the rendered
    frame (its background's grey, 110) with the marker's black and white cells where the
    camera's points are on it; from the projection, the pane is white."""
    from servoqp.sensors.fiducial import BACKGROUND

    for features in ("projection", "detection"):
        built = detected(60.0, features)
        states = built.simulator().run(built.q0).states
        visualizer = open_visualizer()
        try:
            viewer = scene_viewer(visualizer, built, states, envelopes(built))
            viewer.display(states[-1])
            page = tmp_path / f"{features}.html"
            page.write_text(viewer.static_html(), encoding="utf-8")
            view, (project, place) = viewer.view, viewer.image
        finally:
            visualizer.window.server_proc.kill()
        image = screenshot(page, tmp_path / f"{features}.png", tmp_path).astype(int)
        size = built.sensors.camera.intrinsics
        corners = np.array([[0, 0], [size.width, 0], [size.width, size.height],
                            [0, size.height]], dtype=float)  # fmt: skip
        pane = on_screen(place(corners), view)
        inside = [c + 0.2 * (pane.mean(axis=0) - c) for c in pane]  # near each corner, inside
        marker = on_screen(place(project(states[-1])), view).mean(axis=0)
        cells = disc(image, marker, 3).mean(axis=-1)
        if features == "detection":
            for point in inside:
                assert np.all(np.abs(disc(image, point, 2) - BACKGROUND) < 8), point
            assert (cells < 60).sum() > 3, "no marker's black on the pane"
            assert (cells > 170).sum() > 3, "no marker's white on the pane"
        else:
            for point in inside:
                assert np.all(disc(image, point, 2) > 225), point


@pytest.mark.parametrize("name", ["clutter", "panda_camera", "tiago_obstacles"])
def test_the_default_view_is_as_near_as_the_scene_fits(vis, name):
    """Every point the view holds (the robot's joints along the run, the obstacles, the trails,
    the target, the image pane) projects within 85 % of the half-width and half-height of an
    800 x 600 view (:func:`on_screen`, three.js's projection), and one of them reaches it."""
    from servoqp.viz.meshcat_scene import VIEW_FILL

    built = load(CONFIGS / f"{name}.yaml")
    states = np.tile(built.q0, (2, 1))  # the start (a run's states would add trails)
    viewer = scene_viewer(vis, built, states, envelopes(built))
    pixels = on_screen(np.array(viewer.held), viewer.view)
    ndc = np.abs(pixels / [400.0, 300.0] - 1.0)
    assert np.max(ndc) <= VIEW_FILL + 1e-6
    assert np.max(ndc) > VIEW_FILL - 0.01


def test_the_viewer_draws_the_scenes_solids(vis):
    """A table of boxes, a ball and a mesh (the bundled traffic cone) in the scene: drawn (the
    viewer's calls succeed on them, the cone from its file) and inside the view it frames, top
    included."""
    from servoqp.config.loader import scenario_from_mapping
    from servoqp.sim.scenario import build_scenario
    from servoqp.viz.viewer import _obstacle_corners
    from test_collision import table

    data = yaml.safe_load((CONFIGS / "tiago_obstacles.yaml").read_text())
    data["scene"]["obstacles"] += table(4.0, 0.0) + [
        {"type": "sphere", "center": [5.0, 1.0, 0.2], "radius": 0.3},
        {"type": "mesh", "file": "meshes/traffic_cone.obj", "position": [3.0, -1.5, 0.0]},
    ]
    data["simulation"]["duration"] = 0.2
    scenario = build_scenario(scenario_from_mapping(data, "table.yaml"), base_dir=CONFIGS)
    states = run_scenario(scenario).result.states
    scene_viewer(vis, scenario, states, envelopes(scenario))
    corners = np.array(_obstacle_corners(scenario.scene, 0.0))
    assert corners[:, 2].max() >= 0.79  # the table's top, 0.77 m up and 2 cm thick
    assert corners[:, 0].max() >= 5.3  # the ball's far side
    assert corners[:, 1].min() <= -1.5 - 0.16  # the cone's foot
    assert scenario.scene.bodies[-1].mesh_file == str(CONFIGS / "meshes" / "traffic_cone.obj")
