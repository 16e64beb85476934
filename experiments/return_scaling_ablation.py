"""Return scaling (eq. 4) on and off, several seeds per arm at one equal training budget.

The shipped a5 and a5-nors are one seed each with unequal budgets (2.3 M and 1.34 M simulated
s), too little to settle the paper's claim that a5 without return scaling is worse at
0-1000 v/h. This script trains both arms from a5's config (``baselines/agents/t3/a5.toml``)
with only the seed, the budget and ``return_scaling`` changed, then evaluates each run's
``best.pt`` (chosen by the trainer, as for the shipped agents) greedily on paper-t3-v0's own
test episodes at 50 % CAVs.

python experiments/return_scaling_ablation.py train --arm on    # seeds 16-19; resumable
python experiments/return_scaling_ablation.py train --arm off
python experiments/return_scaling_ablation.py measure        # -> return-scaling-ablation.json
python experiments/return_scaling_ablation.py                # print the table
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
BASE_CONFIG = ROOT / "baselines" / "agents" / "t3" / "a5.toml"
RUNS = ROOT / "runs" / "ablation"
OUT = ROOT / "experiments" / "return-scaling-ablation.json"
SUITE = "paper-t3-v0"
CAV_RATE = 0.5
BUDGET = 768_000
"""Simulated seconds per run (40 iterations of a5's 16 x 1200 s episodes)."""
SEEDS = (16, 17, 18, 19)
LEVELS = ("0-1000", "1000-2000")
ARMS = {"on": True, "off": False}
"""Arm name -> return_scaling."""


def run_folder(arm: str, seed: int) -> Path:
    return RUNS / f"{arm}-s{seed}"


def train(arm: str, seeds: list[int], budget: int, workers: int) -> None:
    """Train (or resume) one run per seed; finished runs are left as they are."""
    from cvtsc_bench.learn.config import TrainConfig
    from cvtsc_bench.learn.trainer import Trainer

    for seed in seeds:
        out = run_folder(arm, seed)
        if (out / "checkpoint.pt").exists():
            trainer = Trainer.resume(out, total_steps=budget, workers=workers)
        else:
            config = TrainConfig.from_toml(
                BASE_CONFIG,
                seed=seed,
                total_steps=budget,
                workers=workers,
                return_scaling=ARMS[arm],
            )
            trainer = Trainer(config, out)
        trainer.train(progress=True)


def _episode(args: tuple[str, str, int]) -> dict[str, Any]:
    """Evidence of one suite episode driven by the agent file ``path`` (a worker process)."""
    from cvtsc_bench.metrics import episode_evidence
    from cvtsc_bench.runner import RunConfig, run_episode
    from cvtsc_bench.scenario import get_scenario
    from cvtsc_bench.suite import get_suite

    path, demand, seed = args
    suite = get_suite(SUITE)
    config = RunConfig(
        scenario=get_scenario(suite.scenario),
        controller="cvtsc",
        cav_rate=CAV_RATE,
        demand=demand,
        episodes=1,
        duration=suite.duration,
        seed=seed,
        controller_options=(("agent_file", path),),
    )
    result = run_episode(config, 0)
    return episode_evidence(result.passages, result.trips, result.safety)


def measure(levels: list[str], workers: int, episodes: int = 50) -> None:
    """Evaluate every finished run on the suite's first ``episodes`` episodes per level.

    OUT is rewritten after each (run, level); a figure already there for the same agent file
    (by checksum) and episodes is kept, so an interrupted or repeated call redoes nothing.
    """
    import hashlib
    from concurrent.futures import ProcessPoolExecutor
    from multiprocessing import get_context

    from tqdm import tqdm

    from cvtsc_bench.learn.policy import AgentFile
    from cvtsc_bench.metrics import pool
    from cvtsc_bench.suite import get_suite

    suite = get_suite(SUITE)
    rows = load()
    runs = sorted(p for p in RUNS.glob("*-s*") if (p / "best.pt").is_file())
    for folder in tqdm(runs, desc="runs"):
        meta = AgentFile.load(folder / "best.pt").meta
        final = AgentFile.load(folder / "final.pt").meta if (folder / "final.pt").is_file() else {}
        if final.get("sim_seconds", 0) < meta["config"]["total_steps"]:
            print(f"skipping {folder.name}: not trained to its budget yet", file=sys.stderr)
            continue
        agent_sha = hashlib.sha256((folder / "best.pt").read_bytes()).hexdigest()[:16]
        for level in levels:
            if any(r["agent_sha256"] == agent_sha and r["demand"] == level
                   and r["episodes"] == episodes for r in rows):  # fmt: skip
                continue
            rows = [r for r in rows if not (r["run"] == folder.name and r["demand"] == level)]
            tasks = [t for t in suite.tasks()
                     if t.setting.cav_rate == CAV_RATE and t.setting.demand == level
                     and t.index < episodes]  # fmt: skip
            jobs = [(str(folder / "best.pt"), level, t.seed) for t in tasks]
            with ProcessPoolExecutor(workers, mp_context=get_context("spawn")) as ex:
                s = pool(list(ex.map(_episode, jobs)))
            rows.append({
                "run": folder.name,
                "agent_sha256": agent_sha,
                "arm": folder.name.split("-s")[0],
                "return_scaling": meta["config"]["return_scaling"],
                "seed": meta["config"]["seed"],
                "budget_sim_s": meta["config"]["total_steps"],
                "best_iteration": meta["iteration"],
                "demand": level,
                "episodes": s["episodes"],
                "suite_seeds": f"{tasks[0].seed}-{tasks[-1].seed}",
                "throughput": s["throughput"],
                "travel_time_mean": s["travel_time_mean"],
                "travel_time_std": s["travel_time_std"],
                "collisions": s["collisions"],
            })  # fmt: skip
            rows.sort(key=lambda r: (r["run"], r["demand"]))
            tmp = OUT.with_suffix(".json.part")
            tmp.write_text(json.dumps(rows, indent=1) + "\n")
            tmp.replace(OUT)


def load() -> list[dict[str, Any]]:
    """The measured rows (empty before ``measure`` ran)."""
    return json.loads(OUT.read_text()) if OUT.exists() else []


def by_seed(rows: list[dict[str, Any]], arm: str, level: str) -> dict[int, float]:
    """Seed -> mean travel time over all vehicles, for one arm at one level."""
    return {r["seed"]: r["travel_time_mean"] for r in rows
            if r["arm"] == arm and r["demand"] == level}  # fmt: skip


def table(rows: list[dict[str, Any]]) -> str:
    """Mean travel time per seed and arm, and the arms' mean over seeds, per level."""
    levels = sorted({r["demand"] for r in rows}, key=lambda lv: int(lv.split("-")[0]))
    seeds = sorted({r["seed"] for r in rows})
    lines = [
        "| return scaling | level (v/h) | "
        + " | ".join(f"seed {s}" for s in seeds)
        + " | mean over seeds |",
        "|---|---|" + "---|" * (len(seeds) + 1),
    ]
    for arm in ARMS:
        for level in levels:
            got = by_seed(rows, arm, level)
            cells = [f"{got[s]:.1f}" if s in got else "-" for s in seeds]
            mean = f"{statistics.fmean(got.values()):.1f}" if got else "-"
            lines.append(f"| {arm} | {level} | " + " | ".join(cells) + f" | {mean} |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = parser.add_subparsers(dest="command")
    p_train = sub.add_parser("train", help="train (or resume) one arm's runs")
    p_train.add_argument("--arm", choices=sorted(ARMS), required=True)
    p_train.add_argument("--seeds", type=int, nargs="+", default=list(SEEDS))
    p_train.add_argument("--budget", type=int, default=BUDGET, help="simulated s per run")
    p_train.add_argument("--workers", type=int, default=1)
    p_measure = sub.add_parser("measure", help="evaluate every finished run")
    p_measure.add_argument("--levels", nargs="+", default=list(LEVELS))
    p_measure.add_argument("--workers", type=int, default=2)
    p_measure.add_argument("--episodes", type=int, default=50, help="per level (suite: 50)")
    args = parser.parse_args(argv)
    if args.command == "train":
        train(args.arm, args.seeds, args.budget, args.workers)
    elif args.command == "measure":
        measure(args.levels, args.workers, args.episodes)
    rows = load()
    if not rows:
        print(f"no {OUT.relative_to(ROOT)} yet: run the train and measure steps", file=sys.stderr)
        return 1
    print(table(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
