"""Tune ``tl-universal``'s hysteresis (``switch_margin``) or its change budget
(``change_budget``) on training nets (issue 15: at most one phase change per 20 s on
average, without giving up travel time).

A deciding light keeps its phase while the best phase's logit beats it by less than the
margin; with a budget of C it earns one change per 20 s, saves at most C and changes only
with one saved. Each setting plays the same one-hour episode on each net: generated
junctions and grids from the training seeds (below 1 000 000), their lights run as a user's
net has them (the greens of netconvert's program, a 5 s minimum green, the junction
clearance), as the held-out light studies run them. The nets are training nets, so the
chosen setting is then judged on held-out nets by ``lights_zero_shot.py --agent-option
switch_margin=M`` (or ``change_budget=C``).

    python experiments/light_switch_margin.py --margins 0,0.5,1,2,4 --junctions 0-7 \\
        --grids 0-7 --workers 2 --out experiments/light-switch-margin-training.json
    python experiments/light_switch_margin.py --margins 0 --change-budgets 3,10,30 ...
    python experiments/light_switch_margin.py --margins 0 --change-budgets 10 \
        --change-budget-starts 1,3 ...   # each budget also started with changes saved

The table gives, per setting (margin, budget, changes saved at the start), the geometric
mean of each net's travel time over that of margin 0 with no budget (the bare policy), the
mean and the largest phase changes per 20 s and junction, and the collisions.
"""

from __future__ import annotations

import argparse
import json
import sys
from concurrent.futures import ProcessPoolExecutor
from multiprocessing import get_context
from pathlib import Path

from compare_surveys import geometric_mean
from phase_usage import as_users_net, changes_per, phase_usage
from survey_training_nets import seed_range

from cvtsc_bench.controllers import load_controller
from cvtsc_bench.scenario import get_scenario

HERE = Path(__file__).resolve().parent
EPISODE_SEED = 760_000
"""Each net's episode seed is this plus the net's seed (the training-net surveys' seeds)."""
JUNCTIONS = "random-junction-v1"
"""The generated junctions' version, as the held-out light studies pin it."""
GRIDS = "random-grid-v0"


def training_seeds(text: str) -> list[int]:
    """``A-B`` of training seeds (``survey_training_nets.seed_range``); an empty string is
    none (e.g. ``--grids ""``: junctions alone)."""
    return list(seed_range(text)) if text else []


def numbers(text: str, what: str, example: str) -> list[float]:
    """Comma-separated numbers of an option, or one line saying what they look like."""
    try:
        return [float(x) for x in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"{what} look like {example}, got {text!r}") from None


def margins(text: str) -> list[float]:
    values = numbers(text, "margins", "0,0.5,1")
    if any(v < 0 for v in values):
        raise argparse.ArgumentTypeError("a margin is at least 0 (0: no hysteresis)")
    return values


def change_budgets(text: str) -> list[float]:
    values = numbers(text, "budgets", "3,10,30")
    if any(v != 0 and v < 1 for v in values):
        raise argparse.ArgumentTypeError("a change budget is at least 1 (0: none)")
    return values


def budget_starts(text: str) -> list[float]:
    values = numbers(text, "starts", "0,1,3")
    if any(v < 0 for v in values):
        raise argparse.ArgumentTypeError("the changes saved at the start are at least 0")
    return values


def play(task: tuple[str, int, float, float, float, float, str, float, str | None]) -> dict:
    """One net at one margin (held for ``margin_for`` s of a choice; 0: always), change
    budget and changes saved at the start: the episode's travel time, throughput,
    collisions and phase changes per 20 s."""
    net, net_seed, margin, margin_for, budget, start, demand, duration, agent = task
    scenario = as_users_net(get_scenario(net))
    options = {"switch_margin": margin, "switch_margin_for": margin_for, "change_budget": budget,
               "change_budget_start": start,
               **({"agent_file": agent} if agent else {})}  # fmt: skip
    controller = load_controller("tl-universal", **options)
    usage, summary = phase_usage(scenario, controller, demand, EPISODE_SEED + net_seed, duration)
    return {
        "net": net,
        "margin": margin,
        "change_budget": budget,
        "change_budget_start": start,
        "travel_time_mean": summary["travel_time_mean"],
        "throughput": summary["throughput"],
        "collisions": summary["collisions"],
        "changes_per_20s": changes_per(usage, duration),
    }


def summarise(rows: list[dict]) -> list[dict]:
    """Per (margin, budget, start): the geometric mean of travel time over margin 0's
    without a budget, phase changes, collisions."""

    def setting(row: dict) -> tuple[float, float, float]:
        return row["margin"], row.get("change_budget", 0), row.get("change_budget_start", 0)

    base = {r["net"]: r["travel_time_mean"] for r in rows if setting(r) == (0, 0, 0)}
    out = []
    for margin, budget, start in sorted({setting(r) for r in rows}):
        mine = [r for r in rows if setting(r) == (margin, budget, start)]
        ratios = [r["travel_time_mean"] / base[r["net"]] for r in mine if r["net"] in base]
        changes = [r["changes_per_20s"] for r in mine]
        out.append({
            "margin": margin,
            "change_budget": budget,
            "change_budget_start": start,
            "time_vs_margin_0": geometric_mean(ratios) if ratios else None,
            "changes_mean": sum(changes) / len(changes),
            "changes_max": max(changes),
            "nets_over_one_change": sum(c > 1.0 for c in changes),
            "collisions": sum(r["collisions"] for r in mine),
        })  # fmt: skip
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--margins", type=margins, default=margins("0,0.5,1,2"))
    parser.add_argument("--junctions", type=training_seeds, default=training_seeds("0-7"))
    parser.add_argument("--grids", type=training_seeds, default=training_seeds("0-7"))
    parser.add_argument(
        "--margin-for",
        type=float,
        default=0.0,
        help="s of a choice the margin protects (switch_margin_for; 0: always)",
    )
    parser.add_argument(
        "--change-budgets",
        type=change_budgets,
        default=[0.0],
        help="change budgets to try beside the margins (change_budget; 0: none)",
    )
    parser.add_argument(
        "--change-budget-starts",
        type=budget_starts,
        default=[0.0],
        help="changes saved at the start to try with each budget (change_budget_start)",
    )
    parser.add_argument("--agent", help="a light agent file (default: the shipped tl-universal)")
    parser.add_argument("--demand", default="1000-2000")
    parser.add_argument("--duration", type=float, default=3600.0)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args(argv)
    if 0.0 not in args.margins:
        args.margins.insert(0, 0.0)  # no hysteresis: what every ratio is taken over
    if 0 not in args.change_budgets:
        args.change_budgets.insert(0, 0.0)
    if args.agent and not Path(args.agent).is_file():
        print(f"light_switch_margin: no agent file {args.agent}", file=sys.stderr)
        return 2
    nets = [(f"{JUNCTIONS}:{s}", s) for s in args.junctions]
    nets += [(f"{GRIDS}:{s}", s) for s in args.grids]
    if args.margin_for < 0:
        print("light_switch_margin: --margin-for is in s, at least 0", file=sys.stderr)
        return 2
    if any(s > b for s in args.change_budget_starts for b in args.change_budgets if b):
        print("light_switch_margin: a budget's start is at most the budget", file=sys.stderr)
        return 2
    tried = [(m, 0.0, 0.0) for m in args.margins]
    tried += [(0.0, b, s) for b in args.change_budgets if b for s in args.change_budget_starts]
    tasks = [(net, seed, m, args.margin_for, c, s, args.demand, args.duration, args.agent)
             for net, seed in nets for m, c, s in tried]  # fmt: skip
    with ProcessPoolExecutor(args.workers, mp_context=get_context("spawn")) as pool:
        rows = []
        for row in pool.map(play, tasks):
            rows.append(row)
            print(f"{row['net']:24s} margin {row['margin']:4g} budget {row['change_budget']:g}"
                  f" start {row['change_budget_start']:g}"
                  f"  {row['travel_time_mean']:7.1f} s"
                  f"  {row['changes_per_20s']:.2f} changes per 20 s  "
                  f"collisions {row['collisions']}", flush=True)  # fmt: skip
    summary = summarise(rows)
    settings = {k: str(v) if isinstance(v, Path) else v for k, v in vars(args).items()}
    args.out.write_text(json.dumps({"settings": settings, "rows": rows, "summary": summary},
                                   indent=1) + "\n")  # fmt: skip
    print("\n| margin | change budget | saved at the start | travel time / margin 0 (geometric "
          "mean) | changes per 20 s, mean | max | nets above 1 | collisions |\n"
          "|---|---|---|---|---|---|---|---|")  # fmt: skip
    for s in summary:
        budget = f"{s['change_budget']:g}" if s["change_budget"] else "-"
        start = f"{s['change_budget_start']:g}" if s["change_budget"] else "-"
        print(
            f"| {s['margin']:g} | {budget} | {start} | {s['time_vs_margin_0']:.3f} | "
            f"{s['changes_mean']:.2f} | {s['changes_max']:.2f} | {s['nets_over_one_change']} | "
            f"{s['collisions']} |"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
