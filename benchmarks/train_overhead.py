"""Training wall time against the simulation it needs, measured in one run.

Trains with the default settings (``TrainConfig()``: t3, 50 % CAVs, evaluations included) for
``--steps`` simulated seconds with 1 and with 2 rollout workers, then runs the very same
episodes through the env alone (action 0 every second, one process): the training episodes,
and the evaluation episodes the run played (road signs' reference, the rule's where the
recipe asks for one (``rule_reference``), and the policy's own).
Prints where the training time went (rollouts, updates, evaluations) and the ratios that
issue 13 sets targets for: training / env-only of the same episodes (target <= 3x, 1
worker) and 1-worker / 2-worker training time (target >= 1.7x).

    python benchmarks/train_overhead.py [--steps 38400] [--scenario t3] [--overlap]
    python benchmarks/train_overhead.py --recipe cvtsc-universal   # the layout-free policy
"""

from __future__ import annotations

import argparse
import csv
import tempfile
import time
from dataclasses import replace
from pathlib import Path

from cvtsc_bench.demand import DENSITY_LEVELS
from cvtsc_bench.learn.config import TrainConfig
from cvtsc_bench.learn.rollout import make_env

# The trainer (and torch, which it imports) is imported inside the functions: spawned rollout
# workers import this script again, and with torch at its top each of them would spend seconds
# importing what `cvtsc-bench train`'s workers never load.


def train(config: TrainConfig) -> dict[str, float]:
    """Wall time of a whole run and its parts, from the run's own progress log."""
    from cvtsc_bench.learn.trainer import Trainer

    with tempfile.TemporaryDirectory() as tmp:
        start = time.perf_counter()
        trainer = Trainer(config, Path(tmp))
        trainer.train(progress=False)
        wall = time.perf_counter() - start
        with open(Path(tmp) / "progress.csv", newline="") as fh:
            rows = list(csv.DictReader(fh))
    parts = {
        key: sum(float(r[key]) for r in rows if r.get(key))
        for key in ("time/rollout", "time/update", "time/evaluation")
    }
    parts["reference and setup"] = wall - sum(parts.values())
    return {"wall": wall, "iterations": len(rows), **parts}


def env_only(config: TrainConfig, iterations: int, evaluations: int) -> tuple[float, float]:
    """Seconds to run the run's training episodes, and its evaluation episodes, with action 0."""
    from cvtsc_bench.learn.trainer import EVAL_SEED

    def play(duration: float, demand: str, seed: int) -> None:
        env = make_env(config, duration, demand, seed)
        try:
            env.reset(seed=seed)
            while env.agents:
                env.step(dict.fromkeys(env.agents, 0))
        finally:
            env.close()

    start = time.perf_counter()
    for iteration in range(iterations):
        base = config.seed * 1_000_000 + iteration * config.episodes_per_iteration
        for j in range(config.episodes_per_iteration):
            play(config.episode_duration, config.demand, base + j)
    training = time.perf_counter() - start
    start = time.perf_counter()
    for _ in range(evaluations):
        for level, (low, high) in enumerate(DENSITY_LEVELS):
            for i in range(config.eval_episodes):
                play(config.eval_duration, f"{low:g}-{high:g}", EVAL_SEED + 1000 * level + i)
    return training, time.perf_counter() - start


def reference_evaluations(config: TrainConfig) -> int:
    """Evaluation rounds a fresh run plays before it trains: road signs' reference, and the
    rule's (``rule_reference``) where the config names one."""
    return 1 + bool(config.rule_reference)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=38_400, help="simulated s to train")
    parser.add_argument("--scenario", default="t3")
    parser.add_argument("--overlap", action="store_true", help="overlap_update on")
    parser.add_argument(
        "--recipe",
        help="a shipped layout-free recipe instead of the defaults "
        "(cvtsc-universal, tl-universal): its mixture, tokens and settings",
    )
    args = parser.parse_args()
    base = TrainConfig(scenario=args.scenario, total_steps=args.steps)
    if args.recipe:
        from cvtsc_bench import shipped

        recipe = shipped.agents_folder() / "universal" / f"{args.recipe}.toml"
        base = TrainConfig.from_toml(recipe, total_steps=args.steps)
        args.scenario = f"{args.recipe} recipe ({base.scenario})"
    if args.overlap:
        base = replace(base, overlap_update=True)
    runs = {w: train(replace(base, workers=w)) for w in (1, 2)}
    iterations = int(runs[1]["iterations"])
    evaluations = reference_evaluations(base) + sum(  # and each iteration that evaluated
        1 for i in range(1, iterations + 1) if i % base.eval_every == 0 or i == iterations
    )
    training_env, eval_env = env_only(base, iterations, evaluations)
    simulated = iterations * base.episodes_per_iteration * base.episode_duration
    setting = "overlap_update" if args.overlap else "default TrainConfig"
    print(f"{args.scenario}, {setting}, {iterations} iterations = {simulated:.0f} "
          f"simulated s of training + {evaluations} evaluations")  # fmt: skip
    for workers, run in runs.items():
        parts = ", ".join(f"{k.removeprefix('time/')} {v:.1f}" for k, v in run.items()
                          if k not in ("wall", "iterations"))  # fmt: skip
        print(f"train, {workers} worker(s): {run['wall']:6.1f} s  ({parts})")
    print(f"env only, training episodes:   {training_env:6.1f} s")
    print(f"env only, evaluation episodes: {eval_env:6.1f} s")
    whole = training_env + eval_env
    print(f"train (1 worker) / env only of the same episodes: {runs[1]['wall'] / whole:.2f}x "
          "(target <= 3x)")  # fmt: skip
    print(f"train (1 worker) / env only of the training episodes alone: "
          f"{runs[1]['wall'] / training_env:.2f}x")  # fmt: skip
    print(f"speed-up 2 vs 1 workers: {runs[1]['wall'] / runs[2]['wall']:.2f}x (target >= 1.7x)")


if __name__ == "__main__":
    main()
