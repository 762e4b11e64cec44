"""The detour task: round an obstacle that stands between the base and the target.

A velocity damper alone stops the base on an obstacle squarely in its path: the visual task
then has no direction left that goes round it (a deadlock). This task is method 1's
envelope following (its ``xi_0``, the obstacle's tangent) as a hierarchy level above the
visual task and under the hard damper:

- **Engage** when an obstacle within ``d_engage`` of the laser's reference point ``P`` blocks
  the way to the target: the direction ``g`` from ``P`` to the target points into it by more
  than ``engage_angle_deg`` (``g . n < -sin(engage_angle)``, ``n`` the obstacle's normal from
  its closest point ``Q`` towards ``P``); the obstacle a detour has just left, by more than
  ``leave_angle_deg``. An obstacle the target only grazes (``g . n`` about 0: the base sliding
  along its envelope, the target straight ahead) is the damper's.
- **Pass on one side, chosen once** (Remark 1 of the paper): of the two sides, the one whose
  envelope to follow (below: on each side, the closest within ``d_release`` whose tangent
  ``sigma R(pi/2) n`` leads away from every other) has a tangent that points the more towards
  the target, among the sides on which one leads away (at a corner between two envelopes,
  on each side one of the two does). The side is kept for this obstacle and the ones met
  while going round it, until the detour ends; a detour that starts again at once, within
  0.5 m of where the last one ended (the same obstacle, met again), keeps the side of the last.
- **Keep to the envelope through a gap**: an obstacle whose normal at ``P`` is more than
  150 deg from the followed one's is the far side of a gap between the two (their envelopes
  overlap there, the surfaces still wider apart than about twice ``0.95 d_follow`` for radii
  of 0.1-0.4 m), not a corner to turn at: its tangent would turn the base back. The detour
  keeps to the envelope it followed at the last step and goes through; choosing afresh, a
  third obstacle on the edge of ``d_release`` decided which of the two led away, and the
  envelope followed flipped between them at every step (a chattering stall).
- **Follow** the closest obstacle's envelope: ``P`` moves at ``speed`` along
  ``t + k (d_follow - d) n`` (normalised), ``t`` the kept side's tangent. Two rows,
  ``J_P qdot = speed u``, which fix the base's ``(v, omega)``, alone at their level. The target
  is kept centred in the image by the arm one level below (method 1's ``e1`` (3), a
  :class:`~servoqp.tasks.PanCentringTask`; the ``hqp`` preset adds it, live only during a
  detour, ``during``): the arm then makes up for the motion the base is actually commanded,
  the path as the hard damper lets it be met, and where it cannot (a pan at its limit) the
  path is left alone. In one level the least squares would trade the path for the centring:
  a base turned away from its target, its head at the limit, slows and turns back into the
  envelope, where the damper stops it (a deadlock). The visual task takes what the arm has
  left, at the level below that.
- **Leave** when no obstacle within ``d_release`` blocks the target by more than
  ``leave_angle_deg`` (``g . n >= sin(leave_angle)`` for each), or none is within ``d_release``.

``g`` comes from the image and the arm's encoders alone: the target's centre in the camera
frame is the mean of its points ``Z_i (X_i, Y_i, 1)`` (their depths; on a real camera, from the
target's known size), placed in the laser's frame by the camera's pose on the robot.
Outside a detour the task is inactive and the hierarchy below it is unchanged.

On any robot whose base moves in the plane (``unicycle`` or ``planar``), with a laser and a
camera: the obstacles are the laser frame's (their points in its axes), ``J_P`` is the planar
velocity of ``P`` in those axes over the robot's inputs
(:meth:`~servoqp.robot.RobotModel.planar_point_jacobian`: through the base's input map, and on
the paper's robot in closed form, ``[[1, -P_y, 0, 0], [0, P_x, 0, 0]]``), and the target's
direction is read through the camera frame of that robot.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from servoqp._validation import FloatArray
from servoqp.exceptions import ConfigError
from servoqp.robot.kinematics import CameraAxes, in_paper_axes
from servoqp.sensors.laser import ObstacleMeasurement
from servoqp.tasks.base import ControlContext, Task, TaskValue
from servoqp.tasks.registry import TASKS

SAME_OBSTACLE = 0.5
"""A detour that starts on a point this close (m, world) to where the last one ended goes on
round the same side: met again at once, an obstacle is not passed the other way."""


def world(pose: tuple[float, float, float], obstacle: ObstacleMeasurement) -> FloatArray:
    """The obstacle's closest point in the world plane, m.

    From the laser frame's planar pose ``(x, y, yaw)`` (the measurements' axes).
    """
    x, y, theta = pose
    px, py = obstacle.closest_point.tolist()
    c, s = math.cos(theta), math.sin(theta)
    return np.array([x + c * px - s * py, y + s * px + c * py])


def _distance(a: FloatArray, b: FloatArray) -> float:
    return math.hypot(float(a[0] - b[0]), float(a[1] - b[1]))


GAP_COSINE = math.cos(math.radians(30.0))
"""Two envelopes whose normals at ``P`` are more than 150 deg apart are the two sides of a gap
the base passes through (their surfaces farther apart than twice about 0.95 ``d_follow``),
not a corner between them to turn: the detour keeps to the envelope it follows."""

SAME_POINT = 0.05
"""The closest point of the obstacle followed moves less than this (m, world) in a step."""


@TASKS.register("detour", needs=("laser", "target"))
class DetourTask(Task):
    """Go round an obstacle in the way, on one side kept (see the module docstring).

    Args:
        d_engage: Obstacles closer than this to ``P`` may start or continue a detour, m.
        d_follow: The distance from ``P`` to the obstacle kept while going round it, m.
        speed: ``P``'s speed along the envelope, m/s.
        normal_gain: ``k`` of the direction ``t + k (d_follow - d) n``, 1/m.
        engage_angle_deg: A detour starts on an obstacle in the way by more than this, deg.
        leave_angle_deg: The detour ends once the target is this far on the free side of
            every obstacle within ``d_engage``, deg.
        d_release: The side is forgotten once every obstacle is farther than this, m.
        laser_frame: The frame the laser's measurements are in (the obstacles' points, ``P``).
        camera_frame: The camera's frame (its axes ``camera_axes``: ``paper`` or ``opencv``).
        camera_axes: The axes of ``camera_frame``.
        **kwargs: ``weight``, ``priority``, ``name``, ``during`` (:class:`Task`).
    """

    is_task_function = False
    all_obstacles = True

    def __init__(
        self,
        d_engage: float = 0.7,
        d_follow: float = 0.65,
        speed: float = 0.3,
        normal_gain: float = 5.0,
        leave_angle_deg: float = 10.0,
        engage_angle_deg: float = 5.0,
        d_release: float = 1.2,
        *,
        laser_frame: str,
        camera_frame: str,
        camera_axes: CameraAxes = "paper",
        **kwargs: Any,
    ) -> None:
        super().__init__(**kwargs)
        self.laser_frame = laser_frame
        self.camera_frame = camera_frame
        self.camera_axes: CameraAxes = camera_axes
        if not 0.0 < d_follow <= d_engage <= d_release:
            raise ConfigError(
                "detour task: need 0 < d_follow <= d_engage <= d_release (m), got "
                f"{d_follow}, {d_engage}, {d_release}."
            )
        if not speed > 0.0:
            raise ConfigError(f"detour task: speed must be > 0 (m/s), got {speed}.")
        if not normal_gain >= 0.0:
            raise ConfigError(f"detour task: normal_gain must be >= 0 (1/m), got {normal_gain}.")
        for key, angle in (("leave", leave_angle_deg), ("engage", engage_angle_deg)):
            if not 0.0 <= angle < 90.0:
                raise ConfigError(
                    f"detour task: {key}_angle_deg must be in [0, 90) deg, got {angle}."
                )
        self.d_engage = float(d_engage)
        self.d_follow = float(d_follow)
        self.speed = float(speed)
        self.normal_gain = float(normal_gain)
        self.leave_sine = math.sin(math.radians(leave_angle_deg))
        self.engage_sine = math.sin(math.radians(engage_angle_deg))
        self.d_release = float(d_release)
        self.obstacle_reach = self.d_release  # every obstacle it reads is within d_release
        self.reset()

    def reset(self) -> None:
        """No detour, no side chosen."""
        self.side = 0
        """The kept side: +1 the tangent ``R(pi/2) n`` (obstacle on the right), -1, 0 none."""
        self.active = False
        """Whether a detour is under way."""
        self._left: tuple[int, FloatArray] | None = None
        # the side of the detour last ended, and where (the world point last followed)
        self._last: FloatArray | None = None  # the world point followed at the last step

    @property
    def envelopes(self) -> dict[str, float]:
        """``d_follow``, the distance kept while going round."""
        return {"d_follow": self.d_follow}

    def target_direction(
        self,
        context: ControlContext,
        point: FloatArray,
        pose: tuple[float, float, float] | None = None,
    ) -> FloatArray | None:
        """The unit direction from ``point`` (laser frame) to the target's centre, in the plane.

        ``pose`` is the laser frame's planar pose (default: at ``context.q``). ``None`` where the
        depths are not known or the target is at ``point``.
        """
        m = context.sensed
        depths = np.asarray(m.depths, dtype=np.float64)
        if len(depths) == 0 or not all(map(math.isfinite, depths.tolist())):
            return None
        s = np.asarray(m.s, dtype=np.float64).reshape(-1, 2)
        centre = np.array(
            [float(depths @ s[:, 0]), float(depths @ s[:, 1]), float(depths.sum())]
        ) / len(depths)
        camera = in_paper_axes(
            context.robot.frame_pose(context.q, self.camera_frame), self.camera_axes
        )
        world = camera[:2, :3] @ centre + camera[:2, 3]
        if pose is None:
            pose = context.robot.planar_pose(context.q, self.laser_frame)
        x, y, theta = pose
        c, s_ = math.cos(theta), math.sin(theta)
        dx, dy = world[0] - x, world[1] - y
        gx, gy = c * dx + s_ * dy - point[0], -s_ * dx + c * dy - point[1]
        size = math.hypot(gx, gy)
        if size == 0.0:
            return None
        return np.array([gx / size, gy / size])

    def _still_followed(
        self, pose: tuple[float, float, float], near: list[ObstacleMeasurement]
    ) -> ObstacleMeasurement | None:
        """The obstacle of ``near`` followed at the last step, if the detour followed one.

        Its closest point is within ``SAME_POINT`` (world) of the one followed then.
        """
        if self._last is None:
            return None
        last = self._last
        gap, found = min((_distance(world(pose, o), last), k) for k, o in enumerate(near))
        return near[found] if gap < SAME_POINT else None

    @staticmethod
    def _side(around: list[ObstacleMeasurement], g: FloatArray) -> int:
        """The side to pass on, judged on the obstacles within ``d_release`` (``around``).

        Of the two, the one on which an envelope leads away from every other
        (:meth:`_followed`, closest first); of those, the one whose envelope's tangent points
        the more towards the target (of both, if neither or both lead away).

        At a corner between two envelopes one tangent of each leads into the other, and on each
        side the base goes on along the one that leads out: the side is judged by that
        envelope, not by the blocking obstacle's tangent, which on the side towards the target
        may lead into the next envelope, the one the base would follow from there.
        """
        best, best_key = 1, (False, -math.inf)
        for side in (1, -1):
            followed, score = DetourTask._followed(side, around, around)
            n = followed.normal
            key = (score >= 0.0, float(side * (n[0] * g[1] - n[1] * g[0])))
            if key > best_key:
                best, best_key = side, key
        return best

    @staticmethod
    def _followed(
        side: int, near: list[ObstacleMeasurement], around: list[ObstacleMeasurement]
    ) -> tuple[ObstacleMeasurement, float]:
        """The obstacle whose envelope is followed on ``side``, and its score.

        Of those in ``near`` (within ``d_engage``); its score is how far its tangent leads away
        from the others (``>= 0``: from every one).

        The closest whose tangent leads away from every other one within ``d_release``
        (``around``: at a corner between two envelopes, the next one); else the one whose
        tangent approaches them the least. The others are those within ``d_release``, not
        ``d_engage``: an obstacle on the edge of ``d_engage`` would otherwise count one step and
        not the next, and the followed envelope, and the command, flip at every step.
        """
        best, best_score = near[0], -math.inf
        for o in near:
            n = o.normal
            tx, ty = -side * n[1], side * n[0]
            score = min(
                (float(tx * k.normal[0] + ty * k.normal[1]) for k in around if k is not o),
                default=0.0,
            )
            if score >= 0.0:
                return o, score
            if score > best_score:
                best, best_score = o, score
        return best, best_score

    def evaluate(self, context: ControlContext) -> TaskValue:
        """``J_P`` and ``-speed u / gain`` while going round, else inactive."""
        m = context.sensed
        seen = m.obstacles or (
            (m.obstacle,) if isinstance(m.obstacle, ObstacleMeasurement) else ()
        )
        nu = context.nu
        if not seen or seen[0].d >= self.d_release:
            self.side, self.active, self._left, self._last = 0, False, None, None
            return TaskValue.inactive(2, nu)
        closest = seen[0]
        reach = self.d_release if self.active else self.d_engage
        near = [o for o in seen if o.d < reach]
        pose = context.robot.planar_pose(context.q, self.laser_frame)
        g = self.target_direction(context, closest.reference_point, pose) if near else None
        if g is None:  # nothing near, or no target to go round towards
            self.active, self._last = False, None
            return TaskValue.inactive(2, nu)
        facing = [float(o.normal @ g) for o in near]
        if self.active:
            self.active = min(facing) < self.leave_sine
            if not self.active and self._last is not None:
                self._left = (self.side, self._last)
        elif min(facing) < -self.engage_sine:
            blocking = near[int(np.argmin(facing))]
            left = self._left  # the obstacle just left, if it is this one, met again
            if left is not None and _distance(world(pose, blocking), left[1]) >= SAME_OBSTACLE:
                left = None
            # ... is gone round again (on the same side) only if the target is as far into it
            # as a detour leaves it clear: the base sliding along its envelope turns g slowly
            # towards it, and each crossing of the engaging angle would go round once more (by
            # a goal: a cycle)
            self.active = left is None or min(facing) < -self.leave_sine
            if self.active:
                around = [o for o in seen if o.d < self.d_release]
                self.side = left[0] if left is not None else self._side(around, g)
        if not self.active:
            self.side, self._last = 0, None
            return TaskValue.inactive(2, nu)
        candidates = [o for o in near if o.d < self.d_engage] or near[:1]
        followed, _ = self._followed(
            self.side, candidates, [o for o in seen if o.d < self.d_release]
        )
        kept = self._still_followed(pose, candidates)
        if kept is not None and kept is not followed:
            n_new, n_kept = followed.normal, kept.normal
            if float(n_new @ n_kept) < -GAP_COSINE:  # the far side of a gap, not a corner
                followed = kept
        self._last = world(pose, followed)
        n = followed.normal
        tangent = self.side * np.array([-n[1], n[0]])
        u = tangent + self.normal_gain * (self.d_follow - followed.d) * n
        u = u / math.hypot(u[0], u[1])
        J_P = context.robot.planar_point_jacobian(
            context.q, self.laser_frame, followed.reference_point
        )
        path = -self.speed * u  # J_P qdot = -gain e = speed u
        return TaskValue(path / self.gain, J_P)
