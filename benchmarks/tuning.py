"""Shared grid search for the tune_*.py scripts: controller options over a list of values,
each scored by mean travel time on training-time evaluation episodes (seeds 900000+, never
a test suite's)."""

from __future__ import annotations

import argparse
from collections.abc import Sequence

from cvtsc_bench.demand import DENSITY_LEVELS
from cvtsc_bench.learn.trainer import EVAL_SEED
from cvtsc_bench.runner import RunConfig, run
from cvtsc_bench.scenario import Scenario, get_scenario

Setting = tuple[str | Scenario, str, float]
"""(scenario, demand, episode duration in s)."""

T3_LEVELS: list[Setting] = [("t3", f"{lo:g}-{hi:g}", 1200.0) for lo, hi in DENSITY_LEVELS]


def score(
    controller: str, options: tuple[tuple[str, float], ...], settings: Sequence[Setting],
    episodes: int, workers: int,
) -> list[float]:  # fmt: skip
    """Mean travel time per setting (setting k uses seeds EVAL_SEED + 1000 k + i), 50 % CAVs."""
    out = []
    for k, (scenario, demand, duration) in enumerate(settings):
        config = RunConfig(
            scenario=get_scenario(scenario) if isinstance(scenario, str) else scenario,
            controller=controller, cav_rate=0.5,
            controller_options=options, demand=demand, episodes=episodes,
            duration=duration, seed=EVAL_SEED + 1000 * k, workers=workers,
        )  # fmt: skip
        out.append(run(config, progress=False).summary["travel_time_mean"])
    return out


def grid_main(
    doc: str, controller: str, option: str | tuple[str, ...],
    values: Sequence[float] | Sequence[tuple[float, ...]], settings: Sequence[Setting],
    labels: Sequence[str], references: Sequence[str] = (),
) -> None:  # fmt: skip
    """Parse --episodes/--workers, then print one row per value (a tuple of values where
    ``option`` names several): the settings and their mean; then one row per controller in
    ``references``, at its defaults, on the same episodes."""
    names = (option,) if isinstance(option, str) else option
    parser = argparse.ArgumentParser(description=doc.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=2)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    width = max(11, *(len(label) + 2 for label in labels))
    head = ",".join(names)
    column = max(9, len(head))
    print(f"{head:>{column}} " + "".join(f"{label:>{width}}" for label in labels) + "    mean")
    rows = [(",".join(f"{v:g}" for v in row), controller, tuple(zip(names, row, strict=True)))
            for row in (v if isinstance(v, tuple) else (v,) for v in values)]  # fmt: skip
    rows += [(name, name, ()) for name in references]
    for shown, name, options in rows:
        results = score(name, options, settings, args.episodes, args.workers)
        cells = "".join(f"{v:{width}.1f}" for v in results)
        print(f"{shown:>{column}} {cells}{sum(results) / len(results):8.1f}", flush=True)
