"""Run a campaign: its jobs on a local process pool, a Dask cluster or a Ray cluster.

Each (scene, controller) run is a :class:`~servoqp.campaigns.runs.Job`, complete in itself;
the engine only distributes :func:`~servoqp.campaigns.runs.run_job` (no scheduler of ours).
Rows come back as runs finish and are committed one by one by this process, the store's only
writer, so a campaign killed at any moment resumes (``resume=True``) where it stopped, with
no row lost or written twice, and gives the same rows on any engine.
"""

from __future__ import annotations

import copy
import itertools
import math
import os
import traceback
from collections.abc import Callable, Iterable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor
from concurrent.futures import wait as futures_wait
from pathlib import Path
from typing import Any, NamedTuple

from servoqp.campaigns.runs import Job, run_job
from servoqp.campaigns.scenes import Scene, SceneSampler
from servoqp.campaigns.spec import CampaignSpec, merged
from servoqp.campaigns.store import CampaignStore, StoreInUseError
from servoqp.config.loader import scenario_from_mapping
from servoqp.exceptions import ConfigError, ServoqpError
from servoqp.progress import progress_bar
from servoqp.sim.scenario import build_scenario

ENGINES = ("local", "dask", "ray")


class Plan(NamedTuple):
    """What a campaign runs, drawn whole (:func:`plan`).

    Attributes:
        jobs: Every run, scene by scene, controller by controller.
        dropped: The indices of the scenes drawn and dropped as impassable (no way through).
    """

    jobs: list[Job]
    dropped: list[int]


class Schedule:
    """What a campaign runs, drawn as it is taken.

    The runs of a scene are made when an engine asks for them: no campaign holds more than a
    scene's runs (and its engine's window, :data:`WINDOW`) ahead of the runs going on.

    Attributes:
        total: How many runs it holds.
        dropped: The indices of the scenes dropped as impassable so far.
        digest: A hash of all its rows depend on (:meth:`SceneSampler.digest`).
    """

    def __init__(
        self,
        spec: CampaignSpec,
        base_dir: Path,
        scenes: int | None,
        controllers: Sequence[str] | None,
    ) -> None:
        self._sampler = SceneSampler(spec, base_dir)
        self._where = str(self._sampler.base_file.parent)
        self._spec = spec
        self._levels = list(spec.fault_levels.items())
        if scenes is not None and not 1 <= scenes <= spec.scenes:
            raise ConfigError(f"--scenes {scenes}: the campaign has 1 to {spec.scenes} scenes.")
        unknown = sorted(set(controllers or ()) - set(spec.controllers))
        if unknown:
            raise ConfigError(
                f"--controllers: {', '.join(unknown)} not in the campaign "
                f"(its controllers: {', '.join(spec.controllers)})."
            )
        self._chosen = {
            n: c for n, c in spec.controllers.items() if controllers is None or n in controllers
        }
        count = spec.scenes if scenes is None else scenes
        self.total = len(self._chosen) * (
            count * len(self._levels) + min(spec.free_scenes(), count)
        )
        self.digest = self._sampler.digest()  # what a resumed store must have been run on
        self.dropped: list[int] = []
        self._scenes = self._sampler.iter_scenes(count, self.dropped)
        self._first = self._jobs(0, next(self._scenes))  # every controller checked on it

    def __iter__(self) -> Iterator[Job]:
        yield from self._first
        for position, scene in enumerate(self._scenes, start=1):
            yield from self._jobs(position, scene)

    def _jobs(self, position: int, scene: Scene) -> list[Job]:
        """The runs of one scene (the first scene's controllers checked before any runs)."""
        spec, levels, found = self._spec, self._levels, []
        for name, section in self._chosen.items():
            variants = [(False, level) for level in levels]
            if position < spec.free_scenes():
                variants.append((True, levels[0]))
            for free, (level, overrides) in variants:
                mapping = merged(scene.mapping, overrides)
                mapping["controller"] = copy.deepcopy(section)
                mapping["name"] = (
                    f"{scene.mapping['name']}-{name}"
                    + (f"-{level}" if len(levels) > 1 else "")
                    + ("-free" if free else "")
                )
                if free:
                    mapping["scene"]["obstacles"] = []
                if position == 0 and not free:
                    _check(mapping, f"{name} ({level})" if len(levels) > 1 else name,
                           self._sampler.base_file)  # fmt: skip
                found.append(Job(
                    scene.index, name, free, level, mapping, self._where, scene.distance,
                    scene.obstacles, spec.success,
                ))  # fmt: skip
        return found


def schedule(
    spec: CampaignSpec,
    base_dir: Path,
    *,
    scenes: int | None = None,
    controllers: Sequence[str] | None = None,
) -> Schedule:
    """Every run of the campaign, drawn as it is taken (:class:`Schedule`).

    ``scenes`` and ``controllers`` keep only the runs of the first ``scenes`` scenes, of
    these controllers (default: all the file's): a part of the campaign, whose rows are
    those of the whole.

    Raises:
        ConfigError: if a controller section is not one the base scenario's robot takes
            (checked on the first scene, before anything runs); if the distribution leaves
            too few scenes a way through (when it happens).
    """
    return Schedule(spec, base_dir, scenes, controllers)


def plan(
    spec: CampaignSpec,
    base_dir: Path,
    *,
    scenes: int | None = None,
    controllers: Sequence[str] | None = None,
) -> Plan:
    """Every run of the campaign drawn at once, and the scenes dropped (:func:`schedule`)."""
    drawn = schedule(spec, base_dir, scenes=scenes, controllers=controllers)
    return Plan(list(drawn), drawn.dropped)


def _check(mapping: dict[str, Any], name: str, base_file: Path) -> None:
    """Build a controller's first scene: its mistakes said once, by their key path."""
    where = f"controllers.{name}"
    try:
        build_scenario(scenario_from_mapping(mapping, where), base_file.parent)
    except ServoqpError as exc:
        text = str(exc).removeprefix(f"{where}: ").removeprefix("scenario: ")
        raise ConfigError(f"{where}: {text}") from None


def _safe(job: Job) -> dict[str, Any]:
    """:func:`run_job`, with an unexpected error made the row's reason (the campaign goes on)."""
    try:
        return run_job(job)
    except Exception as exc:  # a row says what went wrong, and the campaign goes on
        last = traceback.extract_tb(exc.__traceback__)[-1]
        where = f"{Path(last.filename).name}:{last.lineno}"
        reason = f"error: {type(exc).__name__}: {exc} ({where})"
        return job.head() | {"success": 0, "reason": reason, "status": "error", "path": []}


WINDOW = 4
"""Runs handed to an engine per worker ahead of their results: the rest are drawn as these end."""


def _windowed(
    todo: Iterable[Job],
    workers: int,
    submit: Callable[[Job], Any],
    wait: Callable[[set[Any]], tuple[set[Any], set[Any]]],
    result: Callable[[Any], dict[str, Any]],
) -> Iterator[dict[str, Any]]:
    """Every job's row, at most ``WINDOW * workers`` submitted and not yet returned at a time."""
    jobs = iter(todo)
    pending = {submit(job) for job in itertools.islice(jobs, WINDOW * max(1, workers))}
    while pending:
        done, pending = wait(pending)
        for future in done:
            yield result(future)
            job = next(jobs, None)
            if job is not None:
                pending.add(submit(job))


def _local(todo: Iterable[Job], workers: int, _: str | None) -> Iterator[dict[str, Any]]:
    if workers <= 1:
        for job in todo:
            yield _safe(job)
        return
    with ProcessPoolExecutor(max_workers=workers) as pool:
        yield from _windowed(
            todo, workers, lambda job: pool.submit(_safe, job),
            lambda pending: futures_wait(pending, return_when=FIRST_COMPLETED),
            lambda future: future.result(),
        )  # fmt: skip


def _dask(todo: Iterable[Job], workers: int, address: str | None) -> Iterator[dict[str, Any]]:
    try:
        from distributed import Client, LocalCluster
        from distributed import wait as dask_wait
    except ImportError:
        raise ConfigError(
            "--engine dask needs Dask distributed (servoqp's cluster extra): pip install "
            "'dask[distributed]'."
        ) from None
    cluster = None
    if address is None:  # a local cluster of `workers` processes
        cluster = LocalCluster(  # type: ignore[no-untyped-call]
            n_workers=max(1, workers), threads_per_worker=1, processes=True,
            dashboard_address=None,
        )  # fmt: skip
    client = Client(address if address is not None else cluster)  # type: ignore[no-untyped-call]

    def first_done(pending: set[Any]) -> tuple[set[Any], set[Any]]:
        done, rest = dask_wait(pending, return_when="FIRST_COMPLETED")  # type: ignore[no-untyped-call]
        return set(done), set(rest)

    try:
        yield from _windowed(
            todo, workers, lambda job: client.submit(_safe, job, pure=False), first_done,
            lambda future: future.result(),
        )  # fmt: skip
    finally:
        client.close()  # type: ignore[no-untyped-call]
        if cluster is not None:
            cluster.close()


def _ray(todo: Iterable[Job], workers: int, address: str | None) -> Iterator[dict[str, Any]]:
    try:
        import ray
    except ImportError:
        raise ConfigError(
            "--engine ray needs Ray (servoqp's cluster extra): pip install ray."
        ) from None
    started = not ray.is_initialized()
    if started:
        options: dict[str, Any] = {"log_to_driver": False, "include_dashboard": False}
        if address is None:
            options["num_cpus"] = max(1, workers)
        ray.init(address=address, **options)
    try:
        remote = ray.remote(_safe)

        def ray_wait(pending: set[Any]) -> tuple[set[Any], set[Any]]:
            done, rest = ray.wait(list(pending), num_returns=1)
            return set(done), set(rest)

        yield from _windowed(todo, workers, remote.remote, ray_wait, ray.get)
    finally:
        if started:
            ray.shutdown()


ENGINE: dict[str, Callable[[Iterable[Job], int, str | None], Iterator[dict[str, Any]]]] = {
    "local": _local, "dask": _dask, "ray": _ray,
}  # fmt: skip


class Progress:
    """Success so far, by controller (with obstacles only)."""

    def __init__(self) -> None:
        self.runs: dict[str, int] = {}
        self.succeeded: dict[str, int] = {}

    def add(self, row: dict[str, Any]) -> None:
        """Count a finished run."""
        if row["obstacle_free"]:
            return
        name = row["controller"]
        self.runs[name] = self.runs.get(name, 0) + 1
        self.succeeded[name] = self.succeeded.get(name, 0) + int(row["success"])

    def rates(self) -> str:
        """The success rate so far of each controller, for the progress bar."""
        return " ".join(
            f"{name} {100.0 * self.succeeded[name] / n:.0f}%" for name, n in self.runs.items()
        )


def run_campaign(
    spec: CampaignSpec,
    base_dir: Path,
    out: Path,
    *,
    resume: bool = False,
    workers: int = 1,
    engine: str = "local",
    address: str | None = None,
    quiet: bool = False,
    scenes: int | None = None,
    controllers: Sequence[str] | None = None,
) -> CampaignStore:
    """Run what the campaign has not run yet into ``out/campaign.sqlite``.

    ``scenes`` and ``controllers`` run a part of it (:func:`plan`); the rest may follow
    later into the same store, with ``resume``.

    Raises:
        ConfigError: ``out`` holds a campaign and ``resume`` is not set, or another campaign;
            an unknown engine; a controller the robot does not take.
    """
    if engine not in ENGINES:
        raise ConfigError(f"--engine {engine!r}: one of {', '.join(ENGINES)}.")
    cores = default_workers()
    most = cores if address is None else MAX_REMOTE_WORKERS
    if not 1 <= workers <= most:
        pool = "a local process pool" if engine == "local" else f"a local {engine} cluster"
        where = (
            f"the machine's {cores} cores ({pool}: more processes than cores only slow each "
            "run down)"
            if address is None
            else f"{MAX_REMOTE_WORKERS} for a cluster's address"
        )
        raise ConfigError(f"--workers {workers}: 1 to {most}, {where}.")
    if out.exists() and not out.is_dir():
        raise ConfigError(f"--out {out}: a file, not a directory.")
    db = out / "campaign.sqlite"
    if db.exists() and not resume:
        raise ConfigError(
            f"{out} holds a campaign already: --resume to go on with it, or another --out."
        )
    runs = schedule(spec, base_dir, scenes=scenes, controllers=controllers)
    if address is not None:  # before anything is written: a wrong address leaves no store
        reachable(address, engine)
    out.mkdir(parents=True, exist_ok=True)
    try:
        store = CampaignStore(db, runs.digest)
    except StoreInUseError as exc:
        raise ConfigError(f"--out: {exc}.") from None
    except ValueError as exc:
        raise ConfigError(f"--resume: {exc}; move it away or give another --out.") from None
    done = store.keys()
    todo = (job for job in runs if job.key not in done)  # drawn as the engine takes them
    progress = Progress()
    chosen = set(controllers or spec.controllers)
    total = max(0, runs.total - sum(1 for key in done if key[1] in chosen))
    # a bar on a terminal; plain lines with the rates under a pipe or in CI (docs/campaigns.md)
    bar = progress_bar(total, spec.name, "run", enabled=not quiet)
    for row in ENGINE[engine](todo, workers, address):
        store.add(row)
        progress.add(row)
        bar.set_postfix_str(progress.rates(), refresh=False)
        bar.update(1)
    bar.close()
    return store


MAX_REMOTE_WORKERS = 4096
"""The most workers a campaign keeps busy on a cluster's address (the runs in flight are
:data:`WINDOW` times as many)."""

CONNECT_TIMEOUT_S = 10.0
"""How long a cluster's address is tried before the campaign is refused, s."""


def reachable(address: str, engine: str) -> None:
    """Refuse a cluster address that does not answer within :data:`CONNECT_TIMEOUT_S`.

    ``HOST:PORT`` (Ray), or with a scheme (Dask's ``tcp://HOST:PORT``): a TCP connection is
    opened and closed, which neither engine bounds in time on its own (Ray tried past 150 s).

    Raises:
        ConfigError: naming the address, what was wrong, and the time tried.
    """
    import socket

    if engine == "local":
        raise ConfigError("--address: for --engine dask or ray (the local pool has none).")
    where = address.split("://", 1)[-1]
    host, _, port = where.rpartition(":")
    if not host or not port.isdigit() or not 0 < int(port) < 65536:
        raise ConfigError(
            f"--address {address}: HOST:PORT (ray) or tcp://HOST:PORT (dask), a port 1-65535."
        )
    try:
        with socket.create_connection((host.strip("[]"), int(port)), timeout=CONNECT_TIMEOUT_S):
            pass
    except OSError as exc:
        reason = "no answer" if isinstance(exc, TimeoutError) else exc.strerror or str(exc)
        raise ConfigError(
            f"--address {address}: cannot reach the {engine} cluster ({reason}; tried for up "
            f"to {CONNECT_TIMEOUT_S:g} s); nothing was written."
        ) from None


def default_workers() -> int:
    """The local pool's default size: the machine's cores."""
    return max(1, os.cpu_count() or 1)


def wilson(successes: int, n: int, z: float = 1.959963984540054) -> tuple[float, float]:
    """The 95 % Wilson score interval of a success rate (``(nan, nan)`` for no runs)."""
    if n == 0:
        return math.nan, math.nan
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return max(0.0, centre - half), min(1.0, centre + half)


def unique(values: Iterable[str]) -> list[str]:
    """The values in first-seen order, once each."""
    return list(dict.fromkeys(values))
