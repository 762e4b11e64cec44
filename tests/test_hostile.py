"""Hostile scenario files (``tests/hostile/``): each refused in one line with exit code 2.

No traceback, no hang (every command has a time limit), nothing written: ``servoqp run`` leaves
no output directory behind. Each file says in its first line what it is; the table below, what
the refusal must say.
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

HOSTILE = Path(__file__).parent / "hostile"

REFUSALS = {
    "alias_bomb_description.yaml": "more than 100000 values once its YAML aliases are expanded",
    "alias_bomb_obstacles.yaml": "more than 100000 values once its YAML aliases are expanded",
    "binary.yaml": "a binary file (it holds NUL bytes)",
    "utf16_bom.yaml": "encoded in UTF-16; save it as UTF-8",
    "nested_lists.yaml": "nested deeper than 64 levels",
    "nested_maps.yaml": "nested deeper than 64 levels",
    "huge_width.yaml": "sensors.camera.intrinsics.width = 1000000",
    "negative_seed.yaml": "simulation.seed = -1: Input should be greater than or equal to 0",
    "dt_above_duration.yaml": "the duration (0.5 s) is shorter than one step (dt = 1.0 s)",
    "tiny_duration.yaml": "the duration (1e-06 s) is shorter than one step",
    "tiny_dt.yaml": "is 1.2e+11 steps; at most 10000000",
    "huge_duration.yaml": "is 1e+11 steps; at most 10000000",
    "huge_duration_urdf.yaml": "is 1e+11 steps; at most 10000000",
    "laser_resolution_huge.yaml": "the resolution (1000.0 deg) is wider than the field of view",
    "laser_resolution_tiny.yaml": "is 3.6e+07 beams; at most 100000",
    "urdf_missing_srdf.yaml": "SRDF not found:",
    "urdf_garbage_srdf.yaml": "garbage.srdf: not an SRDF Pinocchio can read",
    "infinite_duration.yaml": "simulation.duration = inf: Input should be a finite number",
    "nan_obstacle.yaml": "scene.obstacles[0].center[0] = nan: Input should be a finite number",
    "duplicate_key.yaml": "the key 'lambda' appears twice in one mapping, at line 37, column 3"
    " and at line 38, column 3; keep one",
    "rad_for_deg.yaml": "initial.joints.q1 = 90 is outside the limits of joint 'arm_joint_1'",
    "urdf_two_parents.yaml": "two_parents.urdf: link 'camera_optical_frame' has two parents, by"
    " joints 'camera_mount' and 'camera_on_base'",
    "frame_rate_tiny.yaml": "sensors.camera.frame_rate_hz = 1e-09 Hz is a frame every 1e+09 s,"
    " longer than the run (simulation.duration = 120 s)",
    "target_behind.yaml": "scene.target: at the initial configuration its point 0 [-5.0, 6.79,"
    " 0.75] is behind the camera",
    "detection_huge_image.yaml": "sensors.camera.intrinsics: 20000 x 20000 px is 4e+08 px to"
    " render each frame (features: detection); at most 16777216",
    "marker_id_999.yaml": "sensors.camera.marker.id = 999: DICT_4X4_50 holds the markers 0 to 49",
    "blur_huge.yaml": "sensors.camera.image_blur_px = 1000000.0: Input should be less than or"
    " equal to 50",
    "obstacle_height_huge.yaml": "scene.obstacles[0].height = 1000000000.0: Input should be less"
    " than or equal to 100",
    "obstacles_too_many.yaml": "List should have at most 1000 items after validation, not 1001",
    "task_module_missing.yaml": "controller.tasks[0].type = 'no_such_package_of_mine.tasks:"
    "HeightTask': no module 'no_such_package_of_mine' to import",
    "urdf_no_limits.yaml": "no_limits.urdf: not a URDF Pinocchio can read: Joint [pan_joint] is"
    " of type REVOLUTE but it does not specify limits",
    "principal_point_outside.yaml": "sensors.camera.intrinsics: cx = 1000.0 px must lie in the"
    " image, [0, width] = [0, 640] px",
    "laser_min_above_max.yaml": "sensors.laser: min_range (20.0 m) must be below max_range (10.0"
    " m)",
    "polygon_not_convex.yaml": "scene.obstacles[0]: vertices must list the corners of a convex"
    " polygon in order",
    "urdf_zero_axis.yaml": "zero_axis.urdf: joint 'pan_joint' (revolute): its axis is"
    ' xyz="0 0 0", of zero length',
}
"""Every file of the corpus, and what its refusal says."""

INTERNAL_NAME = re.compile(r"\b[A-Z][a-z]+(?:[A-Z][a-z]+)+\.\w")
"""A class's attribute (``CameraIntrinsics.cx``, ``LaserScanner.min_range``): never a message's."""

TIME_LIMIT = 60.0
"""Seconds any one command may take (a hang fails the test instead of the suite)."""


def servoqp(*args: object) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "servoqp", *map(str, args)],
        capture_output=True, text=True, check=False, timeout=TIME_LIMIT,
    )  # fmt: skip


def test_the_corpus_is_the_table():
    assert sorted(p.name for p in HOSTILE.glob("*.yaml")) == sorted(REFUSALS)


def test_check_refuses_each_file_in_one_line():
    files = sorted(HOSTILE.glob("*.yaml"))
    result = servoqp("check", *files)
    assert result.returncode == 2
    assert "Traceback" not in result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == len(files)  # one line a file
    for file, line in zip(files, lines, strict=True):
        assert line.startswith(f"{file}: invalid: "), line
        assert REFUSALS[file.name] in line, line
        assert not INTERNAL_NAME.search(line), line  # a key path, not servoqp's class


@pytest.mark.parametrize("name", sorted(REFUSALS))
def test_run_refuses_it_and_writes_nothing(name, tmp_path):
    out = tmp_path / "out"
    result = servoqp("run", HOSTILE / name, "--out", out, "--quiet")
    assert result.returncode == 2
    assert "Traceback" not in result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith("error: ")
    assert REFUSALS[name] in lines[0]
    assert not out.exists()


def test_a_scenario_with_a_utf8_bom_and_aliases_loads(tmp_path):
    """What the limits leave: a UTF-8 BOM, anchors and aliases, a few levels of nesting."""
    from servoqp.config.loader import load_scenario

    text = (Path(__file__).parents[1] / "configs" / "hqp_three_obstacles.yaml").read_text()
    text = text.replace("  obstacles:\n", "  obstacles: &obstacles\n", 1) + "x_copy: *obstacles\n"
    file = tmp_path / "bom.yaml"
    file.write_bytes(b"\xef\xbb\xbf" + text.replace("x_copy: *obstacles\n", "").encode())
    assert len(load_scenario(file).scene.obstacles) == 3
    file.write_bytes(text.encode())  # an alias where a key is unknown: the schema says so
    with pytest.raises(Exception, match="x_copy: unknown key"):
        load_scenario(file)
