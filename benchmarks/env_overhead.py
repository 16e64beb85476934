"""The env's cost over plain SUMO (issue targets: at most 1.3x; whole processes 1.5x).

One 3600 s t3 episode at 2000-3000 v/h with 50 % CAVs: RS through the env with full
observations, against the plain ``sumo`` binary on the same route file and options,
interleaved in one run; prints the best and the median of the repeats.

``--breakdown`` also times, on the same route file, libsumo by itself and with each way of
reading the zones' vehicles that was tried: the junction context subscription the env uses,
a subscription of every vehicle, and the zone lanes' vehicle lists plus one getter call per
vehicle and variable. It shows where the env's time goes and why it reads zones the way it does.

    python benchmarks/env_overhead.py [--seed 0] [--repeats 5] [--breakdown] [--whole]
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from cvtsc_bench.env import CvtscParallelEnv
from cvtsc_bench.sumo_home import sumo_binary, sumo_version


def env_episode(seed: int, routes_copy: Path) -> tuple[float, list[str]]:
    """Seconds for reset + 3600 steps with RS; the SUMO arguments it used."""
    env = CvtscParallelEnv("t3", cav_rate=0.5, demand="2000-3000", seed=seed)
    try:
        start = time.perf_counter()
        env.reset(seed=seed)
        while env.agents:
            env.step({a: 0 for a in env.agents})
        elapsed = time.perf_counter() - start
        arguments = env.sumo_arguments()
        assert env.route_file is not None
        shutil.copy(env.route_file, routes_copy)
        original = str(env.route_file)
    finally:
        env.close()
    return elapsed, [str(routes_copy) if a == original else a for a in arguments]


def outputs_in(arguments: list[str], folder: Path) -> list[str]:
    """``arguments`` with SUMO's output files moved into ``folder`` (the env's own folder
    is gone with the env)."""
    args = list(arguments)
    for option, name in (("--statistic-output", "statistics.xml"),
                         ("--collision-output", "collisions.xml")):  # fmt: skip
        if option in args:
            args[args.index(option) + 1] = str(folder / name)
    return args


def plain_sumo(arguments: list[str], folder: Path) -> float:
    """Seconds for the sumo binary on the same inputs and options."""
    args = outputs_in(arguments, folder)
    start = time.perf_counter()
    subprocess.run([sumo_binary("sumo"), *args], check=True, capture_output=True)
    return time.perf_counter() - start


# traci constants (plain ints, identical for libsumo)
_VEHICLE_VARIABLE = 0xA4
_LANE_ID, _LANE_POSITION, _SPEED, _LAST_STEP_IDS = 0x51, 0x56, 0x40, 0x12
_VARIABLES = [_LANE_ID, _LANE_POSITION, _SPEED]
"""What the env reads of each zone vehicle."""


def libsumo_episode(
    arguments: list[str], junction: str, zone_range: float, lanes: list[str], way: str
) -> float:
    """Seconds for libsumo to run the episode, reading the zone's vehicles ``way``."""
    import libsumo

    libsumo.start([sumo_binary("sumo"), *arguments])
    start = time.perf_counter()
    if way == "junction context":
        libsumo.junction.subscribeContext(junction, _VEHICLE_VARIABLE, zone_range + 1.0, _VARIABLES)
    elif way == "lane lists + getters":
        for lane in lanes:
            libsumo.lane.subscribe(lane, [_LAST_STEP_IDS])
    end = float(arguments[arguments.index("--end") + 1])
    while libsumo.simulation.getTime() < end:
        libsumo.simulationStep()
        if way == "junction context":
            libsumo.junction.getContextSubscriptionResults(junction)
        elif way == "every vehicle subscribed":
            for vid in libsumo.simulation.getDepartedIDList():
                libsumo.vehicle.subscribe(vid, _VARIABLES)
            libsumo.vehicle.getAllSubscriptionResults()
        elif way == "lane lists + getters":
            for found in libsumo.lane.getAllSubscriptionResults().values():
                for vid in found[_LAST_STEP_IDS]:
                    libsumo.vehicle.getLanePosition(vid)
                    libsumo.vehicle.getSpeed(vid)
    elapsed = time.perf_counter() - start
    libsumo.close()
    return elapsed


def whole_process(seed: int, repeats: int) -> None:
    """``cvtsc-bench run`` of three one-hour 2000-3000 v/h t3 episodes as one process
    (imports, loading, results written), against the ``sumo`` binary run once per episode on
    the same route files and options; interleaved, median of the repeats."""
    cli = [sys.executable, "-m", "cvtsc_bench.cli", "run", "--scenario", "t3", "--controller",
           "rs", "--demand", "2000-3000", "--episodes", "3", "--duration", "3600", "--seed",
           str(seed), "--no-progress"]  # fmt: skip
    ours, theirs = [], []
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "out"
        env = CvtscParallelEnv("t3", cav_rate=0.5, demand="2000-3000", seed=seed)
        options = [*env.scenario.sumo_options, "--end", "3600", "--no-step-log", "true"]
        net = str(env.network.path)
        env.close()
        for _ in range(repeats):
            start = time.perf_counter()
            subprocess.run([*cli, "--out", str(out)], check=True, capture_output=True)
            ours.append(time.perf_counter() - start)
            total = 0.0
            for k, routes in enumerate(sorted((out / "routes").glob("*.rou.xml"))):
                cmd = [sumo_binary("sumo"), "-n", net, "-r", str(routes), *options,
                       "--seed", str(seed + k)]  # fmt: skip
                start = time.perf_counter()
                subprocess.run(cmd, check=True, capture_output=True)
                total += time.perf_counter() - start
            theirs.append(total)
    a, b = statistics.median(ours), statistics.median(theirs)
    print(
        f"whole processes, 3 episodes: cvtsc-bench run {a:.2f} s, sumo binary x3 {b:.2f} s, "
        f"ratio {a / b:.2f}x (target <= 1.5x)"
    )


WAYS = ("nothing", "junction context", "every vehicle subscribed", "lane lists + getters")


def breakdown(seed: int, repeats: int, folder: Path) -> None:
    """Time libsumo with each way of reading the zone, interleaved; print the best of each."""
    env = CvtscParallelEnv("t3", cav_rate=0.5, demand="2000-3000", seed=seed)
    try:
        env.reset(seed=seed)
        (inter,) = [env.intersection(a) for a in env.possible_agents]
        lanes = [seg.lane for seg in inter.segments]
        zone_range = env.scenario.zone_range
    finally:
        env.close()
    routes = folder / "episode.rou.xml"
    _, arguments = env_episode(seed, routes)
    arguments = outputs_in(arguments, folder)
    times: dict[str, list[float]] = {way: [] for way in WAYS}
    for _ in range(repeats):
        for way in WAYS:
            times[way].append(libsumo_episode(arguments, inter.id, zone_range, lanes, way))
    base = min(times["nothing"])
    print("libsumo, reading the zone's vehicles by (best of the repeats; Python loop included):")
    for way in WAYS:
        best = min(times[way])
        print(f"  {way:26s} {best:.2f} s  (+{best - base:.2f} s)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--breakdown", action="store_true", help="also time the ways tried")
    parser.add_argument("--whole", action="store_true",
                        help="also time whole processes: cvtsc-bench run of three episodes "
                        "against the sumo binary on their route files")  # fmt: skip
    args = parser.parse_args()
    env_times: list[float] = []
    sumo_times: list[float] = []
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        routes = folder / "episode.rou.xml"
        for _ in range(args.repeats):
            t_env, arguments = env_episode(args.seed, routes)
            env_times.append(t_env)
            sumo_times.append(plain_sumo(arguments, folder))
        vehicles = routes.read_text().count("<vehicle ")
    best = min(env_times) / min(sumo_times)
    median = statistics.median(env_times) / statistics.median(sumo_times)
    print(f"t3-v0, 3600 s, 2000-3000 v/h, 50% CAVs, seed {args.seed}, {vehicles} vehicles, "
          f"SUMO {sumo_version()}, {args.repeats} interleaved repeats")  # fmt: skip
    print(f"env, RS, full observations: best {min(env_times):.2f} s, "
          f"median {statistics.median(env_times):.2f} s")  # fmt: skip
    print(f"plain sumo binary:          best {min(sumo_times):.2f} s, "
          f"median {statistics.median(sumo_times):.2f} s")  # fmt: skip
    print(f"ratio env / sumo: best {best:.2f}x, median {median:.2f}x (target <= 1.3x)")
    if args.whole:
        whole_process(args.seed, args.repeats)
    if args.breakdown:
        with tempfile.TemporaryDirectory() as tmp:
            breakdown(args.seed, args.repeats, Path(tmp))


if __name__ == "__main__":
    main()
