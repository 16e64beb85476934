"""Where a universal run wins and loses: its evaluation episodes one by one.

A training run's greedy evaluation pools, per density level, episodes on different nets and
CAV rates (each drawn from the episode's seed), so one bad net can move a level's figure.
This replays each of those episodes (the trainer's seeds, 1200 s) with the agent, the rule
and road signs and prints each episode's mean travel time, worst ratio to the rule first.

    python experiments/eval_breakdown.py training/universal-s6 --agent best.pt
    python experiments/eval_breakdown.py training/universal-s6 --agent-option max_hold=30
    python experiments/eval_breakdown.py training/tl-universal-s0 --rule actuated
    python experiments/eval_breakdown.py training/tl-universal-s0 --program-phases

The agent is the run's kind of universal controller (``cvtsc-universal``, or ``tl-universal``
for a light run). ``--program-phases`` plays the episodes with the greens of netconvert's
programs as the lights' phases (``TrainConfig.program_phases``) whatever the run trained on.
"""

from __future__ import annotations

import argparse
from dataclasses import replace
from pathlib import Path

from cvtsc_bench.baselines.cvtsc import UNIVERSAL_OF
from cvtsc_bench.cli import add_controller_options
from cvtsc_bench.demand import DENSITY_LEVELS
from cvtsc_bench.learn.config import TrainConfig
from cvtsc_bench.learn.rollout import episode_cav_rate, episode_scenario
from cvtsc_bench.learn.trainer import EVAL_SEED
from cvtsc_bench.runner import RunConfig, run

AGENT = "agent"
"""The agent's column; its controller is the run's universal one (``UNIVERSAL_OF``)."""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run", type=Path, help="a training run's folder")
    parser.add_argument("--agent", default="best.pt", help="agent file in the run's folder")
    parser.add_argument("--rule", default="", help="default: the run's rule_reference")
    parser.add_argument("--workers", type=int, default=1)
    add_controller_options(parser, "--agent-option", "an option of the universal controller")
    parser.add_argument(
        "--program-phases", action="store_true", help="lights on netconvert's program phases"
    )
    args = parser.parse_args()
    cfg = TrainConfig.from_toml(args.run / "config.toml")
    if args.program_phases:
        cfg = replace(cfg, program_phases=True)
    args.rule = args.rule or cfg.rule_reference or "courteous"
    agent_options = (("agent_file", str(args.run / args.agent)), *args.agent_option)
    rows = []
    collisions: dict[str, int] = {}
    for level, (low, high) in enumerate(DENSITY_LEVELS):
        demand = f"{low:g}-{high:g}"
        for i in range(cfg.eval_episodes):
            seed = EVAL_SEED + 1000 * level + i
            scenario, rate = episode_scenario(cfg, seed), episode_cav_rate(cfg, seed)
            means = {}
            for name, options in ((AGENT, agent_options), (args.rule, ()), ("rs", ())):
                controller = UNIVERSAL_OF[cfg.controller] if name == AGENT else name
                config = RunConfig(scenario=scenario, controller=controller, cav_rate=rate,
                                   demand=demand, episodes=1, duration=cfg.eval_duration,
                                   seed=seed, controller_options=options,
                                   workers=args.workers)  # fmt: skip
                summary = run(config, progress=False).summary
                means[name] = summary["travel_time_mean"]
                collisions[name] = collisions.get(name, 0) + summary["collisions"]
            rows.append((means[AGENT] / means[args.rule], scenario.id, rate, demand, means))
            print(f"{scenario.id} {rate:.2f} {demand}: {means}", flush=True)
    print(f"\n| net | CAV rate | demand | agent s | {args.rule} s | rs s | agent / rule |")
    print("|---|---|---|---|---|---|---|")
    for ratio, net, rate, demand, means in sorted(rows, key=lambda r: -r[0]):
        print(f"| {net} | {rate:.2f} | {demand} | {means[AGENT]:.1f} | {means[args.rule]:.1f} "
              f"| {means['rs']:.1f} | {ratio:.2f} |")  # fmt: skip
    average = {k: sum(r[4][k] for r in rows) / len(rows) for k in (AGENT, args.rule, "rs")}
    print(f"\nmean of the {len(rows)} episodes' mean travel times: agent {average[AGENT]:.1f} s, "
          f"{args.rule} {average[args.rule]:.1f} s, rs {average['rs']:.1f} s")  # fmt: skip
    print(f"collisions: agent {collisions[AGENT]}, {args.rule} {collisions[args.rule]}, "
          f"rs {collisions['rs']}")  # fmt: skip


if __name__ == "__main__":
    main()
