"""Ring gridlock on a lit grid: which light controllers lock up SUMO's ``game/grid6``.

grid6 (six lights, 66 m links, no left turns: a route that needs one goes round a block by
three rights) jams under every controller of the env's phases and under its own static
program, while SUMO's actuated program does not. This plays each controller on the same
one-hour episodes (the lights studies' settings: 1000-2000 v/h, 50 % CAVs, seeds from
710000) and counts the episodes that locked up: at the episode's end the four links round
one block are all full (a standing vehicle per the scenario's vehicle spacing), each head
waiting to turn into the next, which no controller can clear.

    python experiments/ring_gridlock.py --episodes 8 --workers 2 \
        --out experiments/ring-gridlock-grid6.json

Rows: ``actuated``; ``gap-out`` with its defaults and with shorter greens; the env cycling
the lights' own green states every 10 s and every 20 s (``fixed-time`` with
``own_program=0``), and the 10 s cycle with each light shifted by an offset of its own
(``ShiftedCycle``); the net's own 42 s program (``fixed-time``); max-pressure; ``tl``,
which acts with the shipped ``tl-universal`` there; and gap-out with its spillback guard.

``--nets`` plays other nets the same way (scenario ids, e.g. the training grids
``random-grid:0,random-grid:3``, with the lights of a user's net: the program's greens as
phases, the junction clearance, 5 s minimum greens), and ``--demand`` another level: on
training nets a rule can be tuned without touching grid6.

    python experiments/ring_gridlock.py --nets random-grid:0,random-grid:3 \
        --demand 2000-3000 --episodes 4 --rows gap-out,"gap-out spillback=0.3"
"""

from __future__ import annotations

import argparse
import json
import random
import sys
from pathlib import Path
from typing import Any

from compare_surveys import geometric_mean

from cvtsc_bench.baselines.signals import FixedTime
from cvtsc_bench.controllers import load_controller
from cvtsc_bench.env import CvtscParallelEnv
from cvtsc_bench.errors import CvtscError
from cvtsc_bench.loop import play_episode
from cvtsc_bench.metrics import passage_rows, summarize, trip_rows
from cvtsc_bench.runner import control_of, observation_of
from cvtsc_bench.scenario import (
    USERS_NET_MIN_GREEN,
    Scenario,
    custom_scenario,
    get_scenario,
    with_overrides,
)
from cvtsc_bench.sumo_home import ensure_sumo_home
from cvtsc_bench.workers import process_pool

ROWS: dict[str, tuple[str, dict[str, Any]]] = {
    "actuated": ("actuated", {}),
    "gap-out": ("gap-out", {}),
    "gap-out max_green=20": ("gap-out", {"max_green": 20.0}),
    "gap-out max_green=10": ("gap-out", {"max_green": 10.0}),
    "gap-out spillback=0.3": ("gap-out", {"spillback": 0.3}),
    "env cycle 10 s": ("fixed-time", {"own_program": 0, "main": 10.0, "other": 10.0}),
    "env cycle 15 s": ("fixed-time", {"own_program": 0, "main": 15.0, "other": 15.0}),
    "env cycle 20 s": ("fixed-time", {"own_program": 0, "main": 20.0, "other": 20.0}),
    "env cycle 10 s shifted (offsets 1)": (
        f"{__file__}:ShiftedCycle",
        {"main": 10.0, "other": 10.0, "offset_seed": 1},
    ),
    "env cycle 10 s shifted (offsets 2)": (
        f"{__file__}:ShiftedCycle",
        {"main": 10.0, "other": 10.0, "offset_seed": 2},
    ),
    "own program (42 s)": ("fixed-time", {}),
    "max-pressure": ("max-pressure", {}),
    "tl-universal": ("tl", {}),
}
GRID = Path("tools/game/grid6/grid6.net.xml")
GRID6 = "grid6"
"""``--nets`` name of SUMO's ``game/grid6`` (found in the installed package)."""


class ShiftedCycle(FixedTime):
    """The env's fixed cycle on a lit net's own greens (``fixed-time``, ``own_program=0``),
    each light's cycle shifted by its own offset, drawn from ``offset_seed``: the same
    timing as the 10 s row, but the lights no longer switch together."""

    name = "shifted-cycle"

    def __init__(self, main: float = 10.0, other: float = 10.0, offset_seed: int = 1) -> None:
        super().__init__(main, other, own_program=False)
        self.offset_seed = int(offset_seed)

    def reset(self, env: Any) -> None:
        super().reset(env)
        rng = random.Random(self.offset_seed)
        self.offsets = {agent: rng.uniform(0.0, 100.0) for agent in env.possible_agents}

    def clock(self, agent: str) -> float:
        return self.env.time + self.offsets[agent]


def locked_rings(api: Any, spacing: float) -> list[tuple[str, ...]]:
    """Blocks whose four links are full (``spacing`` m per standing vehicle, no room left
    for one more) and whose heads each wait to enter the next link."""
    full = set()
    for edge in api.edge.getIDList():
        if edge.startswith(":"):
            continue
        lane = f"{edge}_0"
        room = api.lane.getLength(lane) - spacing  # no room left for one more
        if api.lane.getLastStepHaltingNumber(lane) * spacing >= room:
            full.add(edge)
    wants: dict[str, str] = {}
    for edge in full:
        vehicles = api.edge.getLastStepVehicleIDs(edge)
        head = max(vehicles, key=api.vehicle.getLanePosition)
        route, at = api.vehicle.getRoute(head), api.vehicle.getRouteIndex(head)
        if at + 1 < len(route) and route[at + 1] in full:
            wants[edge] = route[at + 1]
    rings = set()
    for start in wants:
        ring, edge = [start], wants[start]
        while edge in wants and edge not in ring:
            ring.append(edge)
            edge = wants[edge]
        if edge == start:
            rings.add(tuple(sorted(ring)))
    return sorted(rings)


def study_net(name: str) -> Scenario:
    """grid6 as a user's net, or a scenario id with a user's net's lights."""
    if name == GRID6:
        return custom_scenario(Path(ensure_sumo_home() or ".") / GRID)
    return with_overrides(get_scenario(name), light_clearance=True, light_phases="program",
                          min_green=USERS_NET_MIN_GREEN)  # fmt: skip


def play(task: tuple[Scenario, str, dict[str, Any], int, float, str]) -> dict[str, Any]:
    """One episode: mean travel time, share released, and the rings locked at its end."""
    scenario, name, options, seed, duration, demand = task
    controller = load_controller(name, **options)
    env = CvtscParallelEnv(scenario, cav_rate=0.5, demand=demand, seed=seed,
                           duration=duration, control=control_of(controller, scenario),
                           observation=observation_of(controller, scenario))  # fmt: skip
    rings: list[tuple[str, ...]] = []
    checked = False

    def look(_rewards: dict[str, float]) -> None:
        nonlocal rings, checked
        if not checked and env.time >= duration - 10:  # before the env closes SUMO
            rings, checked = locked_rings(env.sumo, scenario.vehicle_spacing), True

    try:
        play_episode(env, seed, controller.act, on_reset=lambda: controller.reset(env),
                     on_step=look)  # fmt: skip
        record = env.episode_record()
    finally:
        env.close()
    summary = summarize(passage_rows(record, 0), trip_rows(record, 0), [record.safety])
    return {"seed": seed, "travel_time_mean": summary["travel_time_mean"],
            "throughput": summary["throughput"],
            "locked_rings": [list(r) for r in rings]}  # fmt: skip


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=8)
    parser.add_argument("--seed", type=int, default=710_000)
    parser.add_argument("--duration", type=float, default=3600.0)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--rows", default=",".join(ROWS), help="comma-separated row names")
    nets_help = f"comma-separated: {GRID6} or scenario ids (random-grid:3)"
    parser.add_argument("--nets", default=GRID6, help=nets_help)
    parser.add_argument("--demand", default="1000-2000")
    parser.add_argument("--out", type=Path)
    args = parser.parse_args(argv)
    names = args.rows.split(",")
    unknown = [n for n in names if n not in ROWS]
    if unknown:
        print(f"ring_gridlock: unknown row {unknown[0]!r}; valid: {', '.join(ROWS)}",
              file=sys.stderr)  # fmt: skip
        return 2
    try:
        nets = [study_net(n) for n in args.nets.split(",")]
    except CvtscError as exc:
        print(f"ring_gridlock: {exc}", file=sys.stderr)
        return 2
    tasks = [(net, *ROWS[n], args.seed + k, args.duration, args.demand)
             for net in nets for n in names for k in range(args.episodes)]  # fmt: skip
    if args.workers > 1:
        with process_pool(args.workers) as pool:
            episodes = list(pool.map(play, tasks))
    else:
        episodes = [play(task) for task in tasks]
    results: dict[str, dict] = {}
    for j, net in enumerate(nets):
        rows = results[net.id] = {}
        for i, name in enumerate(names):
            at = (j * len(names) + i) * args.episodes
            mine = episodes[at : at + args.episodes]
            locked = sum(bool(e["locked_rings"]) for e in mine)
            mean = sum(e["travel_time_mean"] for e in mine) / len(mine)
            rows[name] = {"controller": ROWS[name][0], "options": ROWS[name][1],
                          "travel_time_mean": mean, "locked": locked, "episodes": mine}  # fmt: skip
            times = " ".join(f"{e['travel_time_mean']:.1f}" for e in mine)
            print(f"{net.id:24s} {name:36s} {mean:7.1f} s  locked {locked}/{len(mine)}  "
                  f"({times})")  # fmt: skip
    for name in names[1:]:  # against the first row, over the nets
        ratio = geometric_mean([r[name]["travel_time_mean"] / r[names[0]]["travel_time_mean"]
                                for r in results.values()])  # fmt: skip
        print(f"{name}: {ratio:.3f}x {names[0]} (geometric mean over {len(results)} nets)")
    if args.out:
        settings = {k: (str(v) if isinstance(v, Path) else v) for k, v in vars(args).items()}
        args.out.write_text(json.dumps({"settings": settings, "nets": results}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
