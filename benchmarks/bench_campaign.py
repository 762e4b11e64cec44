"""Wall time of a campaign's runs, and what its whole plan costs on W workers at that pace.

Runs the first ``--scenes`` scenes of a campaign (default: the bundled ``clutter``, its
``clutter`` controller, the runs with obstacles) one after the other in this process, each as a
campaign worker runs it (``servoqp.campaigns.runs.run_job``: the scenario built, simulated and
judged), and prints each run's wall time, simulated steps and time per step; then the medians,
and the whole plan's runs (every scene and controller asked, the obstacle-free ones included)
at the median time per simulated second, divided among ``--workers``: what the campaign would
take on this machine, to compare with its target. Time a revision against another by running
this script from each one's worktree, alternately (``bench_scenario.py`` does the same).

Run: ``.venv/bin/python benchmarks/bench_campaign.py [--campaign NAME|PATH] [--scenes N]
[--controller NAME] [--workers W]``.
"""

from __future__ import annotations

import argparse
import statistics

from servoqp.campaigns.campaign import plan
from servoqp.campaigns.runs import run_job
from servoqp.campaigns.spec import load_campaign
from servoqp.config.loader import scenario_from_mapping
from servoqp.exceptions import ServoqpError


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--campaign", default="clutter", help="a bundled name or a file")
    parser.add_argument("--scenes", type=int, default=4, help="the first N scenes, 1-100")
    parser.add_argument("--controller", default="clutter", help="one of the campaign's")
    parser.add_argument("--workers", type=int, default=2, help="for the estimate, 1-64")
    args = parser.parse_args()
    if not 1 <= args.scenes <= 100:
        parser.error(f"--scenes is 1 to 100, got {args.scenes}")
    if not 1 <= args.workers <= 64:
        parser.error(f"--workers is 1 to 64, got {args.workers}")

    try:
        spec, base = load_campaign(args.campaign)
    except ServoqpError as exc:  # a name or file that is not a campaign: said, not a traceback
        parser.error(str(exc))
    if args.controller not in spec.controllers:
        parser.error(
            f"--controller {args.controller!r} is not one of the campaign's: "
            f"{', '.join(spec.controllers)}"
        )
    timed = [
        job
        for job in plan(spec, base, scenes=args.scenes, controllers=[args.controller]).jobs
        if not job.obstacle_free
    ]
    print(f"{args.campaign}: {len(timed)} runs with obstacles, controller {args.controller}")
    print(f"{'scene':>6}{'wall s':>9}{'steps':>8}{'us/step':>10}  outcome")
    walls, per_step, per_second = [], [], []
    for job in timed:
        row = run_job(job)
        dt = scenario_from_mapping(job.mapping, job.mapping["name"]).simulation.dt
        steps = round(row["simulated_s"] / dt)
        walls.append(row["wall_time"])
        per_step.append(1e6 * row["wall_time"] / max(steps, 1))
        per_second.append(row["wall_time"] / max(row["simulated_s"], 1e-9))
        print(f"{job.scene:>6}{row['wall_time']:>9.2f}{steps:>8}{per_step[-1]:>10.0f}  "
              f"{'success' if row['success'] else row['reason']}")  # fmt: skip
    whole = plan(spec, base, controllers=[args.controller]).jobs
    budget = sum(job.success.budget(job.distance) for job in whole)  # simulated s, at most
    estimate = budget * statistics.median(per_second) / args.workers / 60.0
    print(f"median {statistics.median(walls):.2f} s a run, {statistics.median(per_step):.0f} us "
          f"a step")  # fmt: skip
    print(f"the whole plan ({len(whole)} runs, {budget / 3600:.1f} h simulated at most): about "
          f"{estimate:.0f} min on {args.workers} workers at that pace")  # fmt: skip


if __name__ == "__main__":
    main()
