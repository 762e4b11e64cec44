"""The marker detector against the exact projection: corner error and loss against distance and
viewing angle, and the paper's scenes run on detections beside the projection.

Run: ``.venv/bin/python scripts/detection_accuracy.py [--out docs/figures/detection]``.

The target of ``configs/paper_method2.yaml`` (a 0.5 m marker, a 640 x 480 camera, f = 600 px)
seen from ``distance`` m along a line at ``angle`` from its normal, the camera looking at its
centre, with blur 0.7 px and 3 grey levels of noise. Per cell, 20 poses (a small random offset of
the camera's aim): the share of frames where the marker is found and the largest corner error.
Then each scene under its own controller, with the projection and with detections at 30 Hz,
120 s (or the scene's duration): the final ``||s - s*||``, the least ``d``, the frames lost.
Writes ``accuracy.png`` and prints the tables that docs/sensors.md quotes.
"""

from __future__ import annotations

import argparse
import copy
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import yaml

from servoqp.config.loader import BUNDLED, scenario_from_mapping
from servoqp.runs.runner import load
from servoqp.sensors.camera import camera_looking_at
from servoqp.sensors.fiducial import MarkerDetector, MarkerRenderer, MarkerSpec
from servoqp.sim.scenario import build_scenario

ROOT = Path(__file__).resolve().parent.parent
DISTANCES = (1.0, 2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 14.0)
ANGLES = (0.0, 20.0, 40.0, 55.0, 65.0, 75.0)
SCENES = ("paper_method1", "paper_method2", "paper_law16", "hqp_three_obstacles", "clutter")


def accuracy(samples: int) -> tuple[np.ndarray, np.ndarray]:
    """Per (distance, angle): the detected share and the largest corner error, px."""
    scenario = load("paper_method2")
    camera = scenario.sensors.camera
    assert camera is not None
    assert scenario.scene.target is not None
    points = scenario.scene.target.points
    centre = points.mean(axis=0)
    facing = math.radians(scenario.config.scene.target.facing_deg)  # type: ignore[union-attr]
    renderer = MarkerRenderer(MarkerSpec(), camera.camera, points, blur_sigma_px=0.7,
                              noise_std=3.0)  # fmt: skip
    detector = MarkerDetector(MarkerSpec())
    rng = np.random.default_rng(0)
    found = np.zeros((len(DISTANCES), len(ANGLES)))
    error = np.full((len(DISTANCES), len(ANGLES)), np.nan)
    for i, distance in enumerate(DISTANCES):
        for j, angle in enumerate(ANGLES):
            heading = facing + math.radians(angle)
            worst, hits = 0.0, 0
            for _ in range(samples):
                eye = centre + distance * np.array([math.cos(heading), math.sin(heading), 0.0])
                look = math.atan2(centre[1] - eye[1], centre[0] - eye[0]) + rng.normal(0, 0.02)
                pose = camera_looking_at(eye, look)
                corners = detector.detect(renderer.render(pose))
                if corners is not None:
                    hits += 1
                    worst = max(worst, float(np.abs(corners - renderer.exact_corners(pose)).max()))
            found[i, j] = hits / samples
            error[i, j] = worst if hits else np.nan
    return found, error


def scenes() -> list[tuple[str, str, str, float, float, int]]:
    """Each scene, projection and detection: its final error, least d and lost frames."""
    rows = []
    for name in SCENES:
        data = yaml.safe_load((BUNDLED / f"{name}.yaml").read_text())
        for features in ("projection", "detection"):
            variant = copy.deepcopy(data)
            if features == "detection":
                variant.setdefault("sensors", {})["camera"] = {
                    "features": "detection", "frame_rate_hz": 30.0, "image_blur_px": 0.7,
                    "image_grey_noise": 3.0, "max_jump_px": 20.0,
                }  # fmt: skip
            built = build_scenario(scenario_from_mapping(variant, name), BUNDLED)
            result = built.simulator().run(built.q0)
            lost = built.sensors.marker.lost if built.sensors.marker is not None else 0
            d = result.log["d"]
            least = float(np.min(d[np.isfinite(d)])) if np.isfinite(d).any() else math.nan
            rows.append((name, features, result.status, float(result.log["feature_error"][-1]),
                         least, lost))  # fmt: skip
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "figures" / "detection")
    parser.add_argument("--samples", type=int, default=20)
    args = parser.parse_args()
    found, error = accuracy(args.samples)
    args.out.mkdir(parents=True, exist_ok=True)
    fig, (left, right) = plt.subplots(1, 2, figsize=(11.0, 4.0), constrained_layout=True)
    for j, angle in enumerate(ANGLES):
        left.plot(DISTANCES, error[:, j], "o-", lw=1.2, label=f"{angle:g} deg")
        right.plot(DISTANCES, 100 * found[:, j], "o-", lw=1.2, label=f"{angle:g} deg")
    left.set_xlabel("distance to the target (m)")
    left.set_ylabel("largest corner error (px)")
    left.set_title("Corner error against the exact projection")
    right.set_xlabel("distance to the target (m)")
    right.set_ylabel("frames with the marker found (%)")
    right.set_title("Detection")
    for ax in (left, right):
        ax.grid(alpha=0.3)
        ax.legend(title="viewing angle", fontsize=7)
    fig.suptitle("The 0.5 m marker, 640 x 480 px, f = 600 px, blur 0.7 px, noise 3 grey levels")
    fig.savefig(args.out / "accuracy.png", dpi=110)
    head = "| distance, m | " + " | ".join(f"{a:g} deg" for a in ANGLES) + " |"
    print(head)
    print("|---" * (len(ANGLES) + 1) + "|")
    for i, distance in enumerate(DISTANCES):
        cells = [
            f"{100 * found[i, j]:.0f} %, {error[i, j]:.2f} px" if found[i, j] else "0 %"
            for j in range(len(ANGLES))
        ]
        print(f"| {distance:g} | " + " | ".join(cells) + " |")
    print()
    print("| scene | features | status | final ||s - s*|| | least d, m | frames lost |")
    print("|---|---|---|---|---|---|")
    for name, features, status, final, least, lost in scenes():
        final_text = f"{final:.2e}" if math.isfinite(final) else "n/a"
        least_text = f"{least:.3f}" if math.isfinite(least) else "n/a"
        print(f"| {name} | {features} | {status} | {final_text} | {least_text} | {lost} |")


if __name__ == "__main__":
    main()
