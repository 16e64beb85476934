"""The env on the largest road net inside the SUMO package, against the plain ``sumo`` binary.

Issue target: a one-hour episode under ``rs`` within 1.5x of ``sumo`` on the same route file,
timed as whole processes (imports and results included), and under ``courteous`` within 2x.

The net is ``tools/game/DRT/osm.net.xml`` (an OpenStreetMap import, 337 agents); the demand is
made by SUMO's own ``randomTrips.py --vclass passenger --validate`` (one trip every
``--period`` seconds for an hour, seed ``--seed``), so both sides read the same routes. The
env runs a user's net re-processed by the installed netconvert (``Scenario.reprocess``), so
``sumo`` runs that copy too; the env's whole process includes making it (about 1 s here).
Each command runs ``--repeats`` times, interleaved; the table shows the median wall time and
the largest resident memory of each.

``--phases`` also times, in this process, where an ``rs`` run's time goes: loading the
scenario (net, routes, route file), the env's reset, its 3600 steps, and libsumo alone
stepping the same files without reading anything.

``--parts CONTROLLER`` times the parts of the env's step (SUMO's step, reading the vehicles,
the zone tracker, the idle agents' outputs, the controller) over one episode in this process.

``--floor`` times what any env that reads every vehicle's lane, position and speed each
second, and hands back PettingZoo's per-agent dicts, must spend beyond libsumo's own steps
(on this net nearly every vehicle is inside some junction's zone).

    python benchmarks/large_net.py [--period 2] [--seed 42] [--repeats 3] [--phases]
    python benchmarks/large_net.py --repeats 0 --parts courteous
    python benchmarks/large_net.py --repeats 3 --floor
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from cvtsc_bench.scenario import USERS_NET_SUMO_OPTIONS, reprocessed_net
from cvtsc_bench.sumo_home import ensure_sumo_home, sumo_binary, sumo_version

DURATION = 3600


def timed(cmd: list[str]) -> tuple[float, float]:
    """Wall seconds and peak resident memory (MiB) of one whole process."""
    start = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _pid, status, usage = os.wait4(proc.pid, 0)
    elapsed = time.perf_counter() - start
    if status != 0:
        raise SystemExit(f"failed: {' '.join(cmd)}\n{proc.stderr.read().decode()[-2000:]}")
    return elapsed, usage.ru_maxrss / 1024


def make_routes(net: Path, folder: Path, period: float, seed: int) -> Path:
    """Validated passenger trips by SUMO's own randomTrips.py."""
    home = Path(ensure_sumo_home() or "")
    routes = folder / "trips.rou.xml"
    env = {**os.environ, "PATH": f"{Path(sumo_binary('duarouter')).parent}:{os.environ['PATH']}"}
    subprocess.run(
        [sys.executable, str(home / "tools" / "randomTrips.py"), "-n", str(reprocessed_net(net)),
         "-o", str(folder / "trips.xml"), "-r", str(routes), "--vclass", "passenger",
         "--validate", "--end", str(DURATION), "--period", str(period), "--seed", str(seed)],
        check=True, capture_output=True, env=env, cwd=folder,
    )  # fmt: skip
    return routes


def phases(net: Path, routes: Path, folder: Path) -> None:
    """Seconds of each part of an rs run in this process, and of libsumo by itself."""
    import libsumo

    from cvtsc_bench.env import CvtscParallelEnv
    from cvtsc_bench.scenario import custom_scenario

    start = time.perf_counter()
    scenario = custom_scenario(net, routes)
    loaded = time.perf_counter()
    env = CvtscParallelEnv(scenario, cav_rate=0.5, duration=DURATION, seed=0)
    env.reset(seed=0)
    reset = time.perf_counter()
    while env.agents:
        env.step(dict.fromkeys(env.agents, 0))
    stepped = time.perf_counter()
    env.close()
    libsumo.start([sumo_binary("sumo"), "-n", str(reprocessed_net(net)), "-r", str(routes),
                   *USERS_NET_SUMO_OPTIONS, "--seed", "0", "--end", str(DURATION),
                   "--no-step-log", "true", "--no-warnings", "true"])  # fmt: skip
    alone = time.perf_counter()
    while libsumo.simulation.getTime() < DURATION:
        libsumo.simulationStep()
    libsumo.close()
    done = time.perf_counter()
    agents = len(env.possible_agents)
    print(f"phases of an rs run in one process: scenario {loaded - start:.2f} s, env + reset "
          f"{reset - loaded:.2f} s, {DURATION} steps {stepped - reset:.2f} s; libsumo alone "
          f"on the same files {done - alone:.2f} s ({agents} agents)")  # fmt: skip


def floor(net: Path, routes: Path, repeats: int) -> None:
    """What any env reading every vehicle's lane, position and speed each second through
    libsumo's getters must spend, in this process, against libsumo stepping alone: (a)
    libsumo alone; (b) plus those reads; (c) plus the per-agent entries a PettingZoo
    parallel env hands back each step (an observation view of one fresh zeroed block, a
    reward, termination and truncation, an info dict). Interleaved, median of ``repeats``."""
    import libsumo
    import numpy as np
    from libsumo import _libsumo as compiled

    from cvtsc_bench.env import CvtscParallelEnv
    from cvtsc_bench.scenario import custom_scenario

    env = CvtscParallelEnv(custom_scenario(net, routes), cav_rate=0.5, duration=DURATION, seed=0)
    names = list(env.possible_agents)
    sizes = [int(np.prod(env.observation_space(a).shape)) for a in names]
    zone_lanes = {lane for agent in names for lane in env._agent(agent).lanes}
    env.close()
    counted = {"vehicles": 0, "in a zone": 0, "samples": 0}
    cuts = np.cumsum([0, *sizes]).tolist()
    slices = [(a, cuts[k], cuts[k + 1]) for k, a in enumerate(names)]
    command = [sumo_binary("sumo"), "-n", str(reprocessed_net(net)), "-r", str(routes),
               *USERS_NET_SUMO_OPTIONS, "--seed", "0", "--end", str(DURATION),
               "--no-step-log", "true", "--no-warnings", "true"]  # fmt: skip

    def episode(reads: bool, outputs: bool) -> float:
        libsumo.start(command)
        ids, lane = compiled.vehicle_getIDList, compiled.vehicle_getLaneID
        position, speed = compiled.vehicle_getLanePosition, compiled.vehicle_getSpeed
        start = time.perf_counter()
        while libsumo.simulation.getTime() < DURATION:
            libsumo.simulationStep()
            if reads:
                every = ids()
                lanes = list(map(lane, every))
                list(map(position, every)), list(map(speed, every))
                if not outputs and int(libsumo.simulation.getTime()) % 100 == 0:
                    counted["samples"] += 1
                    counted["vehicles"] += len(lanes)
                    counted["in a zone"] += sum(found in zone_lanes for found in lanes)
            if outputs:
                block = np.zeros(cuts[-1], np.float32)
                {a: block[i:j] for a, i, j in slices}
                dict.fromkeys(names, 0.0), dict.fromkeys(names, False), dict.fromkeys(names, False)
                idle = {"needs_action": False, "released": (), "time": 0.0}
                {a: idle.copy() for a in names}
        elapsed = time.perf_counter() - start
        libsumo.close()
        return elapsed

    ways = {
        "(a) libsumo alone": (False, False),
        "(b) + every vehicle's lane, position, speed": (True, False),
        "(c) + per-agent outputs (PettingZoo's dicts)": (True, True),
    }
    seconds: dict[str, list[float]] = {k: [] for k in ways}
    for _ in range(repeats):
        for name, (reads, outputs) in ways.items():
            seconds[name].append(episode(reads, outputs))
    base = statistics.median(seconds["(a) libsumo alone"])
    samples = max(counted["samples"], 1)
    print(f"the floor of an env reading every vehicle each second ({len(names)} agents; "
          f"{counted['vehicles'] / samples:.0f} vehicles in the net, "
          f"{counted['in a zone'] / samples:.0f} of them on a zone lane, every 100 s on "
          f"average), {DURATION} steps, median of {repeats}:")  # fmt: skip
    for name, found in seconds.items():
        median = statistics.median(found)
        print(f"  {name:48s} {median:6.2f} s  {median / base:.2f}x libsumo alone")


def parts(net: Path, routes: Path, controller: str) -> None:
    """Seconds of each part of the env's step over one episode of ``controller``, in this
    process: timers wrapped around the env's parts (they add a little time of their own)."""
    from collections import Counter

    import libsumo

    from cvtsc_bench import outputs, zone_tracking, zones
    from cvtsc_bench.controllers import load_controller
    from cvtsc_bench.env import CvtscParallelEnv
    from cvtsc_bench.observation import SlotBlock
    from cvtsc_bench.scenario import custom_scenario

    spent: Counter[str] = Counter()

    def timed_call(owner: object, name: str, label: str) -> None:
        inner = getattr(owner, name)

        def timer(*args: object, **kwargs: object) -> object:
            start = time.perf_counter()
            try:
                return inner(*args, **kwargs)
            finally:
                spent[label] += time.perf_counter() - start

        setattr(owner, name, timer)

    timed_call(libsumo, "simulationStep", "SUMO's step (libsumo)")
    timed_call(zones.VehicleReader, "refresh", "reading every vehicle's lane and position")
    timed_call(zone_tracking.ZoneTracker, "refresh", "zone tracker (speeds, entries, releases)")
    timed_call(outputs.IdleOutputs, "outputs", "idle agents' outputs")
    timed_call(SlotBlock, "write", "slot observations")
    timed_call(CvtscParallelEnv, "check_actions", "action checks")
    timed_call(CvtscParallelEnv, "zone_vehicles", "zone_vehicles (asked by the controller)")
    env = CvtscParallelEnv(custom_scenario(net, routes), cav_rate=0.5, duration=DURATION, seed=0)
    rule = load_controller(controller)
    observations, infos = env.reset(seed=0)
    rule.reset(env)
    start = time.perf_counter()
    while env.agents:
        before = time.perf_counter()
        actions = rule.act(observations, infos)
        spent["the controller (zone_vehicles included)"] += time.perf_counter() - before
        observations, _, _, _, infos = env.step(actions)
    total = time.perf_counter() - start
    env.close()
    print(f"parts of a {controller} episode's {DURATION} steps ({total:.2f} s in all):")
    for label, seconds in spent.most_common():
        print(f"  {label:45s} {seconds:6.2f} s")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--period", type=float, default=2.0, help="s between trips (2: 1800)")
    parser.add_argument("--seed", type=int, default=42)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--phases", action="store_true", help="where an rs run's time goes")
    parser.add_argument("--parts", metavar="CONTROLLER", help="time the env's parts under it")
    parser.add_argument("--floor", action="store_true", help="what reading every vehicle costs")
    args = parser.parse_args()

    net = Path(ensure_sumo_home() or "") / "tools" / "game" / "DRT" / "osm.net.xml"
    folder = Path(tempfile.mkdtemp(prefix="cvtsc-large-net-"))
    try:
        routes = make_routes(net, folder, args.period, args.seed)
        trips = routes.read_text().count("<vehicle ")
        cli = [sys.executable, "-m", "cvtsc_bench.cli", "run", "--net", str(net), "--routes",
               str(routes), "--cav-rate", "0.5", "--episodes", "1", "--duration",
               str(DURATION), "--no-progress", "--out", str(folder / "out")]  # fmt: skip
        outputs = ["--statistic-output", str(folder / "stats.xml"),
                   "--collision-output", str(folder / "collisions.xml")]  # fmt: skip
        quiet = ["--no-step-log", "true", "--no-warnings", "true"]
        sumo = [sumo_binary("sumo"), "-n", str(reprocessed_net(net)), "-r", str(routes),
                *USERS_NET_SUMO_OPTIONS, "--seed", "0", "--end", str(DURATION), *outputs,
                *quiet]  # fmt: skip
        commands = {
            "sumo": sumo,
            "rs": [*cli, "--controller", "rs"],
            "courteous": [*cli, "--controller", "courteous"],
        }
        wall: dict[str, list[float]] = {k: [] for k in commands}
        memory: dict[str, float] = dict.fromkeys(commands, 0.0)
        for _ in range(args.repeats):
            for name, cmd in commands.items():
                seconds, mib = timed(cmd)
                wall[name].append(seconds)
                memory[name] = max(memory[name], mib)
        print(f"DRT osm.net.xml, {trips} trips from randomTrips.py (period {args.period:g} s, "
              f"seed {args.seed}), {DURATION} s, SUMO {sumo_version()}, "
              f"median of {args.repeats}")  # fmt: skip
        if args.repeats > 0:
            base = statistics.median(wall["sumo"])
            print("| run | wall s | x sumo | peak memory MiB |")
            print("|---|---|---|---|")
            for name in commands:
                median = statistics.median(wall[name])
                print(f"| {name} | {median:.2f} | {median / base:.2f} | {memory[name]:.0f} |")
        if args.phases:
            phases(net, routes, folder)
        if args.parts:
            parts(net, routes, args.parts)
        if args.floor:
            floor(net, routes, max(args.repeats, 1))
    finally:
        shutil.rmtree(folder, ignore_errors=True)


if __name__ == "__main__":
    main()
