"""The camera from pixels: the rendered marker's corners found where the exact projection puts
them, a lost or foreign marker a fault, a jump rejected and counted, and method 2 servoing on
what the detector found."""

from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from servoqp.config.loader import scenario_from_mapping
from servoqp.exceptions import ConfigError
from servoqp.sensors.fiducial import (
    JUMPED,
    NOT_DETECTED,
    MarkerCamera,
    MarkerDetector,
    MarkerRenderer,
    MarkerSpec,
)
from servoqp.sensors.laser import Circle
from servoqp.sim.scenario import build_scenario

from conftest import moved
from paper_runs import scenario

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def method2():
    return scenario("paper_method2")


def poses(world, count, seed=0):
    """Camera poses along and about the approach to the target (0 to 5.5 m of the 6 m)."""
    rng = np.random.default_rng(seed)
    for _ in range(count):
        q = moved(world.q0, [rng.uniform(0.0, 5.5), rng.uniform(-0.2, 0.2),
                             rng.uniform(-0.15, 0.15), rng.uniform(-0.15, 0.15), 0.0])  # fmt: skip
        yield world.sensors.camera.pose(q)


def test_the_corners_are_found_where_the_projection_puts_them(method2):
    camera = method2.sensors.camera
    renderer = MarkerRenderer(MarkerSpec(), camera.camera, method2.scene.target.points)
    detector = MarkerDetector(MarkerSpec())
    errors = []
    for pose in poses(method2, 40):
        found = detector.detect(renderer.render(pose))
        assert found is not None
        errors.append(found - renderer.exact_corners(pose))
    errors = np.array(errors)
    assert np.abs(errors).max() < 0.6  # px, at every corner of every pose
    assert np.abs(errors.mean(axis=(0, 1))).max() < 0.05  # no bias (pixel centres)
    blurred = MarkerRenderer(MarkerSpec(), camera.camera, method2.scene.target.points,
                             blur_sigma_px=0.8, noise_std=4.0, seed=1)  # fmt: skip
    for pose in poses(method2, 10, seed=1):
        found = detector.detect(blurred.render(pose))
        assert found is not None
        assert np.abs(found - blurred.exact_corners(pose)).max() < 1.0


def test_the_corners_come_in_the_target_s_order(method2):
    camera = method2.sensors.camera
    renderer = MarkerRenderer(MarkerSpec(), camera.camera, method2.scene.target.points)
    pose = camera.pose(method2.q0)
    found = MarkerDetector(MarkerSpec()).detect(renderer.render(pose))
    s = camera.intrinsics.to_normalized(found)
    exact = camera.camera.project(pose, method2.scene.target.points).s
    np.testing.assert_allclose(s, exact, atol=0.6 / camera.intrinsics.fx)


def test_a_foreign_marker_a_missing_one_and_an_occluded_one_are_not_found(method2):
    camera = method2.sensors.camera
    points = method2.scene.target.points
    pose = camera.pose(moved(method2.q0, [3.0, 0.0, 0.0, 0.0, 0.0]))
    other = MarkerRenderer(MarkerSpec(marker_id=7), camera.camera, points)
    assert MarkerDetector(MarkerSpec()).detect(other.render(pose)) is None
    away = camera.pose(moved(method2.q0, [3.0, 0.0, math.pi, 0.0, 0.0]))  # looking back
    assert MarkerDetector(MarkerSpec()).detect(other.render(away)) is None
    # a tall pillar between the camera and the target's centre hides the marker
    middle = points.mean(axis=0)
    position = pose[:3, 3]
    between = position + 0.5 * (middle - position)
    pillar = [(Circle(between[:2], 0.2), 3.0)]
    hidden = MarkerRenderer(MarkerSpec(), camera.camera, points, obstacles=pillar)
    assert MarkerDetector(MarkerSpec()).detect(hidden.render(pose)) is None
    # and so does a mesh obstacle there (the bundled traffic cone, four times its size)
    from servoqp.config.schema import MeshConfig
    from servoqp.robot.collision import surface_points

    cone = MeshConfig(type="mesh", file="meshes/traffic_cone.obj", scale=4.0,
                      position=(between[0], between[1], 0.0)).solid("cone", ROOT / "configs")  # fmt: skip
    veiled = MarkerRenderer(MarkerSpec(), camera.camera, points, bodies=[surface_points(cone)])
    assert MarkerDetector(MarkerSpec()).detect(veiled.render(pose)) is None
    behind = [(Circle(middle[:2] + [1.0, 0.0], 0.2), 3.0)]  # behind the target: no matter
    seen = MarkerRenderer(MarkerSpec(), camera.camera, points, obstacles=behind)
    assert MarkerDetector(MarkerSpec()).detect(seen.render(pose)) is not None


def test_a_jump_is_rejected_and_counted(method2):
    camera = method2.sensors.camera
    renderer = MarkerRenderer(MarkerSpec(), camera.camera, method2.scene.target.points)
    marker = MarkerCamera(renderer, MarkerDetector(MarkerSpec()), max_jump_px=5.0)
    near = camera.pose(moved(method2.q0, [4.0, 0.0, 0.0, 0.0, 0.0]))
    far = camera.pose(method2.q0)
    assert marker.measure(far)[1] == ""
    corners, fault = marker.measure(near)  # the corners move by tens of pixels at once
    assert corners is None
    assert fault == JUMPED
    assert marker.rejected == 1
    assert marker.measure(far)[1] == ""  # the last accepted is still the far one
    away = camera.pose(moved(method2.q0, [3.0, 0.0, math.pi, 0.0, 0.0]))
    assert marker.measure(away)[1] == NOT_DETECTED
    assert (marker.frames, marker.lost) == (4, 1)


def test_method2_servoes_on_what_the_detector_found():
    """The bundled paper_method2_detection (a 30 Hz camera, the last detection serving the
    100 Hz loop, its age logged, with blur and grey-level noise): the first 60 s end where the
    projection's do, and the scene is paper_method2's but for the camera."""
    data = yaml.safe_load((ROOT / "configs" / "paper_method2.yaml").read_text())
    data["simulation"]["duration"] = 60.0
    projected = build_scenario(scenario_from_mapping(copy.deepcopy(data), "p"), ROOT / "configs")
    bundled = yaml.safe_load((ROOT / "configs" / "paper_method2_detection.yaml").read_text())
    camera = bundled["sensors"].pop("camera")
    assert camera["features"] == "detection"
    for key in ("scene", "initial", "controller", "bounds", "sensors"):
        assert bundled[key] == data[key], key
    assert camera["frame_rate_hz"] == 30.0
    data["sensors"]["camera"] = camera
    detected = build_scenario(scenario_from_mapping(data, "d"), ROOT / "configs")
    a = projected.simulator().run(projected.q0)
    b = detected.simulator().run(detected.q0)
    assert b.status == "completed"
    marker = detected.sensors.marker
    assert marker.frames == math.ceil(6000 / 3)  # every third step: 33.3 Hz for 30 asked
    assert marker.lost == marker.rejected == 0
    age = b.log["feature_age"]
    assert set(np.round(np.unique(age), 6)) == {0.0, 0.01, 0.02}
    error_a, error_b = a.log["feature_error"][-1], b.log["feature_error"][-1]
    assert abs(error_b - error_a) < 2e-3
    assert np.nanmin(b.log["d"]) > 0.6  # the avoidance is the same law's


def test_detection_is_refused_where_it_cannot_render():
    data = yaml.safe_load((ROOT / "configs" / "pioneer_pan.yaml").read_text())
    data["sensors"]["camera"]["features"] = "detection"
    with pytest.raises(
        ConfigError, match=r"features: detection renders the marker of scene\.target"
    ):
        build_scenario(scenario_from_mapping(data, "pioneer"), ROOT / "configs")
    data = yaml.safe_load((ROOT / "configs" / "paper_method2.yaml").read_text())
    data["sensors"]["camera"] = {"features": "detection", "marker": {"dictionary": "DICT_9"}}
    with pytest.raises(
        ConfigError, match=r"sensors\.camera\.marker\.dictionary: unknown 'DICT_9'"
    ):
        build_scenario(scenario_from_mapping(data, "x"), ROOT / "configs")


def png_header(width, height):
    """A PNG announcing ``width x height`` (its header chunk, valid CRCs) with a few bytes of
    data: what a decoder would allocate for is the header's, not the file's, size."""
    import struct
    import zlib

    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body))

    header = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    data = zlib.compress(b"\x00" * 64)
    return (
        b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", data) + chunk(b"IEND", b"")
    )


def cluttered(shape, seed):
    """A cluttered grey background: random rectangles and circles over a noisy texture."""
    import cv2

    rng = np.random.default_rng(seed)
    image = rng.integers(60, 160, shape).astype(np.uint8)
    image = cv2.GaussianBlur(image, (0, 0), 3.0)
    for _ in range(25):
        x, y = int(rng.integers(0, shape[1])), int(rng.integers(0, shape[0]))
        w, h = (int(v) for v in rng.integers(10, 90, 2))
        cv2.rectangle(image, (x, y), (x + w, y + h), int(rng.integers(0, 255)), -1)
        cv2.circle(image, (int(rng.integers(0, shape[1])), int(rng.integers(0, shape[0]))),
                   int(rng.integers(5, 40)), int(rng.integers(0, 255)), -1)  # fmt: skip
    return image


def test_detect_reads_a_folder_of_photographs_and_a_video(method2, tmp_path):
    """``servoqp detect`` on images of the marker under perspective, blurred, noisy, on clutter
    (a folder of PNGs) and on the same as a video: the corners it prints are the exact ones."""
    import cv2

    from test_run_outputs import servoqp

    camera = method2.sensors.camera
    shape = (camera.intrinsics.height, camera.intrinsics.width)
    folder = tmp_path / "photos"
    folder.mkdir()
    exact = []
    video = cv2.VideoWriter(str(tmp_path / "clip.avi"), cv2.VideoWriter_fourcc(*"MJPG"), 10.0,
                            (shape[1], shape[0]), False)  # fmt: skip
    for k, pose in enumerate(poses(method2, 6, seed=4)):
        renderer = MarkerRenderer(MarkerSpec(), camera.camera, method2.scene.target.points,
                                  blur_sigma_px=0.8, noise_std=4.0, seed=k,
                                  background=cluttered(shape, k))  # fmt: skip
        image = renderer.render(pose)
        cv2.imwrite(str(folder / f"photo{k}.png"), image)
        video.write(image)
        exact.append(renderer.exact_corners(pose))
    blank = np.full(shape, 128, dtype=np.uint8)
    cv2.imwrite(str(folder / "photo9_none.png"), blank)
    cv2.imwrite(str(folder / "photo8_small.png"), blank[::2, ::2])  # another size: skipped
    (folder / "photo7_huge.png").write_bytes(png_header(100_000, 100_000))  # never decoded
    video.release()
    results = {}
    for source, tolerance in ((folder, 1.0), (tmp_path / "clip.avi", 2.0)):
        result = results[source] = servoqp("detect", source)
        assert result.returncode == 0, result.stderr
        lines = [line for line in result.stdout.splitlines() if "corners" in line]
        assert len(lines) == 6
        for line, corners in zip(lines, exact, strict=True):
            listed = line.split("corners (u v, px) ")[1].split(";")[0].split()
            found = np.array([float(v) for v in listed]).reshape(4, 2)
            assert np.abs(found - corners).max() < tolerance, (source, line)
            assert "||s - s*||" in line
    listing = results[folder]
    assert "photo9_none.png: marker 0 (DICT_4X4_50) not found" in listing.stdout
    assert "skipped: photo8_small.png is 320 x 240 px; the scenario's camera is 640 x 480" in (
        listing.stderr
    )
    assert "skipped: photo7_huge.png is 100000 x 100000 px" in listing.stderr
    assert "6 of 7 frames with the marker (2 images of another size skipped)." in listing.stdout
    assert "Traceback" not in listing.stderr
    # A video cut short says so, and exits 3 (its data did not all come), after what it read.
    clip = (tmp_path / "clip.avi").read_bytes()
    (tmp_path / "cut.avi").write_bytes(clip[: len(clip) // 2])
    cut = servoqp("detect", tmp_path / "cut.avi")
    assert cut.returncode == 3, cut.stderr
    assert "the video is truncated: " in cut.stderr
    assert "of the 6 frames its header announces could be read" in cut.stderr
    assert "frames with the marker." in cut.stdout
    huge = servoqp("detect", folder / "photo7_huge.png")  # one image: refused by its header
    assert huge.returncode == 2, huge.stderr
    assert "the image is 100000 x 100000 px; the scenario's camera is 640 x 480" in huge.stderr
    # A video of another size is refused before a frame is decoded.
    small = cv2.VideoWriter(str(tmp_path / "small.avi"), cv2.VideoWriter_fourcc(*"MJPG"), 10.0,
                            (320, 240), False)  # fmt: skip
    for _ in range(3):
        small.write(blank[::2, ::2])
    small.release()
    other = servoqp("detect", tmp_path / "small.avi")
    assert other.returncode == 2, other.stderr
    assert "frames are 320 x 240 px; the scenario's camera is 640 x 480" in other.stderr
    wrong = servoqp("detect", tmp_path / "nothing")
    assert wrong.returncode == 2
    assert "neither a camera index, a video file nor a folder of images" in wrong.stderr


def video_frames(path):
    """Every frame of a video file, as OpenCV reads it."""
    import cv2

    video = cv2.VideoCapture(str(path))
    frames = []
    while True:
        ok, frame = video.read()
        if not ok:
            return frames
        frames.append(frame)


def test_run_frames_writes_the_camera_s_images_with_what_was_measured(tmp_path):

    from test_run_outputs import servoqp

    data = yaml.safe_load((ROOT / "configs" / "paper_method2.yaml").read_text())
    data["simulation"]["duration"] = 3.0
    data["sensors"]["camera"] = {"features": "detection", "frame_rate_hz": 10.0}
    config = tmp_path / "detected.yaml"
    config.write_text(yaml.safe_dump(data))
    result = servoqp("run", config, "--out", tmp_path / "run", "--frames", "--quiet",
                     "--no-figures")  # fmt: skip
    assert result.returncode == 0, result.stderr
    assert "camera.mp4" in result.stdout
    frames = video_frames(tmp_path / "run" / "camera.mp4")
    assert len(frames) == 30  # 3 s at 10 Hz
    assert frames[0].shape == (480, 640, 3)
    b, g, r = (frames[0][..., i].astype(int) for i in range(3))
    assert ((g > 150) & (r < 120) & (b < 120)).sum() > 50  # the detected corners, green
    assert ((r > 150) & (g < 120) & (b < 120)).sum() > 50  # the desired ones, red
    refused = servoqp("run", ROOT / "configs" / "panda_camera.yaml", "--out", tmp_path / "p",
                      "--frames")  # fmt: skip
    assert refused.returncode == 2
    assert "--frames: " in refused.stderr
    assert not (tmp_path / "p").exists()


def test_the_marker_to_print_is_the_one_the_detector_finds(tmp_path):
    """`servoqp marker`: the scenario's marker as a PNG at its print size (the target's side)."""
    import cv2
    from PIL import Image

    from servoqp.sensors.fiducial import MarkerDetector
    from test_run_outputs import servoqp

    out = tmp_path / "marker.png"
    result = servoqp("marker", "--out", out, "--dpi", "100")
    assert result.returncode == 0, result.stderr
    image = Image.open(out)
    assert image.size == (2953, 2953)  # 0.5 m = 1969 px at 100 dpi, a quarter of it each side
    assert round(image.info["dpi"][0]) == 100
    small = cv2.resize(np.asarray(image), (320, 320), interpolation=cv2.INTER_AREA)
    canvas = np.full((480, 640), 255, dtype=np.uint8)
    canvas[80:400, 160:480] = small
    assert MarkerDetector(MarkerSpec()).detect(canvas) is not None  # DICT_4X4_50, id 0
    assert servoqp("marker", "--out", tmp_path / "x.png", "--dpi", "5000").returncode == 2


def test_opencv_s_own_console_lines_are_kept_out():
    """A camera that cannot be opened: servoqp's one line, not OpenCV's [ WARN ] lines first."""
    from test_run_outputs import servoqp

    result = servoqp("detect", "97")  # no camera has that index here
    assert result.returncode == 2
    assert result.stderr.strip().splitlines() == [
        "error: detect 97: OpenCV cannot open the camera 97."
    ]


def test_tiago_s_head_camera_servoes_on_detections_as_on_the_projection():
    """The camera from pixels on any robot: TIAGo's head camera (OpenCV axes, its intrinsics)
    renders the marker and detects it at 30 Hz; the stack ends where it ends on the exact
    projection, within 5 mm, its true error as small."""
    from pathlib import Path

    from servoqp.config.loader import load_scenario
    from servoqp.runs.runner import run_scenario
    from servoqp.sim.scenario import build_scenario

    ends = {}
    for name in ("tiago_pan_camera_detection", "tiago_pan_camera"):
        path = Path(__file__).resolve().parent.parent / "configs" / f"{name}.yaml"
        built = build_scenario(load_scenario(path), path.parent, path)
        output = run_scenario(built)
        assert output.result.status == "completed", output.result.message
        camera, q = built.sensors.camera, output.result.final_q
        true = camera.camera.project(camera.pose(q), camera.points).s
        ends[name] = (q[:2], float(np.linalg.norm(true - built.interaction.s_star)))
        if name == "tiago_pan_camera_detection":
            assert built.sensors.marker is not None  # the features are detections
            assert output.summary["metrics"]["fault_steps"] == 0
            assert np.all(output.result.log["feature_age"] <= 0.02 + 1e-12)  # 30 Hz
    (detected, error), (projected, reference) = ends.values()
    assert np.linalg.norm(detected - projected) < 5e-3
    assert error < 1e-3
    assert reference < 1e-3


def test_run_frames_writes_any_robot_s_camera_images(tmp_path):
    """``--frames`` on TIAGo: its head camera's frames (its own resolution), as it saw them."""

    from test_run_outputs import servoqp

    config = ROOT / "configs" / "tiago_pan_camera_detection.yaml"
    result = servoqp("run", config, "--out", tmp_path / "run", "--frames", "--quiet",
                     "--no-figures", "--duration", "1.0")  # fmt: skip
    assert result.returncode == 0, result.stderr
    frames = video_frames(tmp_path / "run" / "camera.mp4")
    assert len(frames) == 34  # a frame every round(1 / (30 Hz x 0.01 s)) = 3 of the 100 steps
    assert frames[0].shape == (480, 640, 3)
    b, g, r = (frames[0][..., i].astype(int) for i in range(3))
    assert ((g > 150) & (r < 120) & (b < 120)).sum() > 20  # the detected corners, green
