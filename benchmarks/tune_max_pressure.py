"""Tune max-pressure's minimum green (not on any test suite).

Grid over ``min_green`` on training-time evaluation episodes (seeds 900000+): t3's five
density levels (1200 s) and Tullastrasse's two count periods (first 3600 s), 50 % CAVs;
prints mean travel time per setting and the mean over them.

    python benchmarks/tune_max_pressure.py [--episodes 2] [--workers 2]
"""

from __future__ import annotations

import argparse

from cvtsc_bench.demand import DENSITY_LEVELS
from cvtsc_bench.learn.trainer import EVAL_SEED
from cvtsc_bench.runner import RunConfig, run
from cvtsc_bench.scenario import get_scenario

MIN_GREENS = (5.0, 10.0, 15.0, 20.0, 30.0, 45.0, 60.0)
SETTINGS = [("t3", f"{lo:g}-{hi:g}", 1200.0) for lo, hi in DENSITY_LEVELS] + [
    ("tulla", "morning", 3600.0),
    ("tulla", "afternoon", 3600.0),
]


def score(min_green: float, episodes: int, workers: int) -> list[float]:
    out = []
    for k, (scenario, demand, duration) in enumerate(SETTINGS):
        config = RunConfig(
            scenario=get_scenario(scenario), controller="max-pressure", cav_rate=0.5,
            controller_options=(("min_green", min_green),), demand=demand, episodes=episodes,
            duration=duration, seed=EVAL_SEED + 1000 * k, workers=workers,
        )  # fmt: skip
        out.append(run(config, progress=False).summary["travel_time_mean"])
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=2)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    names = [f"{s}:{d}" for s, d, _ in SETTINGS]
    print("min_green " + "".join(f"{n:>16}" for n in names) + "    mean")
    for min_green in MIN_GREENS:
        values = score(min_green, args.episodes, args.workers)
        cells = "".join(f"{v:16.1f}" for v in values)
        print(f"{min_green:9g} {cells}{sum(values) / len(values):8.1f}")


if __name__ == "__main__":
    main()
