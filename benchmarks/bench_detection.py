"""Speed of the camera from pixels: rendering the marker and detecting it, per 640 x 480 frame.

Run: ``.venv/bin/python benchmarks/bench_detection.py [--frames N] [--blur PX] [--noise GREY]``.

Poses along the method-2 approach (the target 7 m to 1 m away). Prints the median and the 90th
percentile of the rendering (``warpPerspective``, the silhouettes, blur and noise) and of the
detection (OpenCV's ArUco detector with sub-pixel corners), each over all the frames, and how the
detection compares with the 10 ms a 30 Hz camera leaves it (issue: under 10 ms per frame), and
the largest corner error against the exact projection.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from servoqp.runs.runner import load
from servoqp.sensors.fiducial import MarkerDetector, MarkerRenderer, MarkerSpec

BUDGET_MS = 10.0
"""What a frame may take to be detected at 30 Hz with time to spare for the control, ms."""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--frames", type=int, default=300)
    parser.add_argument("--blur", type=float, default=0.7, help="Gaussian blur sigma, px.")
    parser.add_argument("--noise", type=float, default=3.0, help="grey-level noise std.")
    args = parser.parse_args()
    scenario = load("paper_method2")
    camera = scenario.sensors.camera
    assert camera is not None
    renderer = MarkerRenderer(
        MarkerSpec(), camera.camera, scenario.scene.target.points,
        list(zip(scenario.scene.obstacles, scenario.scene.obstacle_heights, strict=True)),
        blur_sigma_px=args.blur, noise_std=args.noise,
    )  # fmt: skip
    detector = MarkerDetector(MarkerSpec())
    rendering, detecting, errors = [], [], []
    for k in range(args.frames):
        q = scenario.q0 + [6.0 * k / args.frames, 0.0, 0.0, 0.0, 0.0]
        pose = camera.pose(q)
        start = time.perf_counter()
        image = renderer.render(pose)
        middle = time.perf_counter()
        corners = detector.detect(image)
        end = time.perf_counter()
        rendering.append(1e3 * (middle - start))
        detecting.append(1e3 * (end - middle))
        if corners is not None:
            errors.append(float(np.abs(corners - renderer.exact_corners(pose)).max()))
    width, height = camera.intrinsics.width, camera.intrinsics.height
    print(f"{args.frames} frames of {width} x {height} px, blur {args.blur:g} px, noise "
          f"{args.noise:g}")  # fmt: skip
    for name, times in (("render", rendering), ("detect", detecting)):
        p90 = float(np.percentile(times, 90))
        print(
            f"{name:>8}: median {statistics.median(times):6.2f} ms, 90th percentile {p90:6.2f} ms"
        )
    verdict = "within" if statistics.median(detecting) < BUDGET_MS else "over"
    print(f"detection {verdict} the {BUDGET_MS:g} ms budget of a 30 Hz camera")
    print(f"found in {len(errors)} of {args.frames} frames; corner error at most "
          f"{max(errors):.3f} px, median {statistics.median(errors):.3f} px")  # fmt: skip


if __name__ == "__main__":
    main()
