"""Suite wall time with 1 and 2 workers (scaling efficiency), measured in one run.

    python benchmarks/suite_scaling.py [--suite quick] [--controller rs]

Each run evaluates the whole suite into a fresh temporary folder; efficiency is
t(1 worker) / (2 * t(2 workers)).
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from cvtsc_bench.evaluate import Evaluation
from cvtsc_bench.suite import get_suite


def wall_time(suite_name: str, controller: str, workers: int) -> float:
    suite = get_suite(suite_name)
    with tempfile.TemporaryDirectory() as tmp:
        start = time.perf_counter()
        Evaluation(suite, controller, Path(tmp)).run(workers=workers, progress=False)
        return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--suite", default="quick")
    parser.add_argument("--controller", default="rs")
    args = parser.parse_args()
    one = wall_time(args.suite, args.controller, 1)
    two = wall_time(args.suite, args.controller, 2)
    suite = get_suite(args.suite)
    print(f"{suite.id} ({len(suite.tasks())} episodes), controller {args.controller}")
    print(f"1 worker:  {one:7.1f} s")
    print(f"2 workers: {two:7.1f} s   speed-up {one / two:.2f}x, efficiency {one / (2 * two):.0%}")


if __name__ == "__main__":
    main()
