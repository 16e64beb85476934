"""Training throughput with 1 and 2 rollout workers, measured in one run.

Decisions per second and simulated seconds per second of a short PPO run on t3 (a5's
settings, 4 episodes of 600 s per iteration, 3 iterations, no evaluation).

    python benchmarks/train_throughput.py [--iterations 3]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from cvtsc_bench.learn.config import TrainConfig
from cvtsc_bench.learn.trainer import Trainer

CONFIG = Path(__file__).resolve().parents[1] / "baselines" / "agents" / "t3" / "a5.toml"


def measure(workers: int, iterations: int) -> tuple[float, float, float]:
    config = TrainConfig.from_toml(
        CONFIG, workers=workers, episodes_per_iteration=4, episode_duration=600.0,
        total_steps=iterations * 4 * 600, eval_every=10**9,
    )  # fmt: skip
    with tempfile.TemporaryDirectory() as tmp:
        trainer = Trainer(config, Path(tmp))
        trainer.reference_eval = {"skipped": 0.0}  # no road-signs evaluation in a benchmark
        start = time.perf_counter()
        trainer.train(progress=False)
        elapsed = time.perf_counter() - start
    return elapsed, trainer.decisions / elapsed, trainer.sim_seconds / elapsed


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--iterations", type=int, default=3)
    args = parser.parse_args()
    results = {w: measure(w, args.iterations) for w in (1, 2)}
    print(f"t3, a5 settings, {args.iterations} iterations x 4 episodes x 600 s")
    for w, (elapsed, dps, sps) in results.items():
        print(f"{w} worker(s): {elapsed:6.1f} s  {dps:7.0f} decisions/s  {sps:7.0f} sim-s/s")
    print(f"speed-up 2 vs 1 workers: {results[1][0] / results[2][0]:.2f}x")


if __name__ == "__main__":
    main()
