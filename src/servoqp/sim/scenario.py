"""From a validated scenario config to the objects of a run: robot, scene, sensors, controller."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from servoqp._validation import FloatArray
from servoqp.config.schema import (
    CircleConfig,
    HQPConfig,
    Law15Config,
    Law16Config,
    Method1Config,
    Paper15QPConfig,
    Paper16QPConfig,
    ScenarioConfig,
)
from servoqp.config.stack import BuildEnvironment, TaskStackConfig
from servoqp.constraints import FieldOfView
from servoqp.controllers.base import Controller
from servoqp.controllers.hqp import HQPController, HQPParameters
from servoqp.controllers.law15 import Law15Parameters, MixedTaskController
from servoqp.controllers.law16 import Law16Parameters, RedundancyController
from servoqp.controllers.method1 import Method1Parameters, PanPlatformController
from servoqp.controllers.qp_law16 import Paper16QPController
from servoqp.controllers.qp_paper import Paper15QPController
from servoqp.controllers.stack import build_stack_controller
from servoqp.exceptions import ConfigError, ServoqpError
from servoqp.robot import MobileManipulator, load_robot
from servoqp.sensors.camera import Camera, CameraIntrinsics, PointTarget
from servoqp.sensors.laser import Circle, ConvexPolygon, LaserScanner, Obstacle
from servoqp.sensors.visual import InteractionMode, InteractionModel
from servoqp.sim.scene import Scene
from servoqp.sim.simulator import Bounds, SensorSuite, SimulationParameters, Simulator


@dataclass
class Scenario:
    """Everything a run needs, built from a :class:`ScenarioConfig`.

    Attributes:
        config: The validated configuration.
        source: The YAML file it came from, if any.
        robot: The robot.
        scene: Target and obstacles.
        sensors: Camera and laser on the robot.
        interaction: ``s*``, ``Z*``, the interaction matrix choice and ``C``.
        controller: The law.
        params: Period, duration, bounds.
        q0: Initial state ``[x, y, theta, q1, q5]``.
    """

    config: ScenarioConfig
    source: Path | None
    robot: MobileManipulator
    scene: Scene
    sensors: SensorSuite
    interaction: InteractionModel
    controller: Controller
    params: SimulationParameters
    q0: FloatArray

    def simulator(self) -> Simulator:
        """A simulator of this scenario."""
        return Simulator(self.robot, self.sensors, self.controller, self.params, self.interaction)


def _resolve(path: str | None, base_dir: Path) -> Path | None:
    if path is None:
        return None
    candidate = Path(path)
    return candidate if candidate.is_absolute() else base_dir / candidate


def build_controller(
    config: ScenarioConfig,
    robot: MobileManipulator,
    interaction: InteractionModel,
    scene: Scene | None = None,
    q0: FloatArray | None = None,
) -> Controller:
    """The controller of ``config.controller`` (``scene`` and ``q0`` for ``law: qp``)."""
    c = config.controller
    if isinstance(c, TaskStackConfig):
        if scene is None or q0 is None:
            raise ConfigError("controller: law qp needs the scene and the initial state.")
        b = config.bounds
        intrinsics = CameraIntrinsics(**config.camera.intrinsics.model_dump())
        env = BuildEnvironment(
            robot=robot,
            q0=q0,
            obstacles=list(scene.obstacles),
            interaction=interaction,
            intrinsics=intrinsics,
            target_points=scene.target.points,
            desired_camera_pose=scene.desired_camera_pose(),
            velocity_limits=np.array(
                [math.inf if v is None else v for v in (b.v, b.omega, b.q1dot, b.q5dot)]
            ),
            dt=config.simulation.dt,
        )
        return build_stack_controller(c, env)
    if isinstance(c, Method1Config):
        params = Method1Parameters(
            lambda2=c.lambda2,
            lambda_final=c.lambda_final,
            d_plus=c.d_plus,
            d0=c.d0,
            d_minus=c.d_minus,
            v_max=c.v_max,
            v_sec=c.v_sec,
            acceleration_time=c.acceleration_time,
            phi_bar=c.phi_bar,
            alpha_bar=c.alpha_bar,
            phi_end=math.radians(c.phi_end_deg),
            final_switch_error=c.final_switch_error,
        )
        return PanPlatformController(robot, interaction, params)
    if isinstance(c, Law15Config):  # law (15), closed form or as a QP
        params15 = Law15Parameters(
            lam=c.lam, q5_star=math.radians(c.q5_star_deg), d0=c.d0, d_plus=c.d_plus
        )
        if isinstance(c, Paper15QPConfig):
            return Paper15QPController(robot, interaction, params15, solver=c.solver)
        return MixedTaskController(robot, interaction, params15)
    if isinstance(c, HQPConfig):
        b = config.bounds
        limits = [math.inf if v is None else v for v in (b.v, b.omega, b.q1dot, b.q5dot)]
        field_of_view = None
        if c.field_of_view_margin_px is not None:
            intrinsics = CameraIntrinsics(**config.camera.intrinsics.model_dump())
            field_of_view = FieldOfView(
                intrinsics, c.field_of_view_margin_px, c.field_of_view_gain
            )
        return HQPController(
            robot,
            interaction,
            HQPParameters(
                lam=c.lam,
                q5_star=math.radians(c.q5_star_deg),
                q5_gain=c.q5_gain,
                d_influence=c.d_influence,
                d_security=c.d_security,
                xi=c.xi,
                joint_limit_gain=c.joint_limit_gain,
                bounds=(limits[0], limits[1], limits[2], limits[3]),
            ),
            solver=c.solver,
            field_of_view=field_of_view,
        )
    if isinstance(c, Law16Config):  # the variant (16), closed form or as QPs
        params16 = Law16Parameters(
            lambda_vs=c.lambda_vs,
            lambda_av=c.lambda_av,
            beta_vs=c.beta_vs,
            beta_av=c.beta_av,
            q_arm_star=(math.radians(c.q1_star_deg), math.radians(c.q5_star_deg)),
            d0=c.d0,
            d_minus=c.d_minus,
        )
        if isinstance(c, Paper16QPConfig):
            return Paper16QPController(robot, interaction, params16, solver=c.solver)
        return RedundancyController(robot, interaction, params16)
    raise ConfigError(f"controller.law: unknown law {c!r}.")  # pragma: no cover (schema)


def build_scenario(
    config: ScenarioConfig,
    base_dir: Path | None = None,
    source: Path | None = None,
    robot: MobileManipulator | None = None,
) -> Scenario:
    """Build the objects of a run.

    Args:
        config: A validated scenario.
        base_dir: Directory relative paths are resolved against (default: the current one).
        source: The YAML file, for error messages.
        robot: A robot already loaded from the same description (saves loading it again).

    Raises:
        ConfigError: a value the schema accepts but the scene cannot use, with the file.
    """
    where = str(source) if source is not None else "scenario"
    base = base_dir if base_dir is not None else Path.cwd()
    try:
        if robot is None:
            robot = load_robot(
                urdf=_resolve(config.robot.urdf, base),
                planar_config=_resolve(config.robot.planar_config, base),
            )
        intrinsics = CameraIntrinsics(**config.camera.intrinsics.model_dump())
        camera = Camera(intrinsics)
        t = config.scene.target
        height = t.height if t.height is not None else robot.parameters.camera_height
        facing = math.radians(t.facing_deg)
        target = PointTarget.square(np.array([t.center[0], t.center[1], height]), facing, t.side)
        obstacles: list[Obstacle] = []
        for o in config.scene.obstacles:
            if isinstance(o, CircleConfig):
                obstacles.append(Circle(np.array(o.center), o.radius))
            else:
                obstacles.append(ConvexPolygon(np.array(o.vertices)))
        scene = Scene(
            target=target,
            target_facing=facing,
            desired_distance=t.desired_distance,
            obstacles=obstacles,
            obstacle_heights=[o.height for o in config.scene.obstacles],
        )
        interaction = scene.interaction_model(camera, InteractionMode(config.camera.interaction))
        laser = config.laser
        scanner = LaserScanner(
            fov=math.radians(laser.fov_deg),
            resolution=math.radians(laser.resolution_deg),
            max_range=laser.max_range,
            min_range=laser.min_range,
            noise_std=laser.noise_std,
            seed=config.simulation.seed,
        )
        sensors = SensorSuite(
            robot,
            scene,
            camera,
            scanner,
            window=laser.window,
            image_noise_px=config.simulation.image_noise_px,
            seed=config.simulation.seed + 1,
        )
        s0 = config.initial_state
        q0 = np.array(
            [
                s0.x,
                s0.y,
                math.radians(s0.theta_deg),
                math.radians(s0.q1_deg),
                math.radians(s0.q5_deg),
            ]
        )
        controller = build_controller(config, robot, interaction, scene, q0)
        b = config.bounds
        limits = [
            math.inf if value is None else value for value in (b.v, b.omega, b.q1dot, b.q5dot)
        ]
        sim = config.simulation
        params = SimulationParameters(
            dt=sim.dt,
            duration=sim.duration,
            bounds=Bounds(np.array(limits)),
            saturation=sim.saturation,
            integrator=sim.integrator,
            stop_on_collision=sim.stop_on_collision,
        )
    except ConfigError as exc:
        raise ConfigError(f"{where}: {exc}") from None
    except ServoqpError as exc:
        raise type(exc)(f"{where}: {exc}") from None
    if isinstance(controller, PanPlatformController) and q0[4] != 0.0:
        raise ConfigError(f"{where}: initial_state.q5_deg must be 0 for method 1 (q5 is locked).")
    return Scenario(config, source, robot, scene, sensors, interaction, controller, params, q0)
