"""Where a universal agent loses to the courteous rule among the training mixture's nets.

Plays the agent and ``courteous`` (and road signs) on generated training nets
(``random-junction-v1`` seeds below 1 000 000, which training draws from 0-999) at one
setting, one episode each, and lists the nets worst ratio first. These nets are training
nets: what this finds may steer training, unlike the held-out study
(``universal_zero_shot.py``).

    python experiments/survey_training_nets.py --agent training/universal-s20/best.pt \\
        --seeds 0-39 --out experiments/training-nets-survey-s20.json

``--controllers rs --family random-junction-v2 --turn-pockets`` counts SUMO's own
collisions on the nets that v2 builds anew (those with turn pockets), against the same
episodes on v1 (the surveys' ``rs`` rows).
"""

from __future__ import annotations

import argparse
import json
import math
from collections.abc import Callable, Iterable
from concurrent.futures import ProcessPoolExecutor
from functools import partial
from multiprocessing import get_context
from pathlib import Path

from cvtsc_bench.cli import add_controller_options
from cvtsc_bench.generator import HELD_OUT_SEEDS, VERSION_NAMES, draw_layout
from cvtsc_bench.runner import RunConfig, run
from cvtsc_bench.scenario import get_scenario

EPISODE_SEED = 760_000
"""Each net's episode seed is this plus the net's seed (off every other study's seeds)."""
FAMILY = "random-junction-v1"
"""The version surveyed by default, the one the training mixtures have played."""
CONTROLLERS = ("rs", "courteous", "cvtsc-universal", "lookahead")
"""What a survey may play: ``--agent`` is the universal agent's file and lookahead's base
(``--agent-option`` the universal agent's options alone)."""
DEFAULT_CONTROLLERS = CONTROLLERS[:3]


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


def survey_net(
    seed: int,
    agent: Path | None,
    cav_rate: float,
    demand: str,
    duration: float,
    family: str = FAMILY,
    controllers: tuple[str, ...] = DEFAULT_CONTROLLERS,
    agent_options: tuple[tuple[str, object], ...] = (),
    lookahead_options: tuple[tuple[str, object], ...] = (),
) -> dict:
    """One net's row: each controller's mean travel time and collisions, and the agent's
    travel time over the rule's where both ran."""
    row: dict = {"net": f"{family}:{seed}"}
    for name in controllers:
        options: tuple[tuple[str, object], ...] = ()
        if name == "cvtsc-universal":
            options = (("agent_file", str(agent)), *agent_options)
        elif name == "lookahead":
            base = (("agent_file", str(agent)),) if agent is not None else ()
            options = (*base, *lookahead_options)
        config = RunConfig(scenario=get_scenario(row["net"]), controller=name, cav_rate=cav_rate,
                           demand=demand, episodes=1, duration=duration,
                           seed=EPISODE_SEED + seed, workers=1,
                           controller_options=options)  # fmt: skip
        summary = run(config, progress=False).summary
        row[name] = {"travel_time_mean": summary["travel_time_mean"],
                     "collisions": summary["collisions"]}  # fmt: skip
    if "cvtsc-universal" in row and "courteous" in row:
        mine, rule = (row[n]["travel_time_mean"] for n in ("cvtsc-universal", "courteous"))
        row["vs_courteous"] = mine / rule if rule and not math.isnan(rule) else None
    return row


def survey(agent: Path | None, seeds: list[int], cav_rate: float, demand: str, duration: float,
           workers: int, family: str = FAMILY,
           controllers: tuple[str, ...] = DEFAULT_CONTROLLERS,
           agent_options: tuple[tuple[str, object], ...] = (),
           lookahead_options: tuple[tuple[str, object], ...] = (),
           initializer: Callable[..., None] | None = None,
           initargs: tuple = ()) -> list[dict]:  # fmt: skip
    """Every net's row, in seed order whatever the number of workers (``initializer``: run
    in each worker before its first net, with ``initargs``)."""
    play = partial(survey_net, agent=agent, cav_rate=cav_rate, demand=demand, duration=duration,
                   family=family, controllers=controllers, agent_options=agent_options,
                   lookahead_options=lookahead_options)  # fmt: skip
    with ProcessPoolExecutor(workers, get_context("spawn"), initializer, initargs) as pool:
        rows = []
        for row in pool.map(play, seeds):
            rows.append(row)
            parts = (f"{name} {row[name]['travel_time_mean']:7.1f} ({row[name]['collisions']})"
                     for name in controllers)  # fmt: skip
            print(f"{row['net']:24s} {'  '.join(parts)}", flush=True)
    return rows


def print_collisions(rows: list[dict], controllers: tuple[str, ...]) -> None:
    """Each controller's collisions over the rows, and on how many nets."""
    for name in controllers:
        hit = [r for r in rows if r[name]["collisions"]]
        total = sum(r[name]["collisions"] for r in rows)
        print(f"{name}: {total} collisions on {len(hit)} of {len(rows)} nets")


def controller_list(text: str) -> tuple[str, ...]:
    """``rs,courteous,...``: some of :data:`CONTROLLERS`, in their order."""
    names = tuple(n for n in text.split(",") if n)
    unknown = sorted(set(names) - set(CONTROLLERS))
    if unknown or not names:
        raise argparse.ArgumentTypeError(f"controllers are some of {', '.join(CONTROLLERS)}")
    return tuple(n for n in CONTROLLERS if n in names)


def family_name(text: str) -> str:
    """``random-junction-vN`` of an existing version."""
    if text not in VERSION_NAMES:
        raise argparse.ArgumentTypeError(f"the family is one of {', '.join(VERSION_NAMES)}")
    return text


def select_nets(seeds: Iterable[int], turn_pockets: bool | None) -> list[int]:
    """The seeds whose layout has turn pockets (True), has none (False), or all (None)."""
    return [
        s
        for s in seeds
        if turn_pockets is None or bool(draw_layout(s).turn_pockets) == turn_pockets
    ]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--agent", type=Path, help="a token agent file (.pt)")
    parser.add_argument("--seeds", type=seed_range, default=seed_range("0-39"))
    parser.add_argument("--controllers", type=controller_list, default=DEFAULT_CONTROLLERS,
                        help=f"some of {','.join(CONTROLLERS)} (default: "
                        f"{','.join(DEFAULT_CONTROLLERS)})")  # fmt: skip
    parser.add_argument("--family", type=family_name, default=FAMILY)
    pockets = parser.add_mutually_exclusive_group()
    pockets.add_argument("--turn-pockets", action="store_true",
                         help="only the nets whose layout has turn pockets")  # fmt: skip
    pockets.add_argument("--without-turn-pockets", action="store_true",
                         help="only the nets without (the same in v1 and v2)")  # fmt: skip
    add_controller_options(parser, "--agent-option", "an option of cvtsc-universal")
    add_controller_options(parser, "--lookahead-option", "an option of lookahead, e.g. sees=zone")
    parser.add_argument("--cav-rate", type=float, default=0.5)
    parser.add_argument("--demand", default="1000-2000")
    parser.add_argument("--duration", type=float, default=1200.0)
    parser.add_argument("--workers", type=int, default=1, help="nets played side by side")
    parser.add_argument("--out", type=Path)
    args = parser.parse_args()
    if "cvtsc-universal" in args.controllers:
        if args.agent is None or not args.agent.is_file():
            parser.error(f"cvtsc-universal needs --agent FILE (no such file: {args.agent})")
    elif args.agent_option or (args.agent is not None and "lookahead" not in args.controllers):
        parser.error("--agent and --agent-option are for cvtsc-universal (--agent also for "
                     "lookahead), which --controllers leaves out")  # fmt: skip
    if args.lookahead_option and "lookahead" not in args.controllers:
        parser.error("--lookahead-option is for lookahead, which --controllers leaves out")
    pockets = True if args.turn_pockets else False if args.without_turn_pockets else None
    seeds = select_nets(args.seeds, pockets)
    rows = survey(args.agent, seeds, args.cav_rate, args.demand, args.duration, args.workers,
                  args.family, args.controllers, tuple(args.agent_option),
                  tuple(args.lookahead_option))  # fmt: skip
    ranked = sorted((r for r in rows if r.get("vs_courteous") is not None),
                    key=lambda r: -r["vs_courteous"])  # fmt: skip
    if ranked:
        print(f"\n| net | {' | '.join(args.controllers)} | agent / courteous |")
        print(f"|---|{'---|' * len(args.controllers)}---|")
        for r in ranked:
            times = " | ".join(f"{r[n]['travel_time_mean']:.1f}" for n in args.controllers)
            print(f"| {r['net']} | {times} | {r['vs_courteous']:.2f} |")
        losing = sum(r["vs_courteous"] > 1 for r in ranked)
        print(f"\nthe agent is above the rule on {losing} of {len(ranked)} nets")
    print_collisions(rows, args.controllers)
    if args.out:
        settings = {k: str(v) for k, v in vars(args).items()}
        args.out.write_text(json.dumps({"settings": settings, "results": rows}, indent=2) + "\n")


if __name__ == "__main__":
    main()
