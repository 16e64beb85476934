"""Where a universal agent loses to the courteous rule among the training mixture's nets.

Plays the agent and ``courteous`` (and road signs) on generated training nets
(``random-junction-v1`` seeds below 1 000 000, which training draws from 0-999) at one
setting, one episode each, and lists the nets worst ratio first. These nets are training
nets: what this finds may steer training, unlike the held-out study
(``universal_zero_shot.py``).

    python experiments/survey_training_nets.py --agent training/universal-s20/best.pt \\
        --seeds 0-39 --out experiments/training-nets-survey-s20.json
"""

from __future__ import annotations

import argparse
import json
import math
from concurrent.futures import ProcessPoolExecutor
from functools import partial
from multiprocessing import get_context
from pathlib import Path

from cvtsc_bench.generator import HELD_OUT_SEEDS
from cvtsc_bench.runner import RunConfig, run
from cvtsc_bench.scenario import get_scenario

EPISODE_SEED = 760_000
"""Each net's episode seed is this plus the net's seed (off every other study's seeds)."""
FAMILY = "random-junction-v1"
CONTROLLERS = ("rs", "courteous", "cvtsc-universal")


def seed_range(text: str) -> range:
    """``A-B`` (both included) as a range of training seeds."""
    low, _, high = text.partition("-")
    try:
        seeds = range(int(low), int(high or low) + 1)
    except ValueError:
        raise argparse.ArgumentTypeError(f"seeds are A-B, got {text!r}") from None
    if not seeds or seeds.start < 0 or seeds.stop > HELD_OUT_SEEDS:
        raise argparse.ArgumentTypeError(f"training seeds lie in 0-{HELD_OUT_SEEDS - 1}")
    return seeds


def survey_net(seed: int, agent: Path, cav_rate: float, demand: str, duration: float) -> dict:
    """One net's row: each controller's mean travel time and collisions."""
    row: dict = {"net": f"{FAMILY}:{seed}"}
    for name in CONTROLLERS:
        options = (("agent_file", str(agent)),) if name == "cvtsc-universal" else ()
        config = RunConfig(scenario=get_scenario(row["net"]), controller=name, cav_rate=cav_rate,
                           demand=demand, episodes=1, duration=duration,
                           seed=EPISODE_SEED + seed, workers=1,
                           controller_options=options)  # fmt: skip
        summary = run(config, progress=False).summary
        row[name] = {"travel_time_mean": summary["travel_time_mean"],
                     "collisions": summary["collisions"]}  # fmt: skip
    mine, rule = row["cvtsc-universal"]["travel_time_mean"], row["courteous"]["travel_time_mean"]
    row["vs_courteous"] = mine / rule if rule and not math.isnan(rule) else None
    return row


def survey(agent: Path, seeds: range, cav_rate: float, demand: str, duration: float,
           workers: int) -> list[dict]:  # fmt: skip
    """Every net's row, in seed order whatever the number of workers."""
    play = partial(survey_net, agent=agent, cav_rate=cav_rate, demand=demand, duration=duration)
    with ProcessPoolExecutor(workers, mp_context=get_context("spawn")) as pool:
        rows = []
        for row in pool.map(play, seeds):
            rows.append(row)
            print(f"{row['net']:24s} rs {row['rs']['travel_time_mean']:7.1f}  courteous "
                  f"{row['courteous']['travel_time_mean']:7.1f}  agent "
                  f"{row['cvtsc-universal']['travel_time_mean']:7.1f}", flush=True)  # fmt: skip
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--agent", type=Path, required=True, help="a token agent file (.pt)")
    parser.add_argument("--seeds", type=seed_range, default=seed_range("0-39"))
    parser.add_argument("--cav-rate", type=float, default=0.5)
    parser.add_argument("--demand", default="1000-2000")
    parser.add_argument("--duration", type=float, default=1200.0)
    parser.add_argument("--workers", type=int, default=1, help="nets played side by side")
    parser.add_argument("--out", type=Path)
    args = parser.parse_args()
    if not args.agent.is_file():
        parser.error(f"no such agent file: {args.agent}")
    rows = survey(args.agent, args.seeds, args.cav_rate, args.demand, args.duration,
                  args.workers)  # fmt: skip
    ranked = sorted((r for r in rows if r["vs_courteous"] is not None),
                    key=lambda r: -r["vs_courteous"])  # fmt: skip
    print("\n| net | rs | courteous | agent | / courteous |\n|---|---|---|---|---|")
    for r in ranked:
        times = " | ".join(f"{r[n]['travel_time_mean']:.1f}" for n in CONTROLLERS)
        print(f"| {r['net']} | {times} | {r['vs_courteous']:.2f} |")
    losing = sum(r["vs_courteous"] > 1 for r in ranked)
    print(f"\nthe agent is above the rule on {losing} of {len(ranked)} nets")
    if args.out:
        settings = {k: str(v) for k, v in vars(args).items()}
        args.out.write_text(json.dumps({"settings": settings, "results": rows}, indent=2) + "\n")


if __name__ == "__main__":
    main()
