"""Suite wall time with 1 and 2 workers (scaling efficiency), measured in one run, and the
full suite's wall time per controller estimated from a stratified sample.

    python benchmarks/suite_scaling.py [--suite quick] [--controllers rs,tl] [--sample K]

Each measurement evaluates into a fresh temporary folder. ``--sample K`` evaluates the first
K episodes of every setting (the suite's own seeds) and scales the time by episodes / K to
estimate the whole suite; without it the whole suite runs. Efficiency is
t(1 worker) / (2 * t(2 workers)). Pause other jobs while it runs.
"""

from __future__ import annotations

import argparse
import dataclasses
import tempfile
import time
from pathlib import Path

from cvtsc_bench.evaluate import Evaluation
from cvtsc_bench.suite import Suite, get_suite


def wall_time(suite: Suite, controller: str, workers: int) -> float:
    with tempfile.TemporaryDirectory() as tmp:
        start = time.perf_counter()
        evaluation = Evaluation(suite, controller, Path(tmp))
        evaluation.run(workers=workers, progress=False)
        if evaluation.failures():
            raise SystemExit(f"{controller}: {evaluation.failures()[0]}")
        return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--suite", default="quick")
    parser.add_argument("--controllers", default="rs", help="comma-separated controller names")
    parser.add_argument("--sample", type=int, default=0, help="episodes per setting (0: all)")
    args = parser.parse_args()
    full = get_suite(args.suite)
    suite = full
    if args.sample:
        suite = dataclasses.replace(full, episodes=min(args.sample, full.episodes))
    factor = len(full.tasks()) / len(suite.tasks())
    print(f"{full.id}: {len(full.tasks())} episodes; measured on {len(suite.tasks())} "
          f"(first {suite.episodes} of every setting), scaled x{factor:g}")  # fmt: skip
    print(f"{'controller':>16} {'1 worker':>10} {'2 workers':>10} {'speed-up':>9} "
          f"{'efficiency':>10} {'suite, 2 workers':>17}")  # fmt: skip
    for controller in args.controllers.split(","):
        one = wall_time(suite, controller, 1)
        two = wall_time(suite, controller, 2)
        estimate = two * factor
        shown = f"{estimate:.1f} s" if estimate < 120 else f"{estimate / 60:.1f} min"
        print(f"{controller:>16} {one:9.1f}s {two:9.1f}s {one / two:8.2f}x {one / (2 * two):10.0%} "
              f"{shown:>17}")  # fmt: skip


if __name__ == "__main__":
    main()
