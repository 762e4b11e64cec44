"""servoqp against Pink on the same differential-IK problem, side by side in one process.

The problem (Pink's usual one): frame tasks, a posture task, the URDF's configuration and
velocity limits, Tikhonov damping, daqp. On panda (7 dof, fingers locked): the hand to a target.
On talos (free flyer, 38 dof): both feet held, both grippers to targets. A step is what a control
loop pays at each period from a configuration: the kinematics, the tasks, the limits, the QP.

    Pink:    configuration.update(q); solve_ik(configuration, tasks, dt, "daqp", limits=...)
    servoqp: qp.solve(ControlContext.at(robot, q))

Each step is timed on the same configurations (a closed-loop trajectory), in alternation, and
the two velocities are compared (they solve the same QP: they must agree). Prints the median
and the 10th-90th percentiles, in microseconds, and the speed-up of the medians.

Run: ``.venv/bin/python benchmarks/bench_pink.py [--steps N] [--rounds R]`` (needs the
``bench`` extra, which ``make install`` includes; else ``pip install -e '.[bench]'`` from the
repository).
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from servoqp.constraints import JointPositionLimits, VelocityBounds
from servoqp.qp import WeightedQP
from servoqp.robot import RobotModel
from servoqp.tasks import ControlContext, FrameTask, PostureTask

try:
    import pink
    from pink.limits import ConfigurationLimit, VelocityLimit
    from pink.tasks import FrameTask as PinkFrameTask
    from pink.tasks import PostureTask as PinkPostureTask
except ImportError as exc:  # pragma: no cover - a benchmark-only dependency
    raise SystemExit(
        "Pink is not installed: make install, or pip install -e '.[bench]' from the repository"
    ) from exc

DT = 0.01
"""Control period, s (Pink's tasks and limits are per step, servoqp's per second)."""
PINK_LIMIT_GAIN = 0.5
"""Pink's default configuration-limit gain: servoqp's ``JointPositionLimits`` gain is
``PINK_LIMIT_GAIN / DT`` 1/s for the same rows."""
POSTURE_COST = 1e-3
"""Pink's posture cost; servoqp's weight is its square (Pink weighs the residual by the cost)."""
DAMPING = 1e-12
"""Pink's default Tikhonov damping. Pink's cost is over ``Delta q = qdot dt``: ``dt^2`` times
servoqp's over ``qdot``, damping included, so the same weight serves both."""


@dataclass
class Problem:
    """The two implementations of one problem, and how to step each."""

    name: str
    robot: RobotModel
    pink_step: Callable[[np.ndarray], np.ndarray]
    servoqp_step: Callable[[np.ndarray], np.ndarray]
    q0: np.ndarray


def build(name: str, robot: RobotModel, targets: dict[str, pin.SE3], q0: np.ndarray) -> Problem:
    """Frame tasks on ``targets``, posture at ``q0``, limits, on both libraries."""
    model = robot.model
    configuration = pink.Configuration(model, model.createData(), q0)
    pink_tasks = []
    for frame, target in targets.items():
        task = PinkFrameTask(frame, position_cost=1.0, orientation_cost=1.0)
        task.set_target(target)
        pink_tasks.append(task)
    pink_posture = PinkPostureTask(cost=POSTURE_COST)
    pink_posture.set_target(q0)
    pink_tasks.append(pink_posture)
    pink_limits = [
        ConfigurationLimit(model, config_limit_gain=PINK_LIMIT_GAIN),
        VelocityLimit(model),
    ]

    def pink_step(q: np.ndarray) -> np.ndarray:
        configuration.update(q)
        return np.asarray(
            pink.solve_ik(
                configuration, pink_tasks, DT, solver="daqp", damping=DAMPING, limits=pink_limits
            )
        )

    tasks = [FrameTask(frame, target, gain=1.0 / DT) for frame, target in targets.items()]
    tasks.append(PostureTask(q0, gain=1.0 / DT, weight=POSTURE_COST**2))
    qp = WeightedQP(
        tasks,
        bounds=[
            VelocityBounds.from_robot(robot).bounds,
            JointPositionLimits.from_robot(robot, PINK_LIMIT_GAIN / DT).bounds,
        ],
        damping=DAMPING,
        solver="daqp",
    )

    def servoqp_step(q: np.ndarray) -> np.ndarray:
        result = qp.solve(ControlContext.at(robot, q))
        if not result.ok:
            raise RuntimeError(result.message)
        return result.qdot

    return Problem(name, robot, pink_step, servoqp_step, q0)


def panda() -> Problem:
    robot = RobotModel.from_example_robot_data(
        "panda", locked_joints={"panda_finger_joint1": 0.0, "panda_finger_joint2": 0.0}
    )
    q0 = robot.reference_configuration("default")
    goal = q0 + np.array([0.4, 0.3, -0.3, 0.4, 0.2, -0.3, 0.3])
    return build(
        "panda (7 dof)",
        robot,
        {"panda_hand_tcp": robot.frame_placement(goal, "panda_hand_tcp")},
        q0,
    )


def talos() -> Problem:
    robot = RobotModel.from_example_robot_data("talos")
    q0 = robot.reference_configuration("half_sitting")
    targets = {
        foot: robot.frame_placement(q0, foot) for foot in ("left_sole_link", "right_sole_link")
    }
    for hand, offset in (
        ("gripper_left_base_link", [0.2, 0.1, 0.1]),
        ("gripper_right_base_link", [0.2, -0.1, 0.15]),
    ):
        placement = robot.frame_placement(q0, hand)
        targets[hand] = pin.SE3(placement.rotation, placement.translation + np.array(offset))
    return build("talos (38 dof)", robot, targets, q0)


def trajectory(problem: Problem, steps: int) -> list[np.ndarray]:
    """Configurations along servoqp's closed loop from ``q0``."""
    q = problem.q0.copy()
    states = []
    for _ in range(steps):
        states.append(q)
        q = problem.robot.integrate(q, problem.servoqp_step(q), DT)
    return states


def time_calls(call: Callable[[np.ndarray], np.ndarray], states: list[np.ndarray]) -> np.ndarray:
    times = np.empty(len(states))
    for i, q in enumerate(states):
        start = time.perf_counter()
        call(q)
        times[i] = time.perf_counter() - start
    return times


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--steps", type=int, default=300, help="configurations per round")
    parser.add_argument("--rounds", type=int, default=10, help="alternating rounds")
    args = parser.parse_args()
    print(f"{'problem':<16}{'library':<10}{'median us':>11}{'p10':>9}{'p90':>9}   speed-up")
    for problem in (panda(), talos()):
        states = trajectory(problem, args.steps)
        gap = max(
            float(np.max(np.abs(problem.pink_step(q) - problem.servoqp_step(q)))) for q in states
        )
        pink_times, ours = [], []
        for _ in range(args.rounds):  # alternate, so that both see the same machine load
            pink_times.append(time_calls(problem.pink_step, states))
            ours.append(time_calls(problem.servoqp_step, states))
        p = np.concatenate(pink_times) * 1e6
        s = np.concatenate(ours) * 1e6
        for label, t in (("pink", p), ("servoqp", s)):
            p10, p50, p90 = np.percentile(t, [10, 50, 90])
            extra = f"   {np.median(p) / np.median(s):.2f}x" if label == "servoqp" else ""
            print(f"{problem.name:<16}{label:<10}{p50:>11.1f}{p10:>9.1f}{p90:>9.1f}{extra}")
        print(f"{'':<16}same solution: max |v_pink - v_servoqp| = {gap:.1e}, {len(states)} states")


if __name__ == "__main__":
    main()
