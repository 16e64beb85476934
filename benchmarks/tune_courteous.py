"""Tune the rule-based courteous controller's waiting threshold (not on any test suite).

Grid over ``threshold`` on the training-time evaluation episodes (seeds 900000+, 1200 s, the
five density levels, 50 % CAVs); prints mean travel time per level and the mean over levels.

    python benchmarks/tune_courteous.py [--episodes 2] [--workers 2]
"""

from __future__ import annotations

import argparse

from cvtsc_bench.demand import DENSITY_LEVELS
from cvtsc_bench.learn.trainer import EVAL_SEED
from cvtsc_bench.runner import RunConfig, run
from cvtsc_bench.scenario import get_scenario

THRESHOLDS = (5.0, 10.0, 20.0, 30.0, 45.0)


def score(threshold: float, episodes: int, workers: int) -> list[float]:
    out = []
    for level, (low, high) in enumerate(DENSITY_LEVELS):
        config = RunConfig(
            scenario=get_scenario("t3"), controller="courteous", cav_rate=0.5,
            controller_options=(("threshold", threshold),),
            demand=f"{low:g}-{high:g}", episodes=episodes, duration=1200.0,
            seed=EVAL_SEED + 1000 * level, workers=workers,
        )  # fmt: skip
        out.append(run(config, progress=False).summary["travel_time_mean"])
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=2)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    print(
        "threshold " + "".join(f"{f'{lo:g}-{hi:g}':>11}" for lo, hi in DENSITY_LEVELS) + "   mean"
    )
    for threshold in THRESHOLDS:
        values = score(threshold, args.episodes, args.workers)
        cells = "".join(f"{v:11.1f}" for v in values)
        print(f"{threshold:9g} {cells}{sum(values) / len(values):7.1f}")


if __name__ == "__main__":
    main()
