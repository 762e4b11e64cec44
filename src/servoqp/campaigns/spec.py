"""A campaign's YAML: the scene distribution, its seed, the controllers, what success is.

A campaign draws ``scenes`` random scenes of a robot of the paper's shape (the paper's, a
Pioneer with a pan head, TIAGo) from :class:`SceneDistribution`
and runs each under every controller of ``controllers``. Scene ``i`` is drawn from its own
generator (``numpy.random.SeedSequence(seed).spawn``), so that it is the same whatever the
number of scenes, the workers or the engine. docs/campaigns.md describes the keys.
"""

from __future__ import annotations

import copy
import math
import re
from pathlib import Path
from typing import Annotated, Any

import yaml
from pydantic import (
    Field,
    NonNegativeFloat,
    PositiveFloat,
    ValidationError,
    model_validator,
)

from servoqp.config.base import StrictModel
from servoqp.config.loader import find_file, load_yaml, validation_error
from servoqp.exceptions import ConfigError

MAX_SCENES = 1_000_000
"""The most scenes a campaign may draw."""


Interval = tuple[float, float]

PASSAGE_CELL = 0.02
"""The grid of the passage search, m."""

PASSAGE_MARGIN = 3.0
"""How far the passage search looks beyond the start, the goal and the obstacles, m."""

MAX_PASSAGE_CELLS = 10_000_000
"""The most cells the passage search's grid may have (a scene of the bundled campaign needs
about 0.8 million; at this bound one search holds about 100 MB)."""

ROBOT_REACH = 4.0
"""How far the robot's start and goal (its base, its arm's base O0) lie from the camera's line,
at most, m: room the passage search's grid keeps beside the obstacles."""

LENGTH = Annotated[float, Field(gt=0.0, le=1000.0)]
"""A distance of the distribution, m: finite and at most a kilometre."""

OFFSET = Annotated[float, Field(ge=-1000.0, le=1000.0)]
"""An offset of the distribution, m."""

SHARE = Annotated[float, Field(ge=0.0, le=1.0)]
"""A fraction of the way from the base to the target."""


def _ordered(name: str, interval: tuple[float, float]) -> None:
    if interval[0] > interval[1]:
        raise ValueError(f"{name}: [low, high] with low <= high, got {list(interval)}")


def _along(default: tuple[float, float]) -> Any:
    """The ``along`` interval of what is drawn about the line from the base to the target."""
    return Field(
        default,
        description="Where along the line from the base to the target, as a fraction of its "
        "length, [least, most] (uniform).",
    )


class ObstacleDistribution(StrictModel):
    """Circular obstacles about the straight line from the base to the target."""

    count: tuple[Annotated[int, Field(ge=0, le=50)], Annotated[int, Field(ge=0, le=50)]] = Field(
        (1, 5), description="How many obstacles, [least, most] (uniform)."
    )
    radius: tuple[LENGTH, LENGTH] = Field(
        (0.1, 0.4), description="Radius, [least, most], m (uniform)."
    )
    along: tuple[SHARE, SHARE] = _along((0.15, 0.8))
    lateral: tuple[OFFSET, OFFSET] = Field(
        (-0.8, 0.8), description="Offset of the centre from the line, [least, most], m (uniform)."
    )
    gap: Annotated[float, Field(ge=0.0, le=1000.0)] = Field(
        0.1, description="Least free space between two obstacles, m (an obstacle closer is drawn "
        "again)."
    )  # fmt: skip
    start_clearance: Annotated[float, Field(ge=0.0, le=1000.0)] = Field(
        0.5, description="Least free space between an obstacle and the robot's start, m."
    )
    target_clearance: Annotated[float, Field(ge=0.0, le=1000.0)] = Field(
        1.5, description="Least distance from an obstacle's surface to the target, m."
    )
    height: tuple[LENGTH, LENGTH] | None = Field(
        None,
        description="Each obstacle's height, [least, most], m (uniform; null: the base "
        "scenario's circles' height, 0.4 m, under the paper robot's arm).",
    )
    passage: Annotated[float, Field(ge=0.0, le=1000.0)] | None = Field(
        0.6,
        description="A scene counts only if O0 (the camera joint's axis: the paper's arm base) "
        "has a way from its start to its place at the goal that keeps this far from every "
        "obstacle (a search on a 2 cm grid); "
        "a scene without one is dropped, the next index drawn, and the report counts the "
        "dropped ones, m (null: keep every scene).",
    )

    @model_validator(mode="after")
    def _intervals(self) -> ObstacleDistribution:
        for name in ("count", "radius", "along", "lateral", "height"):
            if getattr(self, name) is not None:
                _ordered(name, getattr(self, name))
        return self


class OverhangDistribution(StrictModel):
    """Shelves whose board juts over the path: the laser sees their legs, not the board.

    Each a board (a box along the line from the base to the target) on two legs at its far
    side's corners; its near edge ``edge`` m from the line (negative: over it).
    """

    count: tuple[Annotated[int, Field(ge=0, le=20)], Annotated[int, Field(ge=0, le=20)]] = Field(
        (0, 2), description="How many shelves, [least, most] (uniform)."
    )
    along: tuple[SHARE, SHARE] = _along((0.2, 0.8))
    edge: tuple[OFFSET, OFFSET] = Field(
        (-0.2, 0.3),
        description="The board's near edge from the line, [least, most], m (uniform; negative: "
        "over it; the side, left or right, drawn evenly).",
    )
    height: tuple[LENGTH, LENGTH] = Field(
        (0.45, 0.6), description="The board's lower face above the floor, [least, most], m."
    )
    length: tuple[LENGTH, LENGTH] = Field(
        (0.6, 1.2), description="The board's side along the line, [least, most], m."
    )
    depth: tuple[LENGTH, LENGTH] = Field(
        (0.4, 0.8), description="The board's side across the line, [least, most], m."
    )
    thickness: LENGTH = Field(0.05, description="The board's thickness, m.")
    leg_radius: LENGTH = Field(0.03, description="Its legs' radius, m.")

    @model_validator(mode="after")
    def _intervals(self) -> OverhangDistribution:
        for name in ("count", "along", "edge", "height", "length", "depth"):
            _ordered(name, getattr(self, name))
        return self


class SceneDistribution(StrictModel):
    """The scenes: the target ahead of the camera, the base's heading, obstacles, noise."""

    target_distance: tuple[LENGTH, LENGTH] = Field(
        (6.0, 14.0),
        description="The target's distance from the camera at the start, along its optical "
        "axis, [least, most], m (uniform).",
    )
    heading_deg: Interval = Field(
        (-45.0, 45.0),
        description="The base's heading from the camera's line of sight, [least, most], deg "
        "(uniform); the joint that turns the camera (the paper's q1) points it at the target.",
    )
    obstacles: ObstacleDistribution = Field(default_factory=ObstacleDistribution)
    overhangs: OverhangDistribution | None = Field(
        None, description="Shelves jutting over the path at the arm's height (null: none)."
    )
    image_noise_px: tuple[NonNegativeFloat, NonNegativeFloat] = Field(
        (0.0, 0.0), description="Image noise, px, [least, most] (uniform)."
    )
    laser_noise_std: tuple[NonNegativeFloat, NonNegativeFloat] = Field(
        (0.0, 0.0), description="Laser range noise, m, [least, most] (uniform)."
    )

    @model_validator(mode="after")
    def _intervals(self) -> SceneDistribution:
        for name in ("target_distance", "heading_deg", "image_noise_px", "laser_noise_std"):
            _ordered(name, getattr(self, name))
        if not (self.heading_deg[0] > -90.0 and self.heading_deg[1] < 90.0):
            raise ValueError("heading_deg: within (-90, 90) deg, where the arm can aim")
        cells = self.passage_cells()
        if cells > MAX_PASSAGE_CELLS:
            o = self.obstacles
            raise ValueError(
                f"the passage search's grid would hold up to {cells:.3g} cells of "
                f"{100 * PASSAGE_CELL:g} cm (target_distance up to {self.target_distance[1]:g} m, "
                f"lateral up to {max(map(abs, o.lateral)):g} m, radius up to {o.radius[1]:g} m, "
                f"passage {o.passage:g} m); at most {MAX_PASSAGE_CELLS:.0e}: a smaller scene, or "
                "passage: null (no search)"
            )
        return self

    def passage_cells(self) -> int:
        """The most cells the passage search's grid of one scene can hold (0: no search)."""
        o = self.obstacles
        if o.passage is None:
            return 0
        reach = o.radius[1] + o.passage + PASSAGE_MARGIN + ROBOT_REACH
        along = self.target_distance[1] + 2.0 * reach
        across = 2.0 * (max(map(abs, o.lateral)) + reach)
        return math.ceil(along / PASSAGE_CELL + 1) * math.ceil(across / PASSAGE_CELL + 1)


class SuccessConfig(StrictModel):
    """What a run must do to succeed (docs/campaigns.md, "Success")."""

    feature_error: PositiveFloat = Field(
        0.05, description="||s - s*|| (normalised coordinates) to reach and keep."
    )
    budget_s: PositiveFloat = Field(60.0, description="The time budget's constant part, s.")
    budget_per_m_s: NonNegativeFloat = Field(
        12.0, description="The time budget's part per metre of target distance, s/m."
    )
    stuck_window_s: PositiveFloat = Field(
        20.0, description="A run is stuck if its base moves less than stuck_distance_m in the "
        "last stuck_window_s without having converged, s."
    )  # fmt: skip
    stuck_distance_m: PositiveFloat = Field(0.01, description="See stuck_window_s, m.")
    chatter_window_s: PositiveFloat = Field(
        10.0, description="The window of the last seconds in which chattering is counted, s."
    )
    chatter_per_s: PositiveFloat = Field(
        5.0, description="A run chatters above this many sign changes of v or omega per second "
        "(among commands above 1e-3 in size) in the last chatter_window_s."
    )  # fmt: skip

    def budget(self, distance: float) -> float:
        """The time budget of a scene whose target is ``distance`` m away, s."""
        return self.budget_s + self.budget_per_m_s * distance


def _no_faults() -> dict[str, dict[str, Any]]:
    return {"none": {}}


NAME = re.compile(r"[A-Za-z0-9_-][A-Za-z0-9_.-]{0,63}")
"""A controller's or a fault level's name: it becomes part of file names."""


class CampaignSpec(StrictModel):
    """A campaign (see the module docstring)."""

    name: str = Field(description="The campaign's name.")
    description: str = Field("", description="What it measures.")
    base: str = Field(
        description="A scenario file (robot, sensors, bounds, simulation's dt) the scenes are "
        "drawn on, relative to this file: a robot of the paper's shape (a unicycle base, a "
        "joint that turns the camera about the vertical) with a footprint."
    )
    seed: Annotated[int, Field(ge=0, lt=2**63)] = Field(0, description="The campaign's seed.")
    scenes: Annotated[int, Field(ge=1, le=MAX_SCENES)] = Field(100, description="How many scenes.")
    distribution: SceneDistribution = Field(default_factory=SceneDistribution)
    success: SuccessConfig = Field(default_factory=SuccessConfig)
    controllers: dict[str, dict[str, Any]] = Field(
        description="The controllers to compare, by name: each a scenario's controller section."
    )
    obstacle_free: bool | Annotated[int, Field(ge=0, le=MAX_SCENES)] = Field(
        True,
        description="Also run every controller on each scene without its obstacles (the "
        "success definition's check that the budget is enough): true, false, or how many of "
        "the first scenes.",
    )
    sensors: dict[str, Any] = Field(
        default_factory=dict,
        description="Merged into the base scenario's sensors for every scene, key by key (e.g. "
        "{laser: {band_m: [0.3, 0.7]}}: the laser sees what the arm could meet).",
    )
    link_collisions: bool | None = Field(
        None,
        description="Check every link of the robot against every obstacle at each step (the "
        "robot's collision geometry; a touch ends the run collided); false: the base's "
        "footprint only; null: where the distribution draws heights or overhangs (the default "
        "circles, 0.4 m high, pass under the paper robot's arm).",
    )

    def checks_links(self) -> bool:
        """Whether the scenes' runs check every link (``link_collisions``)."""
        if self.link_collisions is not None:
            return self.link_collisions
        d = self.distribution
        return d.obstacles.height is not None or d.overhangs is not None

    fault_levels: dict[str, dict[str, Any]] = Field(
        default_factory=_no_faults,
        description="Sensor faults to run each scene under, by name: each a mapping merged "
        "into the scenario (e.g. {sensors: {camera: {dropout: 0.1}}}); the obstacle-free runs "
        "use the first.",
    )

    def free_scenes(self) -> int:
        """How many of the first scenes also run without their obstacles."""
        if isinstance(self.obstacle_free, bool):
            return self.scenes if self.obstacle_free else 0
        return min(self.obstacle_free, self.scenes)

    @model_validator(mode="after")
    def _controllers(self) -> CampaignSpec:
        for key, names in (("controllers", self.controllers), ("fault_levels", self.fault_levels)):
            for name in names:  # each names files (reproducers/<controller>-<level>-...)
                if not NAME.fullmatch(str(name)):
                    raise ValueError(
                        f"{key}.{name}: a name of letters, digits, '_', '-' and '.' (at most 64, "
                        "not starting with '.'): it names the reproducers' files"
                    )
        if not self.controllers:
            raise ValueError("controllers: name at least one controller")
        for name, section in self.controllers.items():
            if not isinstance(section, dict) or "law" not in section:
                raise ValueError(f"controllers.{name}: a controller section with its law")
        if not self.fault_levels:
            raise ValueError("fault_levels: name at least one level ({none: {}} for none)")
        for name, level in self.fault_levels.items():
            wrong = sorted(set(level) - {"sensors", "simulation"})
            if wrong:
                raise ValueError(
                    f"fault_levels.{name}: {', '.join(wrong)}: a level sets sensors and "
                    "simulation keys only"
                )
        return self


def merged(base: dict[str, Any], overrides: dict[str, Any]) -> dict[str, Any]:
    """``base`` with ``overrides`` merged in, mapping by mapping (a copy)."""
    result = copy.deepcopy(base)
    for key, value in overrides.items():
        if isinstance(value, dict) and isinstance(result.get(key), dict):
            result[key] = merged(result[key], value)
        else:
            result[key] = copy.deepcopy(value)
    return result


def load_campaign(path: str | Path) -> tuple[CampaignSpec, Path]:
    """A campaign file, validated, and the directory its paths are relative to.

    Raises:
        ConfigError: naming the file and the key path of what is wrong.
    """
    file = find_file(path, "campaign")
    data = load_yaml(file)
    if not isinstance(data, dict):
        raise ConfigError(f"{file}: a campaign is a mapping of keys.")
    try:
        spec = CampaignSpec.model_validate(data)
    except ValidationError as exc:
        raise validation_error(exc, CampaignSpec, str(file)) from None
    return spec, file.resolve().parent


def dump(data: Any) -> str:
    """YAML of plain data, in the order given."""
    return yaml.safe_dump(data, sort_keys=False, allow_unicode=True)
