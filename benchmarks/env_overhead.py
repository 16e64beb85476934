"""The env's cost over plain SUMO (issue target: at most 1.5x).

One 3600 s t3 episode at 2000-3000 v/h with 50 % CAVs: RS through the env with full
observations, against the plain ``sumo`` binary on the same route file and options,
interleaved in one run; prints the best and the median of the repeats.

    python benchmarks/env_overhead.py [--seed 0] [--repeats 5]
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import subprocess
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


def plain_sumo(arguments: list[str], folder: Path) -> float:
    """Seconds for the sumo binary on the same inputs and options."""
    args = list(arguments)
    i = args.index("--statistic-output")
    args[i + 1] = str(folder / "statistics.xml")
    start = time.perf_counter()
    subprocess.run([sumo_binary("sumo"), *args], check=True, capture_output=True)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--repeats", type=int, default=5)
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
    print(f"ratio env / sumo: best {best:.2f}x, median {median:.2f}x (target <= 1.5x)")


if __name__ == "__main__":
    main()
