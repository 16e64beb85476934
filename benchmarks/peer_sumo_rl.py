"""Our env beside its nearest peer, sumo-rl, on one signalized junction (issue 13).

One hour of t3's signalized variant at 2000-3000 v/h (seed 0): the env's own route file and
net are copied, and the same files run through

* the plain ``sumo`` binary (its program, no controller),
* sumo-rl's ``SumoEnvironment`` (single agent, libsumo, deciding every 1 s and every 5 s;
  its default observation and reward computed as it always does; it wants its yellow
  shorter than the decision interval, so 3 s at 5 s decisions and none at 1 s),
* our ``CvtscParallelEnv`` with ``control="signals"`` (observations, rewards and infos every
  second; "5 s" repeats each action for five steps, as an agent deciding every 5 s would),

each choosing the next green phase in a fixed 30 s rotation, interleaved, median of the
repeats. Every figure is a whole episode (start, reset and 3600 simulated seconds) inside one
Python process, so imports are not counted. sumo-rl is an optional extra:

    pip install ".[peers]"      # sumo-rl; it needs SUMO_HOME, which the script sets
    python benchmarks/peer_sumo_rl.py [--repeats 3]
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

from cvtsc_bench.env import CvtscParallelEnv
from cvtsc_bench.sumo_home import sumo_binary, sumo_version

DEMAND, SEED, DURATION, ROTATION = "2000-3000", 0, 3600, 30


def ours(decide_every: int) -> float:
    """Seconds for our env's episode, deciding every ``decide_every`` s."""
    env = CvtscParallelEnv("t3", cav_rate=0.5, demand=DEMAND, duration=DURATION, seed=SEED,
                           control="signals")  # fmt: skip
    try:
        start = time.perf_counter()
        env.reset(seed=SEED)
        phases = {a: env.action_space(a).n for a in env.possible_agents}
        t = 0
        while env.agents:
            step = t - t % decide_every
            env.step({a: (step // ROTATION) % n for a, n in phases.items()})
            t += 1
        return time.perf_counter() - start
    finally:
        env.close()


def copy_inputs(folder: Path) -> tuple[Path, Path]:
    env = CvtscParallelEnv("t3", cav_rate=0.5, demand=DEMAND, duration=DURATION, seed=SEED,
                           control="signals")  # fmt: skip
    try:
        env.reset(seed=SEED)
        args = env.sumo_arguments()
        net = folder / "t3.signals.net.xml"
        routes = folder / "episode.rou.xml"
        shutil.copy(args[args.index("-n") + 1], net)
        assert env.route_file is not None
        shutil.copy(env.route_file, routes)
        return net, routes
    finally:
        env.close()


def plain_sumo(net: Path, routes: Path) -> float:
    cmd = [sumo_binary("sumo"), "-n", str(net), "-r", str(routes), "--end", str(DURATION),
           "--time-to-teleport", "-1", "--no-step-log", "true", "--seed", str(SEED)]  # fmt: skip
    start = time.perf_counter()
    subprocess.run(cmd, check=True, capture_output=True)
    return time.perf_counter() - start


def sumo_rl(net: Path, routes: Path, delta: int) -> float:
    import libsumo
    import sumo_rl.environment.env as peer
    from sumo_rl import SumoEnvironment

    # sumo-rl picks libsumo by LIBSUMO_AS_TRACI at import; our package imported the traci
    # package first, so point it at libsumo directly (the same simulator our env drives)
    peer.traci, peer.LIBSUMO = libsumo, True

    env = SumoEnvironment(net_file=str(net), route_file=str(routes), single_agent=True,
                          num_seconds=DURATION, delta_time=delta, yellow_time=min(3, delta - 1),
                          use_gui=False, sumo_seed=SEED, sumo_warnings=False)  # fmt: skip
    try:
        start = time.perf_counter()
        env.reset(seed=SEED)
        n, done = env.action_space.n, False
        while not done:
            action = (int(env.sim_step) // ROTATION) % n
            _, _, _, done, _ = env.step(action)
        return time.perf_counter() - start
    finally:
        env.close()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    import sumo

    os.environ.setdefault("SUMO_HOME", sumo.SUMO_HOME)
    times: dict[str, list[float]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        net, routes = copy_inputs(Path(tmp))
        runs = {
            "sumo binary": lambda: plain_sumo(net, routes),
            "sumo-rl, 1 s decisions": lambda: sumo_rl(net, routes, 1),
            "sumo-rl, 5 s decisions": lambda: sumo_rl(net, routes, 5),
            "cvtsc-bench env, 1 s decisions": lambda: ours(1),
            "cvtsc-bench env, 5 s decisions": lambda: ours(5),
        }
        for _ in range(args.repeats):
            for name, fn in runs.items():
                times.setdefault(name, []).append(fn())
    base = statistics.median(times["sumo binary"])
    print(f"SUMO {sumo_version()}, t3 signalized, {DEMAND} v/h, {DURATION} s, median of "
          f"{args.repeats}")  # fmt: skip
    print("| run | wall s | x sumo binary |\n|---|---|---|")
    for name, values in times.items():
        median = statistics.median(values)
        print(f"| {name} | {median:.2f} | {median / base:.2f} |")


if __name__ == "__main__":
    main()
