"""Running a controller on a scenario for several episodes, in parallel worker processes.

Each episode is independent: its own seed, its own SUMO (libsumo, one per process) and a fresh
controller instance, so the results are identical whatever the number of workers.
"""

from __future__ import annotations

import csv
import json
import math
import multiprocessing
import os
import shutil
import tempfile
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from cvtsc_bench.controllers import controller_label, load_controller
from cvtsc_bench.env import CvtscParallelEnv
from cvtsc_bench.errors import CvtscError
from cvtsc_bench.loop import play_episode
from cvtsc_bench.metrics import PASSAGE_FIELDS, TRIP_FIELDS, passage_rows, summarize, trip_rows
from cvtsc_bench.network import read_text
from cvtsc_bench.scenario import Scenario
from cvtsc_bench.sumo_home import sumo_version


@dataclass(frozen=True)
class RunConfig:
    """What to run: one controller, one scenario setting, ``episodes`` seeds from ``seed``."""

    scenario: Scenario
    controller: str
    cav_rate: float | None = 0.5
    demand: str | None = None
    episodes: int = 5
    duration: float | None = None
    seed: int = 0
    workers: int = 1
    gui: bool = False
    controller_options: tuple[tuple[str, Any], ...] = ()
    """Keyword arguments for the controller's constructor (e.g. a rule's threshold)."""
    sumo_options: tuple[str, ...] = ()
    """SUMO options for every episode beside the scenario's (``run --sumo-option``)."""


@dataclass
class EpisodeResult:
    """One finished episode: its figures, per-vehicle rows and route file."""

    index: int
    seed: int
    summary: dict[str, Any]
    passages: list[dict[str, Any]]
    trips: list[dict[str, Any]]
    safety: dict[str, int]
    route_xml: str
    demand: str
    cav_draws: dict[str, float] = field(default_factory=dict)
    """Vehicle id -> its CAV draw (a CAV at rate p iff draw < p); empty for user route files."""
    collisions: list[dict[str, Any]] = field(default_factory=list)
    """Each collision SUMO reported: episode, time, junction, lane, type, collider, victim."""


@dataclass
class RunResult:
    """All episodes of a run plus the pooled figures."""

    config: RunConfig
    controller_name: str
    episodes: list[EpisodeResult] = field(default_factory=list)
    summary: dict[str, Any] = field(default_factory=dict)
    sumo_version: str = ""
    sumo_options: tuple[str, ...] = ()
    notes: list[str] = field(default_factory=list)
    """What the controller tells the user of this run (e.g. which agent acts)."""


def control_of(controller: Any, scenario: Scenario | None = None) -> str:
    """What a controller acts on in ``scenario``: its ``controls_on(scenario)`` where it has
    one, else its ``controls`` attribute (``cav`` when absent)."""
    choose = getattr(controller, "controls_on", None)
    if scenario is not None and callable(choose):
        return str(choose(scenario))
    return str(getattr(controller, "controls", "cav"))


def observation_of(controller: Any, scenario: Scenario) -> str:
    """The observation a controller reads in ``scenario``: its ``observation_on(scenario)``
    where it has one, else its ``observation`` attribute (``slots`` when absent)."""
    choose = getattr(controller, "observation_on", None)
    if callable(choose):
        return str(choose(scenario))
    return str(getattr(controller, "observation", "slots"))


def run_episode(config: RunConfig, index: int) -> EpisodeResult:
    """Run episode ``index`` (seed ``config.seed + index``) with a fresh controller."""
    seed = config.seed + index
    controller = load_controller(config.controller, **dict(config.controller_options))
    label = controller_label(config.controller, controller)
    env = CvtscParallelEnv(
        config.scenario,
        cav_rate=config.cav_rate,
        demand=config.demand,
        duration=config.duration,
        seed=seed,
        gui=config.gui,
        control=control_of(controller, config.scenario),
        observation=observation_of(controller, config.scenario),
        sumo_options=config.sumo_options,
    )
    reset = getattr(controller, "reset", None)

    def start() -> None:
        if callable(reset):
            _call_controller(label, index, env, reset, env)

    def decide(observations: dict[str, Any], infos: dict[str, dict]) -> dict[str, int]:
        actions = _call_controller(label, index, env, controller.act, observations, infos)
        _validate_actions(label, index, env, actions)
        return actions

    try:
        play_episode(env, seed, decide, on_reset=start)
        record = env.episode_record()
        route_xml = read_text(Path(env.route_file)) if env.route_file else ""
        drawn = env.demand_episode.vehicles if env.demand_episode is not None else ()
        cav_draws = {v.id: v.cav_draw for v in drawn}
    finally:
        env.close()
    passages = passage_rows(record, index)
    trips = trip_rows(record, index)
    return EpisodeResult(
        index=index,
        seed=seed,
        summary=summarize(passages, trips, [record.safety]),
        passages=passages,
        trips=trips,
        safety=record.safety,
        route_xml=route_xml,
        demand=record.demand,
        cav_draws=cav_draws,
        collisions=[{"episode": index, **asdict(c)} for c in record.collisions],
    )


def _call_controller(
    label: str, index: int, env: CvtscParallelEnv, fn: Callable[..., Any], *args: Any
) -> Any:
    try:
        return fn(*args)
    except CvtscError:
        raise
    except Exception as exc:
        raise CvtscError(
            f"controller {label} raised {type(exc).__name__} in episode {index} "
            f"at t={env.time:g}s: {exc}"
        ) from None


def _validate_actions(label: str, index: int, env: CvtscParallelEnv, actions: Any) -> None:
    """The env's own check, reported with the controller, episode and time."""
    try:
        env.check_actions(actions)
    except ValueError as exc:
        raise CvtscError(
            f"controller {label} returned an invalid action in episode {index} "
            f"at t={env.time:g}s: {exc}"
        ) from None


def run(config: RunConfig, progress: bool = True) -> RunResult:
    """Run every episode (in ``config.workers`` processes) and pool the figures."""
    if config.episodes < 1:
        raise CvtscError(f"episodes must be at least 1, got {config.episodes}")
    if config.workers < 1:
        raise CvtscError(f"workers must be at least 1, got {config.workers}")
    # fail fast, in this process and before any worker starts, on a bad controller or setting
    probe = load_controller(config.controller, **dict(config.controller_options))
    CvtscParallelEnv(
        config.scenario,
        cav_rate=config.cav_rate,
        demand=config.demand,
        duration=config.duration,
        control=control_of(probe, config.scenario),
        observation=observation_of(probe, config.scenario),
    ).close()
    result = RunResult(
        config=config,
        controller_name=controller_label(config.controller, probe),
        sumo_version=sumo_version(),
        notes=list(getattr(probe, "notes_on", lambda _s: [])(config.scenario)),
    )
    bar = _progress_bar(config, progress)
    episodes: dict[int, EpisodeResult] = {}
    workers = min(config.workers, config.episodes)
    failed = True
    try:
        if workers == 1:
            for i in range(config.episodes):
                episodes[i] = run_episode(config, i)
                _advance(bar, episodes[i])
        else:
            context = multiprocessing.get_context("spawn")
            with ProcessPoolExecutor(max_workers=workers, mp_context=context) as pool:
                futures = {pool.submit(run_episode, config, i): i for i in range(config.episodes)}
                try:
                    for future in as_completed(futures):
                        episode = future.result()
                        episodes[episode.index] = episode
                        _advance(bar, episode)
                except BaseException:
                    for f in futures:
                        f.cancel()
                    raise
        failed = False
    finally:
        if bar is not None:
            bar.leave = not failed  # an error leaves only its own line on the terminal
            bar.close()
    result.episodes = [episodes[i] for i in range(config.episodes)]
    result.summary = summarize(
        [row for e in result.episodes for row in e.passages],
        [row for e in result.episodes for row in e.trips],
        [e.safety for e in result.episodes],
    )
    env_options = (*config.scenario.sumo_options, *config.sumo_options)
    result.sumo_options = (*env_options, "--seed", f"{config.seed}+episode")
    return result


def _progress_bar(config: RunConfig, enabled: bool) -> Any:
    if not enabled:
        return None
    from tqdm import tqdm

    return tqdm(
        total=config.episodes,
        desc=f"{config.scenario.id} {config.controller}",
        unit="episode",
        dynamic_ncols=True,
    )


def _advance(bar: Any, episode: EpisodeResult) -> None:
    if bar is None:
        return
    s = episode.summary
    bar.set_postfix(
        throughput=f"{100 * s['throughput']:.1f}%", travel=f"{s['travel_time_mean']:.1f}s"
    )
    bar.update(1)


def strict_json(value: Any) -> Any:
    """``value`` with every NaN or infinity replaced by None: JSON has no NaN (``null`` means
    the figure is undefined, such as the travel time of a group with no vehicle)."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: strict_json(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [strict_json(v) for v in value]
    return value


def result_json(result: RunResult) -> dict[str, Any]:
    """The one JSON object ``cvtsc-bench run --json`` prints (strict JSON: no NaN)."""
    return strict_json(_result_fields(result))


def _result_fields(result: RunResult) -> dict[str, Any]:
    c = result.config
    s = result.summary
    return {
        "scenario": c.scenario.id,
        "controller": result.controller_name,
        "cav_rate": c.cav_rate,
        "demand": result.episodes[0].demand if result.episodes else c.demand,
        "episodes": len(result.episodes),
        "seed": c.seed,
        "duration": result_duration(result),
        "vehicles": s["vehicles"],
        "throughput": s["throughput"],
        "travel_time_mean": s["travel_time_mean"],
        "travel_time_std": s["travel_time_std"],
        "released_travel_time_mean": s["released_travel_time_mean"],
        "released_travel_time_std": s["released_travel_time_std"],
        "groups": s["groups"],
        **({"intersections": s["intersections"]} if "intersections" in s else {}),
        "trip_time_mean": s["trip_time_mean"],
        "trip_time_std": s["trip_time_std"],
        "collisions": s["collisions"],
        "teleports": s["teleports"],
        "emergency_brakes": s["emergency_brakes"],
        "collisions_by_junction": collisions_by_junction(result),
        "per_episode": per_episode(result),
        "sumo_version": result.sumo_version,
        "sumo_options": list(result.sumo_options),
        "notes": list(result.notes),
    }


EPISODE_FIELDS = ("vehicles", "throughput", "travel_time_mean", "collisions", "teleports")


def episode_row(episode: EpisodeResult) -> dict[str, Any]:
    """One episode's index, seed, demand and figures (a row of ``episodes.csv``)."""
    return {"episode": episode.index, "seed": episode.seed, "demand": episode.demand,
            **episode.summary}  # fmt: skip


def per_episode(result: RunResult) -> list[dict[str, Any]]:
    """Each episode's seed and headline figures, in episode order: a pooled mean can hide
    one jammed episode among free-flowing ones."""
    keys = ("episode", "seed", *EPISODE_FIELDS)
    return [{k: row.get(k) for k in keys} for row in map(episode_row, result.episodes)]


COLLISION_FIELDS = ("episode", "time", "junction", "lane", "kind", "collider", "victim")


def collisions_by_junction(result: RunResult) -> dict[str, list[dict[str, Any]]]:
    """Junction -> its collisions (episode, time, lane, type), junctions in id order."""
    found: dict[str, list[dict[str, Any]]] = {}
    for e in result.episodes:
        for c in e.collisions:
            found.setdefault(c["junction"] or "?", []).append(
                {k: c[k] for k in ("episode", "time", "lane", "kind")}
            )
    return dict(sorted(found.items()))


def result_duration(result: RunResult) -> float:
    c = result.config
    if c.duration is not None:
        return float(c.duration)
    spec = c.scenario.parse_demand(c.demand)
    return c.scenario.episode_duration(spec)


def write_outputs(result: RunResult, out: Path) -> None:
    """Write route files and CSVs into ``out`` atomically: all of them, or none."""
    out.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=".staging-", dir=out))
    try:
        routes = staging / "routes"
        routes.mkdir()
        for e in result.episodes:
            if e.route_xml:
                (routes / f"episode-{e.index:03d}-seed-{e.seed}.rou.xml").write_text(e.route_xml)
        episode_fields = [
            "episode",
            "seed",
            "demand",
            "vehicles",
            "throughput",
            "travel_time_mean",
            "travel_time_std",
            "released_travel_time_mean",
            "released_travel_time_std",
            "trip_time_mean",
            "collisions",
            "teleports",
            "emergency_brakes",
        ]
        _write_csv(
            staging / "episodes.csv",
            episode_fields,
            [episode_row(e) for e in result.episodes],
        )
        _write_csv(
            staging / "vehicles.csv",
            list(PASSAGE_FIELDS),
            [row for e in result.episodes for row in e.passages],
        )
        _write_csv(
            staging / "trips.csv",
            list(TRIP_FIELDS),
            [row for e in result.episodes for row in e.trips],
        )
        _write_csv(
            staging / "collisions.csv",
            list(COLLISION_FIELDS),
            [row for e in result.episodes for row in e.collisions],
        )
        config = asdict(result.config)
        config["scenario"] = result.config.scenario.id
        (staging / "summary.json").write_text(
            json.dumps({**result_json(result), "config": config}, indent=2, default=str) + "\n"
        )
        for item in staging.iterdir():
            target = out / item.name
            if target.is_dir():
                shutil.rmtree(target)
            os.replace(item, target)
    finally:
        shutil.rmtree(staging, ignore_errors=True)


def _write_csv(path: Path, fields: list[str], rows: list[dict[str, Any]]) -> None:
    with open(path, "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=fields, extrasaction="ignore")
        writer.writeheader()
        for row in rows:
            writer.writerow({k: _fmt(row.get(k, "")) for k in fields})


def _fmt(value: Any) -> Any:
    if isinstance(value, float):
        return f"{value:.6g}"
    return value
