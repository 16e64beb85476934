"""Shared grid search for the tune_*.py scripts: one controller option over a list of values,
each scored by mean travel time on training-time evaluation episodes (seeds 900000+, never
a test suite's)."""

from __future__ import annotations

import argparse
from collections.abc import Sequence

from cvtsc_bench.demand import DENSITY_LEVELS
from cvtsc_bench.learn.trainer import EVAL_SEED
from cvtsc_bench.runner import RunConfig, run
from cvtsc_bench.scenario import get_scenario

Setting = tuple[str, str, float]
"""(scenario, demand, episode duration in s)."""

T3_LEVELS: list[Setting] = [("t3", f"{lo:g}-{hi:g}", 1200.0) for lo, hi in DENSITY_LEVELS]


def score(
    controller: str, option: str, value: float, settings: Sequence[Setting], episodes: int,
    workers: int,
) -> list[float]:  # fmt: skip
    """Mean travel time per setting (setting k uses seeds EVAL_SEED + 1000 k + i), 50 % CAVs."""
    out = []
    for k, (scenario, demand, duration) in enumerate(settings):
        config = RunConfig(
            scenario=get_scenario(scenario), controller=controller, cav_rate=0.5,
            controller_options=((option, value),), demand=demand, episodes=episodes,
            duration=duration, seed=EVAL_SEED + 1000 * k, workers=workers,
        )  # fmt: skip
        out.append(run(config, progress=False).summary["travel_time_mean"])
    return out


def grid_main(
    doc: str, controller: str, option: str, values: Sequence[float],
    settings: Sequence[Setting], labels: Sequence[str],
) -> None:  # fmt: skip
    """Parse --episodes/--workers, then print one row per value: the settings and their mean."""
    parser = argparse.ArgumentParser(description=doc.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=2)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    width = max(11, *(len(label) + 2 for label in labels))
    print(f"{option:>9} " + "".join(f"{label:>{width}}" for label in labels) + "    mean")
    for value in values:
        results = score(controller, option, value, settings, args.episodes, args.workers)
        cells = "".join(f"{v:{width}.1f}" for v in results)
        print(f"{value:9g} {cells}{sum(results) / len(results):8.1f}")
