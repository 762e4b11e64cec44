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

Beside them, the floor: the same QP written by hand for this one problem, straight numpy and
Pinocchio calls with no checks, no records and no layers (the kinematics, the rows, ``H = A^T
A``, the bounds, one ``daqp.solve``). It is what a step costs in Python on this machine when
nothing but the arithmetic is called; servoqp's step over it is what its layers cost.

Run: ``.venv/bin/python benchmarks/bench_pink.py [--steps N] [--rounds R]`` (needs the
``bench`` extra, which ``make install`` includes; else ``pip install -e '.[bench]'`` from the
repository).
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable
from dataclasses import dataclass

import daqp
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
    floor_step: Callable[[np.ndarray], np.ndarray]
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

    return Problem(name, robot, pink_step, servoqp_step, floor(robot, targets, q0), q0)


def floor(
    robot: RobotModel, targets: dict[str, pin.SE3], q0: np.ndarray
) -> Callable[[np.ndarray], np.ndarray]:
    """The same QP by hand for this problem: the arithmetic's calls and nothing else.

    Rows ``A`` (frame tasks, then the posture's joints scaled by its cost), ``H = A^T A +
    damping I``, ``c = A^T b``, the velocity limits intersected with the position limits'
    rows on the limited joints, one ``daqp.solve``. No input is checked.
    """
    model, data = robot.model, robot.model.createData()
    frames = [(model.getFrameId(frame), target) for frame, target in targets.items()]
    k = 6 * len(frames)
    nu = robot.nu
    free_flyer = robot.nq > robot.nv  # talos: the posture leaves the base's 6 inputs free
    posture = list(range(6 if free_flyer else 0, nu))
    nq_posture = 7 if free_flyer else 0
    A = np.zeros((k + len(posture), nu))
    A[k:, posture] = np.eye(len(posture)) * POSTURE_COST
    b = np.zeros(k + len(posture))
    gain = 1.0 / DT
    damping = DAMPING * np.eye(nu)
    limits = robot.position_limits()
    inputs, coordinates = limits.input_indices, limits.configuration_indices
    limit_gain = PINK_LIMIT_GAIN / DT
    velocity = robot.velocity_limits()
    no_rows = np.zeros((0, nu))
    sense = np.zeros(nu, dtype=np.intc)

    def step(q: np.ndarray) -> np.ndarray:
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        for i, (frame_id, target) in enumerate(frames):
            error = target.actInv(data.oMf[frame_id])
            J = pin.getFrameJacobian(model, data, frame_id, pin.LOCAL)
            A[6 * i : 6 * i + 6] = pin.Jlog6(error) @ J
            b[6 * i : 6 * i + 6] = gain * pin.log6(error).vector
        b[k:] = (gain * POSTURE_COST) * (q[nq_posture:] - q0[nq_posture:])
        H = A.T @ A + damping
        c = A.T @ b
        upper, lower = velocity.copy(), -velocity
        near = q[coordinates]
        upper[inputs] = np.minimum(upper[inputs], limit_gain * (limits.upper - near))
        lower[inputs] = np.maximum(lower[inputs], limit_gain * (limits.lower - near))
        x, _, flag, _ = daqp.solve(H, c, no_rows, upper, lower, sense)
        if flag < 1:
            raise RuntimeError(f"daqp exit flag {flag}")
        return np.asarray(x)

    return step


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
    print(
        f"{'problem':<16}{'library':<10}{'median us':>11}{'p10':>9}{'p90':>9}"
        "   Pink over it   it over the floor"
    )
    for problem in (panda(), talos()):
        states = trajectory(problem, args.steps)
        gap = max(
            float(np.max(np.abs(problem.pink_step(q) - problem.servoqp_step(q)))) for q in states
        )
        floor_gap = max(
            float(np.max(np.abs(problem.floor_step(q) - problem.servoqp_step(q)))) for q in states
        )
        steps = {"pink": problem.pink_step, "servoqp": problem.servoqp_step,
                 "floor": problem.floor_step}  # fmt: skip
        times: dict[str, list[np.ndarray]] = {label: [] for label in steps}
        for _ in range(args.rounds):  # alternate, so that all see the same machine load
            for label, step in steps.items():
                times[label].append(time_calls(step, states))
        stats = {
            label: np.percentile(np.concatenate(runs) * 1e6, [10, 50, 90])
            for label, runs in times.items()
        }
        median = {label: values[1] for label, values in stats.items()}
        for label, (p10, p50, p90) in stats.items():
            extra = ""
            if label != "pink":
                extra = f"   {median['pink'] / p50:>11.2f}x"
            if label == "servoqp":
                extra += f"{p50 / median['floor']:>19.2f}x"
            print(f"{problem.name:<16}{label:<10}{p50:>11.1f}{p10:>9.1f}{p90:>9.1f}{extra}")
        print(f"{'':<16}same solution: max |v_pink - v_servoqp| = {gap:.1e}, "
              f"|v_floor - v_servoqp| = {floor_gap:.1e}, {len(states)} states")  # fmt: skip


if __name__ == "__main__":
    main()
