"""Junction deadlocks: when vehicles stop inside a junction and never leave it.

The env runs SUMO without teleports (``--time-to-teleport -1``), so a deadlock on a
junction's internal lanes (vehicles waiting inside it for foes, or for an exit, that wait for
them in turn) lasts to the episode's end and every queue behind it freezes. This plays one
net's episodes under each controller as ``cvtsc-bench run`` does and, every 10 s, looks at
the vehicles standing on internal lanes: a junction *locks* once one of them has been found
standing there at every look for ``--stuck`` s (drivers yielding inside a junction wait
seconds, not minutes).
Per row: the mean of its episodes' mean travel times and shares released, the collisions,
the episodes with a lock. Per episode: mean travel time, share released, and each locked
junction with the time it locked, the vehicles standing inside it at the end and, where it
is a light, the states it showed from ``BEFORE_LOCK`` s before its first vehicle stopped
to ``AFTER_LOCK`` s after (read every second: which change let it lock).

    python experiments/junction_lock.py --net sumo:tools/game/fkk_in/ingolstadt.net.xml.gz \\
        --controllers tl-universal,actuated --seed 710008 --episodes 16 --workers 2 \\
        --out experiments/ingolstadt/junction-locks-seeds-710008-16-episodes.json

``--controllers`` is comma-separated; each is a name with options after it
(``"fixed-time own_program=0 main=10 other=10"``), as ``--controller-option`` gives them.
``--net`` takes a path, or ``sumo:RELATIVE`` for a net under the installed SUMO's folder
(``sumo:tools/game/fkk_in/ingolstadt.net.xml.gz``), which is how the JSON records it.
``--all-red S`` (an experiment) runs the env's lights with S s of all-red after each amber
instead of ``actuators.ALL_RED``, ``--clearance-max S`` with an all-red extended by at most
S s instead of ``actuators.CLEARANCE_EXTENSION_MAX`` (the junction clearance);
``--merge-guard`` turns on the env's merge guard (``Scenario.merge_guard``);
``--ignore-junction-blocker S`` runs SUMO with that option at S s instead of users' nets'
``scenario.JUNCTION_BLOCKER_PATIENCE`` (its vehicles stop yielding to one that has stood S s
inside a junction; -1: never, as users' nets v2 ran).
``--split-on J`` also gives each row's mean over the seeds where the first row's episode
ends with vehicles standing inside junction J and over the others (the split is chosen by
one row's outcome, so it flatters that row on the others); ``--table FILE`` prints a saved
run so (no simulation).
``--until T`` ends each episode at T s, its demand still that of the whole ``--duration``
(the same vehicles as the whole episode's, up to T): locks only, no travel times.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any, NamedTuple

from cvtsc_bench import actuators
from cvtsc_bench import env as env_module
from cvtsc_bench.cli import parse_controller_option
from cvtsc_bench.controllers import load_controller
from cvtsc_bench.env import CvtscParallelEnv
from cvtsc_bench.errors import CvtscError
from cvtsc_bench.loop import play_episode
from cvtsc_bench.metrics import passage_rows, summarize, trip_rows
from cvtsc_bench.network import internal_junction
from cvtsc_bench.runner import control_of, observation_of
from cvtsc_bench.scenario import custom_scenario, with_overrides
from cvtsc_bench.sumo_home import resolve_net_path
from cvtsc_bench.workers import process_pool

LOOK_EVERY = 10.0
"""s between looks at the junctions' internal lanes."""
STANDING = 0.1
"""m/s: a vehicle slower than this stands."""
BEFORE_LOCK = 60.0
"""s of a light's states kept before its lock began ..."""
AFTER_LOCK = 30.0
"""... and after."""


class InsideWatch:
    """Vehicles standing on internal lanes, and the junctions they lock."""

    def __init__(self, stuck: float) -> None:
        self.stuck = stuck
        self.standing_since: dict[str, tuple[str, float]] = {}
        """vehicle -> (the junction it stands in, since when)"""
        self.locked_at: dict[str, float] = {}
        """junction -> when one of its vehicles had first stood ``stuck`` s"""
        self.inside_at_end: dict[str, int] = {}
        """junction -> the vehicles standing inside it at the last look (the episode's end)"""
        self.shown: dict[str, list[tuple[float, str]]] = {}
        """light -> (since when, state) of each state it showed"""
        self.since: dict[str, float] = {}
        """junction -> since when the vehicle that locked it stood"""

    def note_lights(self, api: Any, now: float) -> None:
        """Every light's state now (called every second), kept where it changed."""
        for tls in api.trafficlight.getIDList():
            state = api.trafficlight.getRedYellowGreenState(tls)
            shown = self.shown.setdefault(tls, [])
            if not shown or shown[-1][1] != state:
                shown.append((now, state))

    def states_around(self, junction: str) -> list[tuple[float, str]]:
        """What light ``junction`` showed from ``BEFORE_LOCK`` s before its lock began to
        ``AFTER_LOCK`` s after (empty where it is no light)."""
        start = self.since[junction]
        shown = self.shown.get(junction, [])
        kept = [(t, state) for t, state in shown if start - BEFORE_LOCK <= t <= start + AFTER_LOCK]
        earlier = [(t, state) for t, state in shown if t < start - BEFORE_LOCK]
        return earlier[-1:] + kept  # the state in force when the window opened, too

    def look(self, api: Any, now: float) -> None:
        standing: dict[str, tuple[str, float]] = {}
        for vid in api.vehicle.getIDList():
            lane = api.vehicle.getLaneID(vid)
            if not lane.startswith(":") or api.vehicle.getSpeed(vid) >= STANDING:
                continue
            junction = internal_junction(lane)
            before = self.standing_since.get(vid)
            since = before[1] if before is not None and before[0] == junction else now
            standing[vid] = (junction, since)
            if now - since >= self.stuck and junction not in self.locked_at:
                self.locked_at[junction], self.since[junction] = since + self.stuck, since
        self.standing_since = standing
        counts: dict[str, int] = {}
        for junction, _since in standing.values():
            counts[junction] = counts.get(junction, 0) + 1
        self.inside_at_end = counts


def parse_row(text: str) -> tuple[str, dict[str, Any]]:
    """``NAME opt=value ...`` -> (NAME, {opt: value}), each option read as
    ``--controller-option`` reads it."""
    name, *pairs = text.split()
    try:
        return name, dict(parse_controller_option(pair) for pair in pairs)
    except argparse.ArgumentTypeError as exc:
        raise CvtscError(f"{name}: {exc}") from None


def with_sumo_option(options: tuple[str, ...], name: str, value: str) -> tuple[str, ...]:
    """``options`` (SUMO's, as name-value pairs) with ``name`` set to ``value``."""
    pairs = [(k, v) for k, v in zip(options[::2], options[1::2], strict=True) if k != name]
    return (*(part for pair in pairs for part in pair), name, value)


def set_light_timing(all_red: int | None, clearance_max: int | None) -> None:
    """The env's all-red and its longest extension in this process (None: as shipped)."""
    if all_red is not None:
        actuators.ALL_RED = env_module.ALL_RED = all_red
    if clearance_max is not None:
        actuators.CLEARANCE_EXTENSION_MAX = clearance_max


class Task(NamedTuple):
    """One episode to play."""

    net: str
    controller: str
    seed: int
    duration: float
    demand: str
    stuck: float
    until: float
    all_red: int | None
    clearance_max: int | None
    merge_guard: bool
    ignore_junction_blocker: float | None
    """SUMO's ``--ignore-junction-blocker`` (None: as users' nets run)"""


def play(task: Task) -> dict[str, Any]:
    """One episode of ``controller`` on the net (to ``until`` s): its figures (a whole
    episode only) and the junctions it locked."""
    seed, duration, until = task.seed, task.duration, task.until
    set_light_timing(task.all_red, task.clearance_max)
    scenario = with_overrides(custom_scenario(resolve_net_path(task.net)),
                              merge_guard=task.merge_guard)  # fmt: skip
    if task.ignore_junction_blocker is not None:
        scenario = with_overrides(scenario, sumo_options=with_sumo_option(
            scenario.sumo_options, "--ignore-junction-blocker",
            f"{task.ignore_junction_blocker:g}"))  # fmt: skip
    spec, options = parse_row(task.controller)
    controller = load_controller(spec, **options)
    env = CvtscParallelEnv(scenario, cav_rate=0.5, demand=task.demand, seed=seed, duration=duration,
                           control=control_of(controller, scenario),
                           observation=observation_of(controller, scenario))  # fmt: skip
    watch = InsideWatch(task.stuck)

    def look(_rewards: dict[str, float]) -> None:
        if env.agents:  # SUMO still runs
            watch.note_lights(env.sumo, env.time)
            if env.time % LOOK_EVERY < 1e-9:
                watch.look(env.sumo, env.time)

    summary: dict[str, Any] = dict.fromkeys(("travel_time_mean", "throughput", "collisions"))
    try:
        play_episode(env, seed, controller.act, on_reset=lambda: controller.reset(env),
                     on_step=look, until=until)  # fmt: skip
        if until >= duration:
            record = env.episode_record()
            summary = summarize(passage_rows(record, 0), trip_rows(record, 0), [record.safety])
    finally:
        env.close()
    locks = {j: {"locked_at": t, "standing_inside_at_end": watch.inside_at_end.get(j, 0),
                 "stood_from": watch.since[j], "light_around": watch.states_around(j)}
             for j, t in sorted(watch.locked_at.items(), key=lambda kv: kv[1])}  # fmt: skip
    return {"seed": seed, "travel_time_mean": summary["travel_time_mean"],
            "throughput": summary["throughput"], "collisions": summary["collisions"],
            "locks": locks}  # fmt: skip


def stands_inside(episode: dict[str, Any], junction: str) -> bool:
    """Whether vehicles still stand inside ``junction``, locked, at the episode's end."""
    lock = episode["locks"].get(junction)
    return lock is not None and lock["standing_inside_at_end"] > 0


def mean_over(row: dict[str, Any], picked: list[int]) -> float:
    """The mean of a row's episodes' travel times over the episodes ``picked``."""
    return sum(row["episodes"][k]["travel_time_mean"] for k in picked) / len(picked)


def report(rows: dict[str, dict[str, Any]], split_on: str | None = None) -> None:
    """Each row's mean, locked episodes and every episode's locks; with ``split_on``, each
    row's mean over the seeds where the first row's episode ends with vehicles standing
    inside that junction, and over the others."""
    for name, row in rows.items():
        mine, mean = row["episodes"], row["travel_time_mean"]
        figures = ""
        if mean is not None:
            released = sum(e["throughput"] for e in mine) / len(mine)
            collisions = sum(e["collisions"] for e in mine)
            figures = f"{mean:7.1f} s  {100 * released:5.1f} % released  {collisions} collisions  "
        print(f"{name:16s} {figures}locked {row['locked']}/{len(mine)}")
        for e in mine:
            where = ", ".join(f"{j} at {v['locked_at']:g} s ({v['standing_inside_at_end']} inside "
                              "at the end)" for j, v in e["locks"].items())  # fmt: skip
            figures = "" if mean is None else (
                f"{e['travel_time_mean']:7.1f} s  {100 * e['throughput']:5.1f} %  "
            )  # fmt: skip
            print(f"  seed {e['seed']}  {figures}{where or 'no lock'}")
    if split_on is None or not rows:
        return
    first, *_ = rows
    stuck = [stands_inside(e, split_on) for e in rows[first]["episodes"]]
    for label, wanted in (("stand", True), ("do not stand", False)):
        picked = [k for k, s in enumerate(stuck) if s == wanted]
        if not picked:
            continue

        means = ", ".join(
            f"{name} {mean_over(r, picked):.1f} s"
            for name, r in rows.items()
            if r["travel_time_mean"] is not None
        )
        print(f"the {len(picked)} seeds where {first}'s vehicles {label} inside {split_on} at "
              f"the end: {means}")  # fmt: skip


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--net", help="a net file, or sumo:RELATIVE")
    parser.add_argument("--table", type=Path, help="print a saved run (no simulation)")
    parser.add_argument(
        "--split-on", metavar="JUNCTION", help="split the seeds on a deadlock there"
    )
    parser.add_argument("--controllers", default="tl-universal,actuated")
    parser.add_argument("--seed", type=int, default=710_008)
    parser.add_argument("--episodes", type=int, default=16)
    parser.add_argument("--duration", type=float, default=3600.0)
    parser.add_argument("--demand", default="1000-2000")
    parser.add_argument(
        "--stuck",
        type=float,
        default=120.0,
        help="s a vehicle stands inside a junction before it counts as locked",
    )
    parser.add_argument("--until", type=float, help="end each episode at this time (s)")
    parser.add_argument("--all-red", type=int, help="s of all-red after each amber")
    parser.add_argument("--clearance-max", type=int, help="s an all-red is extended at most")
    parser.add_argument("--merge-guard", action="store_true", help="the env's merge guard on")
    parser.add_argument(
        "--ignore-junction-blocker",
        type=float,
        metavar="S",
        help="SUMO's option: stop yielding to one standing S s in a junction (-1: never)",
    )
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", type=Path)
    args = parser.parse_args(argv)
    if args.table is not None:
        try:
            saved = json.loads(args.table.read_text())["rows"]
        except (OSError, ValueError, KeyError) as exc:
            print(f"junction_lock: cannot read {args.table}: {exc}", file=sys.stderr)
            return 2
        report(saved, args.split_on)
        return 0
    if args.net is None:
        print("junction_lock: give --net (or --table FILE)", file=sys.stderr)
        return 2
    if not resolve_net_path(args.net).is_file():
        print(f"junction_lock: no net file {resolve_net_path(args.net)}", file=sys.stderr)
        return 2
    if args.stuck < LOOK_EVERY:
        print(f"junction_lock: --stuck is at least {LOOK_EVERY:g} s", file=sys.stderr)
        return 2
    until = args.duration if args.until is None else args.until
    if not 0 < until <= args.duration:
        print("junction_lock: --until lies within the episode's --duration", file=sys.stderr)
        return 2
    if (args.all_red is not None and args.all_red < 1) or (
        args.clearance_max is not None and args.clearance_max < 0
    ):
        print("junction_lock: --all-red is at least 1 s, --clearance-max at least 0",
              file=sys.stderr)  # fmt: skip
        return 2
    if args.ignore_junction_blocker is not None and args.ignore_junction_blocker < -1:
        print("junction_lock: --ignore-junction-blocker is at least 0 s (or -1: never)",
              file=sys.stderr)  # fmt: skip
        return 2
    names = args.controllers.split(",")
    try:
        for name in names:
            spec, options = parse_row(name)
            load_controller(spec, **options)
    except CvtscError as exc:
        print(f"junction_lock: {exc}", file=sys.stderr)
        return 2
    tasks = [
        Task(args.net, name, args.seed + k, args.duration, args.demand, args.stuck, until,
             args.all_red, args.clearance_max, args.merge_guard, args.ignore_junction_blocker)
        for name in names for k in range(args.episodes)
    ]  # fmt: skip
    if args.workers > 1:
        with process_pool(args.workers) as pool:
            episodes = list(pool.map(play, tasks))
    else:
        episodes = [play(task) for task in tasks]
    rows = {}
    whole = until >= args.duration
    for i, name in enumerate(names):
        mine = episodes[i * args.episodes : (i + 1) * args.episodes]
        locked = [e for e in mine if e["locks"]]
        mean = sum(e["travel_time_mean"] for e in mine) / len(mine) if whole else None
        rows[name] = {"travel_time_mean": mean, "locked": len(locked), "episodes": mine}
    report(rows, args.split_on)
    if args.out:
        settings = {k: (str(v) if isinstance(v, Path) else v) for k, v in vars(args).items()}
        args.out.write_text(json.dumps({"settings": settings, "rows": rows}, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
