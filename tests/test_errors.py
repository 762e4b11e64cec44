"""Bad input: every case raises a servoqp exception that names the file or field."""

from __future__ import annotations

import math
import shutil
import subprocess
import sys

import numpy as np
import pytest
import yaml

from servoqp import PaperShape, load_robot
from servoqp.exceptions import PlanarConfigError, RobotDescriptionError, ServoqpError, StateError
from servoqp.robot import DESCRIPTION_DIR

URDF = DESCRIPTION_DIR / "servoqp_mobile_manipulator.urdf"
PLANAR = DESCRIPTION_DIR / "planar_config.yaml"


@pytest.fixture
def description(tmp_path):
    """A writable copy of the bundled description; returns (urdf, planar_config) paths."""
    urdf = tmp_path / URDF.name
    shutil.copy(URDF, urdf)
    planar = tmp_path / PLANAR.name
    shutil.copy(PLANAR, planar)
    return urdf, planar


def edit_yaml(path, change):
    data = yaml.safe_load(path.read_text())
    change(data)
    path.write_text(yaml.safe_dump(data))


class TestUrdf:
    def test_missing_file(self, tmp_path):
        missing = tmp_path / "nowhere.urdf"
        with pytest.raises(RobotDescriptionError, match=r"URDF file not found: .*nowhere\.urdf"):
            load_robot(urdf=missing)

    def test_malformed_xml_names_file_and_line(self, description):
        urdf, planar = description
        text = urdf.read_text().splitlines()
        text[40] = text[40] + " & "
        urdf.write_text("\n".join(text))
        with pytest.raises(RobotDescriptionError, match=r"malformed URDF \(XML error at line 41"):
            load_robot(planar_config=planar)

    def test_not_a_urdf(self, description):
        urdf, planar = description
        urdf.write_text("<sdf><model/></sdf>")
        with pytest.raises(RobotDescriptionError, match=r"root element is <sdf>"):
            load_robot(planar_config=planar)

    def test_without_the_camera_frame(self, description):
        urdf, planar = description
        urdf.write_text(urdf.read_text().replace("camera_optical_frame", "camera_frame"))
        with pytest.raises(RobotDescriptionError) as info:
            load_robot(planar_config=planar)
        message = str(info.value)
        assert "no frame 'camera_optical_frame'" in message
        assert "frames.camera" in message
        assert "Did you mean 'camera_frame'?" in message
        assert str(urdf) in message

    def test_arm_base_off_the_axis_of_the_base(self, description):
        urdf, planar = description
        urdf.write_text(
            urdf.read_text().replace('<origin xyz="0.30 0 0.35"', '<origin xyz="0.30 0.05 0.35"')
        )
        with pytest.raises(RobotDescriptionError, match="must lie on the x_M axis"):
            load_robot(planar_config=planar)


class TestPlanarConfig:
    @pytest.mark.parametrize(
        ("joint", "value", "message"),
        [
            ("arm_joint_4", 0.0, r"joint-5 axis 'arm_joint_5' is \[.*\].*downward vertical"),
            (
                "arm_joint_4",
                math.pi / 2,
                r"joint-5 axis 'arm_joint_5' is \[.*1\.0\].*downward vertical",
            ),
            ("arm_joint_2", 0.3, r"joint-5 axis .* must be the downward vertical"),
        ],
    )
    def test_axes_not_vertical(self, description, joint, value, message):
        _, planar = description
        edit_yaml(planar, lambda d: d["locked_joints"].__setitem__(joint, value))
        with pytest.raises(PlanarConfigError, match=message) as info:
            load_robot(planar_config=planar)
        assert str(planar) in str(info.value)

    def test_camera_not_upright(self, description):
        _, planar = description
        edit_yaml(planar, lambda d: d["locked_joints"].__setitem__("arm_joint_6", 0.4))
        with pytest.raises(PlanarConfigError, match="y_c pointing up"):
            load_robot(planar_config=planar)

    def test_unknown_locked_joint_suggests_a_name(self, description):
        _, planar = description
        edit_yaml(
            planar,
            lambda d: d["locked_joints"].update(
                {"arm_jiont_2": d["locked_joints"].pop("arm_joint_2")}
            ),
        )
        with pytest.raises(
            PlanarConfigError,
            match=r"locked_joints\.arm_jiont_2: no joint .*Did you mean 'arm_joint_2'",
        ):
            load_robot(planar_config=planar)

    def test_a_joint_left_free(self, description):
        _, planar = description
        edit_yaml(planar, lambda d: d["locked_joints"].pop("arm_joint_3"))
        with pytest.raises(
            PlanarConfigError, match="joints arm_joint_3 are neither locked nor controlled"
        ):
            load_robot(planar_config=planar)

    def test_value_outside_the_joint_limits(self, description):
        _, planar = description
        edit_yaml(planar, lambda d: d["locked_joints"].__setitem__("arm_joint_2", 3.0))
        with pytest.raises(
            PlanarConfigError,
            match=r"locked_joints\.arm_joint_2 = 3\.0 rad is outside .*\[-2\.0, 2\.0\]",
        ):
            load_robot(planar_config=planar)

    def test_value_not_a_number(self, description):
        _, planar = description
        edit_yaml(planar, lambda d: d["locked_joints"].__setitem__("arm_joint_2", "-pi/2"))
        with pytest.raises(
            PlanarConfigError, match=r"locked_joints\.arm_joint_2 must be a joint angle in rad"
        ):
            load_robot(planar_config=planar)

    def test_unknown_key_suggests_a_name(self, description):
        _, planar = description
        edit_yaml(planar, lambda d: d.update({"locked_joint": {}}))
        with pytest.raises(
            PlanarConfigError, match=r"unknown key 'locked_joint'\. Did you mean 'locked_joints'\?"
        ):
            load_robot(planar_config=planar)

    def test_unknown_frame_key(self, description):
        _, planar = description
        edit_yaml(planar, lambda d: d["frames"].update({"camra": "x"}))
        with pytest.raises(
            PlanarConfigError, match=r"frames: unknown key 'camra'\. Did you mean 'camera'\?"
        ):
            load_robot(planar_config=planar)

    def test_controlled_joint_also_locked(self, description):
        _, planar = description
        edit_yaml(planar, lambda d: d["locked_joints"].__setitem__("arm_joint_5", 0.0))
        with pytest.raises(PlanarConfigError, match="cannot be locked"):
            load_robot(planar_config=planar)

    def test_missing_file_and_bad_yaml(self, tmp_path):
        with pytest.raises(PlanarConfigError, match="Planar configuration file not found"):
            load_robot(planar_config=tmp_path / "none.yaml")
        bad = tmp_path / "bad.yaml"
        bad.write_text("locked_joints: [1, 2\n")
        with pytest.raises(PlanarConfigError, match=r"bad\.yaml: not valid YAML"):
            load_robot(planar_config=bad)

    def test_a_mapping_works_like_a_file(self):
        data = yaml.safe_load(PLANAR.read_text())
        data["urdf"] = str(URDF)
        robot = load_robot(planar_config=data)
        assert PaperShape(robot).paper_parameters()["Dx"] == pytest.approx(0.30)


class TestState:
    @pytest.mark.parametrize(
        ("q", "message"),
        [
            ([0.0, 0.0, 1.0, 0.0, 1.0], r"length 6, got shape \(5,\)"),
            ([0.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0], r"length 6, got shape \(7,\)"),
            ([0.0, math.nan, 1.0, 0.0, 1.0, 0.0], r"NaN or infinite values at index \[1\]"),
            ([0.0, 0.0, math.inf, 0.0, 1.0, 0.0], r"NaN or infinite values at index \[2\]"),
            ("abc", "must be a vector of 6 numbers"),
            (np.zeros((6, 1)), r"got shape \(6, 1\)"),
        ],
    )
    def test_bad_state(self, robot, q, message, shape):
        for method in (
            shape.camera_pose,
            shape.camera_jacobian,
            shape.paper_jacobian,
            shape.arm_base_position,
        ):
            with pytest.raises(StateError, match=message) as info:
                method(q)
            assert "configuration of servoqp_mobile_manipulator (nq = 6)" in str(info.value)

    def test_bad_input_vector(self, robot, shape):
        with pytest.raises(
            StateError, match=r"input of servoqp_mobile_manipulator \(nu = 4\).*NaN"
        ):
            robot.integrate(shape.home(), [0.1, math.nan, 0.0, 0.0], 0.01)

    def test_errors_share_a_base_class(self):
        assert issubclass(StateError, ServoqpError)
        assert issubclass(StateError, ValueError)
        assert issubclass(RobotDescriptionError, ServoqpError)


class TestCommandLine:
    def run(self, *args):
        return subprocess.run(
            [sys.executable, "-m", "servoqp", *args], capture_output=True, text=True, check=False
        )

    def test_info_shows_the_robot(self):
        result = self.run("info")
        assert result.returncode == 0, result.stderr
        assert "Dx = 0.3000" in result.stdout
        assert "det(J_arm[:, :3]) = -0.300000" in result.stdout

    def test_a_users_mistake_exits_2_without_a_traceback(self, tmp_path):
        result = self.run("info", "--urdf", str(tmp_path / "missing.urdf"))
        assert result.returncode == 2
        assert "URDF file not found" in result.stderr
        assert "Traceback" not in result.stderr

    def test_an_unknown_option_exits_2(self):
        result = self.run("info", "--frobnicate")
        assert result.returncode == 2
        assert "Traceback" not in result.stderr


def test_footprint_comes_from_the_description(robot, description):
    corners = [[-0.20, -0.29], [0.42, -0.29], [0.42, 0.29], [-0.20, 0.29]]
    np.testing.assert_array_equal(robot.footprint, corners)
    _, planar = description
    edit_yaml(planar, lambda d: d.update({"footprint": [[0, 0], [1, "a"]]}))
    with pytest.raises(
        PlanarConfigError, match=r"footprint must be a list of at least 3 corners \[x, y\] in m"
    ):
        load_robot(planar_config=planar)
