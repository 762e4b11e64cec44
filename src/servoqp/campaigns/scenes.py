"""Random scenes of a campaign: each a complete scenario mapping, drawn from its own seed.

The base scenario's robot is one of the paper's shape (:class:`~servoqp.robot.PaperShape`: a
unicycle base, a joint ``q1`` that turns the camera about the vertical; the paper's robot, a
Pioneer with a pan head, TIAGo's head). It starts at the origin, its base turned ``heading``
from the camera's line of sight and ``q1`` pointing the camera along ``+x`` (``q5`` at 0 where
the robot has one; its other joints as the base scenario says); the target faces it
``target_distance`` m ahead of the camera; the obstacles are circles about the straight line
from the base to the target, none closer than the distribution's clearances to the robot's
footprint (its outline's circumscribed circle) at the start and at the base's place at the goal,
to the target or to each other.
"""

from __future__ import annotations

import copy
import hashlib
import json
import math
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from scipy import ndimage

from servoqp.campaigns.spec import PASSAGE_CELL, PASSAGE_MARGIN, CampaignSpec, merged
from servoqp.config.loader import load_yaml, scenario_from_mapping
from servoqp.exceptions import ConfigError, RobotDescriptionError
from servoqp.robot.collision import CollisionGeometry, Solid, box, cylinder
from servoqp.sim.scenario import build_scenario, read_shape

TRIES = 200
"""Draws of one obstacle before the scene keeps fewer."""


def passable(
    circles: list[tuple[float, float, float]],
    start: tuple[float, float],
    goal: tuple[float, float],
    clearance: float,
    boxes: Sequence[tuple[float, float, float, float, float]] = (),
) -> bool:
    """Whether a point can go from ``start`` to ``goal`` keeping ``clearance`` from every circle.

    ``circles``: ``(x, y, radius)``, m; ``boxes``: rectangles ``(x, y, half length, half
    width, yaw)`` (m, rad), kept from as well. The free cells of a grid about them
    (:data:`~servoqp.campaigns.spec.PASSAGE_CELL`; a cell is free if its centre is at least
    ``radius + clearance`` from every centre, and ``clearance`` from every rectangle) are
    labelled into 8-connected regions; the way exists if ``start``'s cell and ``goal``'s are
    free and in one region.
    """
    round_boxes = [(x, y, math.hypot(a, b)) for x, y, a, b, _ in boxes]  # (for the extent)
    points = [start, goal] + [(x, y) for x, y, _ in [*circles, *round_boxes]]
    reach = max((r for _, _, r in [*circles, *round_boxes]), default=0.0) + clearance
    reach += PASSAGE_MARGIN
    low_x = min(p[0] for p in points) - reach
    low_y = min(p[1] for p in points) - reach
    high_x = max(p[0] for p in points) + reach
    high_y = max(p[1] for p in points) + reach
    xs = low_x + PASSAGE_CELL * np.arange(math.ceil((high_x - low_x) / PASSAGE_CELL) + 1)
    ys = low_y + PASSAGE_CELL * np.arange(math.ceil((high_y - low_y) / PASSAGE_CELL) + 1)
    free = np.ones((len(ys), len(xs)), dtype=bool)
    for cx, cy, r in circles:
        free &= np.hypot(xs[None, :] - cx, ys[:, None] - cy) >= r + clearance
    for cx, cy, a, b, yaw in boxes:  # each cell in the rectangle's axes
        dx, dy = xs[None, :] - cx, ys[:, None] - cy
        along = np.abs(math.cos(yaw) * dx + math.sin(yaw) * dy) - a
        across = np.abs(-math.sin(yaw) * dx + math.cos(yaw) * dy) - b
        free &= np.hypot(np.maximum(along, 0.0), np.maximum(across, 0.0)) >= clearance
    regions, _ = ndimage.label(free, structure=np.ones((3, 3)))

    def region(p: tuple[float, float]) -> int:
        i, j = round((p[1] - low_y) / PASSAGE_CELL), round((p[0] - low_x) / PASSAGE_CELL)
        return int(regions[i, j])

    first = region(start)
    return first != 0 and first == region(goal)


@dataclass(frozen=True)
class Scene:
    """One drawn scene.

    Attributes:
        index: Its number in the campaign.
        mapping: The scenario (without its controller), as YAML would give it.
        distance: The target's distance from the camera at the start, m.
        obstacles: How many obstacles it has.
        passable: Whether ``O0`` has a way to the goal with the distribution's ``passage``
            (True where it sets none).
    """

    index: int
    mapping: dict[str, Any]
    distance: float
    obstacles: int
    passable: bool = True


class SceneSampler:
    """Draws the scenes of a campaign (see the module docstring).

    Args:
        spec: The campaign.
        base_dir: The directory the campaign's paths are relative to.

    Raises:
        ConfigError: if the base scenario cannot be read, or its robot is not of the paper's
            shape, has no footprint, or cannot turn its camera over the distribution's
            headings.
    """

    def __init__(self, spec: CampaignSpec, base_dir: Path) -> None:
        self.spec = spec
        base_file = (base_dir / spec.base).resolve()
        data = load_yaml(base_file)
        if spec.sensors and isinstance(data, dict):  # the campaign's sensors over the base's
            data = merged(data, {"sensors": spec.sensors})
            try:
                scenario_from_mapping(data, str(base_file))
            except ConfigError as exc:
                raise ConfigError(f"sensors (merged into {base_file.name}): {exc}") from None
        config = scenario_from_mapping(data, str(base_file))
        if config.scene.target is None:
            raise ConfigError(
                f"{base_file}: a campaign's base is a scenario with a target (its robot, "
                "sensors, bounds and period are kept)."
            )
        self.base = dict(data)
        self.base_file = base_file
        self._scenario = build_scenario(config, base_file.parent, base_file)
        shape = self._scenario.shape
        if shape is None:  # why it is not: the reading without a camera
            raise ConfigError(
                f"{base_file}: a campaign draws its scenes for a robot of the paper's shape: "
                f"{read_shape(self._scenario.robot, None)}"
            )
        self._shape = shape
        robot = self._scenario.robot
        if robot.footprint is None:
            raise ConfigError(
                f"{base_file}: a campaign keeps its obstacles off the robot's footprint and "
                f"counts its collisions; {robot.name}'s base has no collision geometry: declare "
                "robot.footprint (its outline's corners, m)."
            )
        self.base_radius = float(np.max(np.hypot(*robot.footprint.T)))
        """The radius of the circle about the base's origin that holds its footprint, m."""
        self._check_headings(base_file)
        self._geometry: CollisionGeometry | None = None
        """The robot's collision geometry, where heights or shelves are drawn (kept off it)."""
        if spec.distribution.overhangs is not None or spec.distribution.obstacles.height:
            try:
                self._geometry = CollisionGeometry.from_robot(robot, self._scenario.package_dirs)
            except RobotDescriptionError as exc:
                raise ConfigError(
                    "distribution: tall obstacles and shelves are kept off the robot by its "
                    f"collision geometry, and {robot.name} has none: {exc}"
                ) from None
        target = config.scene.target
        self.side = target.side
        self.desired_distance = target.desired_distance

    def _check_headings(self, base_file: Path) -> None:
        """``q1`` reaches, within its limits, every heading the distribution draws."""
        limits = self._shape.joint_limits()
        low, high = float(limits.lower[0]), float(limits.upper[0])
        for heading in self.spec.distribution.heading_deg:
            q1 = math.pi / 2.0 - math.radians(heading)
            if not low - 1e-9 <= q1 <= high + 1e-9:
                joint = self._shape.frames.q1
                offset = self._shape.q1_offset
                raise ConfigError(
                    f"{base_file}: distribution.heading_deg {heading:g} turns {joint} to "
                    f"{math.degrees(q1 - offset):.1f} deg to point the camera along the line "
                    f"of sight; its limits are [{math.degrees(low - offset):.1f}, "
                    f"{math.degrees(high - offset):.1f}] deg: headings within "
                    f"[{90.0 - math.degrees(high):.1f}, {90.0 - math.degrees(low):.1f}] deg."
                )

    def digest(self) -> str:
        """A hash of all a row depends on: a resumed campaign must be the same one.

        The campaign's content, its base scenario as resolved (every default filled in, so an
        edit of the base file shows), and the bytes of the robot's description files (its URDF,
        its planar configuration or SRDF).
        """
        parts = [
            json.dumps(self.spec.model_dump(mode="json"), sort_keys=True),
            json.dumps(self._scenario.config.model_dump(mode="json"), sort_keys=True),
        ]
        for file in self.robot_files():
            parts.append(f"{file.name}:{hashlib.sha256(file.read_bytes()).hexdigest()}")
        return hashlib.sha256("\n".join(parts).encode()).hexdigest()[:16]

    def robot_files(self) -> list[Path]:
        """The files the base scenario's robot was read from."""
        robot = self._scenario.robot
        found = [robot.urdf_path, robot.description_file, robot.source]
        return sorted({Path(f).resolve() for f in found if f and Path(f).is_file()})

    def camera(self, theta: float, q1: float) -> tuple[float, float]:
        """The camera's position in the plane at the start, m."""
        q = self._shape.configuration([0.0, 0.0, theta, q1, 0.0])
        pose = self._scenario.sensors.camera.pose(q)  # type: ignore[union-attr]
        return float(pose[0, 3]), float(pose[1, 3])

    def draw(self, index: int) -> Scene:
        """Scene ``index`` (the same for the same campaign seed, whatever else is drawn)."""
        spec, d = self.spec, self.spec.distribution
        rng = np.random.default_rng(np.random.SeedSequence(spec.seed, spawn_key=(index,)))
        distance = float(rng.uniform(*d.target_distance))
        heading = math.radians(float(rng.uniform(*d.heading_deg)))
        q1 = math.pi / 2.0 - heading  # the camera's yaw is theta + q1 - pi/2: along +x
        cx, cy = self.camera(heading, q1)
        target = (cx + distance, cy)
        # The base's place at the goal: the camera at its desired distance, the base behind it
        # as at the start (the camera is at (cx, cy) from the base, at the origin).
        goal = (target[0] - self.desired_distance - cx, target[1] - cy)
        ends = (
            self._shape.configuration([0.0, 0.0, heading, q1, 0.0]),
            self._shape.configuration([goal[0], goal[1], 0.0, math.pi / 2.0, 0.0]),
        )  # the robot at the start, and at the goal facing the target
        obstacles = self._obstacles(rng, target, goal, ends)
        if d.overhangs is not None:
            obstacles += self._overhangs(rng, target, goal, obstacles, ends)
        way = True
        passage = d.obstacles.passage
        if passage is not None and obstacles:
            # O0, Dx ahead of the base: at the start, and at the goal facing the target; the
            # laser's obstacles (circles: a shelf's legs too, not its board)
            ahead = self._shape.parameters.Dx
            start = (ahead * math.cos(heading), ahead * math.sin(heading))
            circles = [(o["center"][0], o["center"][1], o["radius"])
                       for o in obstacles if o["type"] == "circle"]  # fmt: skip
            boards = [(o["center"][0], o["center"][1], 0.5 * o["size"][0], 0.5 * o["size"][1],
                       math.radians(o["yaw_deg"])) for o in obstacles
                      if o["type"] == "box" and self._seen_above(o)]  # fmt: skip
            way = passable(circles, start, (goal[0] + ahead, goal[1]), passage, boards)
        image_noise = float(rng.uniform(*d.image_noise_px))
        laser_noise = float(rng.uniform(*d.laser_noise_std))
        noise_seed = int(rng.integers(0, 2**31 - 1))
        mapping = copy.deepcopy(self.base)
        mapping.pop("controller", None)
        mapping.pop("description", None)
        mapping["name"] = f"{spec.name}-{index:05d}"
        mapping["description"] = (
            f"Scene {index} of campaign {spec.name} (seed {spec.seed}): the target "
            f"{distance:.2f} m ahead of the camera, the base turned {math.degrees(heading):.1f} "
            f"deg from it, {len(obstacles)} obstacle(s)."
        )
        mapping["scene"] = {
            "target": {
                "center": [round(target[0], 6), round(target[1], 6)],
                "facing_deg": 180.0,
                "side": self.side,
                "desired_distance": self.desired_distance,
            },
            "obstacles": obstacles,
        }
        mapping["initial"] = self._initial(heading, q1)
        simulation = dict(mapping.get("simulation") or {})
        dt = float(simulation.get("dt", 0.01))
        budget = spec.success.budget(distance)
        simulation.update(
            {
                "duration": round(math.ceil(budget / dt) * dt, 9),
                "image_noise_px": round(image_noise, 9),
                "seed": noise_seed,
            }
        )
        if spec.checks_links():
            simulation["link_collisions"] = True
        mapping["simulation"] = simulation
        sensors = dict(mapping.get("sensors") or {})
        if "laser" in sensors or self._scenario.sensors.laser is not None:
            laser = dict(sensors.get("laser") or {})
            laser["noise_std"] = round(laser_noise, 9)
            sensors["laser"] = laser
        mapping["sensors"] = sensors
        return Scene(index, mapping, distance, len(obstacles), way)

    def _seen_above(self, board: dict[str, Any]) -> bool:
        """Whether the base scenario's laser sees ``board`` (a box) within its band."""
        laser = self._scenario.config.sensors.laser
        if laser is None or laser.band_m is None:
            return False
        low, high = laser.band_m
        middle, half = float(board["center"][2]), 0.5 * float(board["size"][2])
        return middle - half <= high and middle + half >= low

    def _initial(self, heading: float, q1: float) -> dict[str, Any]:
        """The start: the base at the origin turned ``heading``, ``q1`` and ``q5 = 0``.

        ``q1`` is the paper's angle; the joints by their short names where the robot gives
        them; the base scenario's other joints kept.
        """
        robot, shape = self._scenario.robot, self._shape
        alias = {joint: short for short, joint in robot.joint_aliases.items()}
        initial = dict(self.base.get("initial") or {})
        drawn = {shape.frames.q1: round(math.degrees(q1 - shape.q1_offset), 9)}
        if shape.frames.q5 is not None:
            drawn[shape.frames.q5] = 0.0
        named = {*drawn, *(alias[joint] for joint in drawn if joint in alias)}
        if "joints" in initial:  # the drawn joints said once, in degrees
            initial["joints"] = {k: v for k, v in initial["joints"].items() if k not in named}
        joints = {k: v for k, v in (initial.get("joints_deg") or {}).items() if k not in named}
        for joint, value in drawn.items():
            joints[alias.get(joint, joint)] = value
        initial.update(x=0.0, y=0.0, theta_deg=round(math.degrees(heading), 9))
        initial["joints_deg"] = joints
        return initial

    def scenes(self, count: int | None = None) -> tuple[list[Scene], list[int]]:
        """The first ``count`` passable scenes (default: ``scenes``), and the indices dropped.

        In index order; a dropped scene is one without a way through (:func:`passable`).

        Raises:
            ConfigError: if fewer than one scene in ten is passable (the distribution leaves
                no way through).
        """
        dropped: list[int] = []
        return list(self.iter_scenes(count, dropped)), dropped

    def iter_scenes(self, count: int | None, dropped: list[int]) -> Iterator[Scene]:
        """:meth:`scenes` drawn one at a time, as they are taken.

        A campaign of a million scenes holds none ahead of its runs; each index dropped is
        appended to ``dropped``.

        Raises:
            ConfigError: as :meth:`scenes`, when it happens.
        """
        kept = 0
        index = 0
        count = self.spec.scenes if count is None else count
        while kept < count:
            scene = self.draw(index)
            if scene.passable:
                kept += 1
                yield scene
            else:
                dropped.append(index)
            index += 1
            if len(dropped) > 10 + 9 * max(1, kept):
                raise ConfigError(
                    f"distribution.obstacles.passage: {len(dropped)} of the first {index} "
                    "scenes have no way through; widen the distribution or lower passage."
                )

    def _obstacles(
        self,
        rng: np.random.Generator,
        target: tuple[float, float],
        goal: tuple[float, float],
        ends: tuple[Any, Any],
    ) -> list[dict[str, Any]]:
        """Circles about the line from the base (the origin) to the target.

        With heights drawn, each circle (a cylinder of its height) also keeps
        ``start_clearance`` from every link of the robot at both ``ends`` (its configurations
        at the start and at the goal: an arm reaching over a low obstacle would be in a tall
        one).
        """
        o = self.spec.distribution.obstacles
        count = int(rng.integers(o.count[0], o.count[1] + 1))
        length = math.hypot(*target)
        ux, uy = target[0] / length, target[1] / length
        placed: list[tuple[float, float, float, float | None]] = []
        for _ in range(count):
            for _ in range(TRIES):
                r = float(rng.uniform(*o.radius))
                s = float(rng.uniform(*o.along)) * length
                w = float(rng.uniform(*o.lateral))
                height = None if o.height is None else float(rng.uniform(*o.height))
                x, y = s * ux - w * uy, s * uy + w * ux
                keep = (
                    math.hypot(x, y) >= r + self.base_radius + o.start_clearance
                    and math.hypot(x - goal[0], y - goal[1])
                    >= r + self.base_radius + o.start_clearance
                    and math.hypot(x - target[0], y - target[1]) >= r + o.target_clearance
                    and all(math.hypot(x - a, y - b) >= r + c + o.gap for a, b, c, _ in placed)
                )
                if keep and height is not None:
                    solid = cylinder("circle", (x, y), r, 0.0, round(height, 6))
                    keep = self._clear([solid], ends, o.start_clearance)
                if keep:
                    placed.append((x, y, r, height))
                    break
        circles = []
        for x, y, r, height in placed:
            circle: dict[str, Any] = {
                "type": "circle", "center": [round(x, 6), round(y, 6)], "radius": round(r, 6)
            }  # fmt: skip
            if height is not None:
                circle["height"] = round(height, 6)
            circles.append(circle)
        return circles

    def _overhangs(
        self,
        rng: np.random.Generator,
        target: tuple[float, float],
        goal: tuple[float, float],
        obstacles: list[dict[str, Any]],
        ends: tuple[Any, Any],
    ) -> list[dict[str, Any]]:
        """Shelves over the path: a board and its two legs each (:class:`OverhangDistribution`).

        A shelf whose legs would come nearer the start, the goal, the target or another
        obstacle than the distribution's clearances, or whose board nearer the target than its
        clearance or any link of the robot at the start and at the goal (``ends``: its
        configurations there) than ``start_clearance``, is drawn again (at most
        :data:`TRIES`).
        """
        h = self.spec.distribution.overhangs
        o = self.spec.distribution.obstacles
        assert h is not None
        count = int(rng.integers(h.count[0], h.count[1] + 1))
        length = math.hypot(*target)
        ux, uy = target[0] / length, target[1] / length
        yaw = math.atan2(uy, ux)
        placed = [(c["center"][0], c["center"][1], c["radius"]) for c in obstacles]
        shelves: list[dict[str, Any]] = []
        r = h.leg_radius
        for _ in range(count):
            for _ in range(TRIES):
                s = float(rng.uniform(*h.along)) * length
                side = 1.0 if rng.uniform() < 0.5 else -1.0
                edge = float(rng.uniform(*h.edge))
                size = (float(rng.uniform(*h.length)), float(rng.uniform(*h.depth)))
                bottom = float(rng.uniform(*h.height))
                w = side * (edge + 0.5 * size[1])  # the board's centre from the line
                cx, cy = s * ux - w * uy, s * uy + w * ux
                far = side * (edge + size[1] - r)  # the legs, under the far side's corners
                legs = [
                    (s * ux + a * ux - far * uy, s * uy + a * uy + far * ux)
                    for a in (-0.5 * size[0] + r, 0.5 * size[0] - r)
                ]
                keep = all(
                    math.hypot(x, y) >= r + self.base_radius + o.start_clearance
                    and math.hypot(x - goal[0], y - goal[1])
                    >= r + self.base_radius + o.start_clearance
                    and math.hypot(x - target[0], y - target[1]) >= r + o.target_clearance
                    and all(math.hypot(x - a, y - b) >= r + c + o.gap for a, b, c in placed)
                    for x, y in legs
                )
                tx, ty = target[0] - cx, target[1] - cy  # the target in the board's axes
                gap = math.hypot(max(abs(tx * ux + ty * uy) - 0.5 * size[0], 0.0),
                                 max(abs(-tx * uy + ty * ux) - 0.5 * size[1], 0.0))  # fmt: skip
                board = box("board", (cx, cy, bottom + 0.5 * h.thickness),
                            (size[0], size[1], h.thickness), yaw)  # fmt: skip
                posts = [cylinder("leg", leg, r, 0.0, bottom + h.thickness) for leg in legs]
                keep = (keep and gap >= o.target_clearance
                        and self._clear([board, *posts], ends, o.start_clearance))  # fmt: skip
                if keep:
                    top, middle = bottom + h.thickness, bottom + 0.5 * h.thickness
                    shelves.append({
                        "type": "box",
                        "center": [round(cx, 6), round(cy, 6), round(middle, 6)],
                        "size": [round(size[0], 6), round(size[1], 6), round(h.thickness, 6)],
                        "yaw_deg": round(math.degrees(yaw), 6),
                    })  # fmt: skip
                    for x, y in legs:
                        placed.append((x, y, r))
                        shelves.append({"type": "circle", "center": [round(x, 6), round(y, 6)],
                                        "radius": r, "height": round(top, 6)})  # fmt: skip
                    break
        return shelves

    def _clear(self, solids: list[Solid], ends: tuple[Any, Any], clearance: float) -> bool:
        """Whether ``solids`` keep ``clearance`` from every link at both ``ends``."""
        assert self._geometry is not None  # (drawn with heights or shelves only)
        near = self._geometry.with_obstacles(solids, self_collision=False)
        return all(near.proximities(q, clearance).closest()[1] >= clearance for q in ends)
