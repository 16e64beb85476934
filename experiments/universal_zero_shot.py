"""Zero-shot results of a layout-free agent on nets no training or tuning saw (issue 14).

The held-out nets: ``random-junction`` seeds 1 000 000 and up (training draws seeds 0-999;
with ``--grids N``, ``random-grid-v0`` seeds the same way) and the hand-made nets in
``experiments/nets/`` (a four-way with a two-lane main road; a four-way and a skewed T 260 m
apart). Each net runs road signs, the ``courteous`` rule and the
agent on the same one-hour episodes (50 % CAVs, 1000-2000 v/h, seeds 700000+), and the table
gives mean travel time over all vehicles, throughput and collisions, with the agent's ratios
to the rule and to road signs (the issue's targets: <= 0.8x and <= 0.4x).

    python experiments/universal_zero_shot.py --agent training/universal-s2/best.pt
    python experiments/universal_zero_shot.py --agent A.pt --generated 3 --episodes 2 \
        --duration 1200
    python experiments/universal_zero_shot.py --agent A.pt --generated 4 --episodes 2 \
        --agent-option max_hold=30 --baselines experiments/universal-zero-shot-s11.json

``--baselines FILE`` takes road signs' and the rule's rows from an earlier run of the same
settings (episodes, duration, demand, CAV rate) instead of simulating them again.
``--table FILE`` simulates nothing: it prints a saved run's results as a Markdown table with
the counts the targets ask for (the README's tables come from it); with ``--readme`` it
writes that table into the README's held-out block, and ``--check`` fails when the block is
stale (a test runs it on the shipped policy's study).

Results go to ``experiments/universal-zero-shot.json`` (``--out``), one entry per net and
controller, with the command's settings.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
from readme_block import update_block

from cvtsc_bench.cli import add_controller_options
from cvtsc_bench.errors import CvtscError
from cvtsc_bench.generator import HELD_OUT_SEEDS, VERSION_NAMES
from cvtsc_bench.learn.policy import resolve_agent_path
from cvtsc_bench.runner import RunConfig, run
from cvtsc_bench.scenario import custom_scenario, get_scenario, with_overrides

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
README_BEGIN = "<!-- held-out:begin"
README_END = "<!-- held-out:end -->"
HAND_MADE = ("four-way-2lane", "pair-skewed")
SEED = 700_000
AGENT = "cvtsc-universal"
"""The controller under test by default (``--controller``); rows name it by its name."""
BASELINES = ("rs", "courteous")


def agent_of(row: dict) -> str:
    """The name of the controller under test in a results row."""
    (name,) = (k for k, v in row.items() if isinstance(v, dict) and k not in BASELINES)
    return name


def ratios(row: dict) -> dict[str, float]:
    """The agent's mean travel time over the rule's and over road signs' (by name)."""
    agent = row[agent_of(row)]["travel_time_mean"]
    return {"vs_courteous": agent / row["courteous"]["travel_time_mean"],
            "vs_rs": agent / row["rs"]["travel_time_mean"]}  # fmt: skip


HELD_OUT_FAMILY = "random-junction-v1"
"""The generated nets' version by default (``--family``), pinned so that earlier runs' rows
stay comparable (and reusable with ``--baselines``); v2 changes only nets with turn
pockets, which the first ten held-out seeds have none of."""


def held_out_scenarios(
    generated: int, grids: int = 0, family: str = HELD_OUT_FAMILY, first: int = 0
) -> list:
    """The held-out nets, every one with the courtesy clearance (users' nets and
    random-junction-v1 have it; set here too, so that the studies run on v0, which has not,
    read the same). ``first``: the generated nets start that many seeds into the held-out
    range."""
    seeds = range(HELD_OUT_SEEDS + first, HELD_OUT_SEEDS + first + generated)
    nets = [get_scenario(f"{family}:{seed}") for seed in seeds]
    nets += [get_scenario(f"random-grid:{HELD_OUT_SEEDS + k}") for k in range(grids)]
    nets += [custom_scenario(HERE / "nets" / f"{name}.net.xml") for name in HAND_MADE]
    return [with_overrides(net, courtesy_clearance=True) for net in nets]


SAME_SETTINGS = ("episodes", "duration", "demand", "cav_rate")
"""What an earlier run must share for its rule rows to be reused (``--baselines``)."""


def reusable_rows(path: Path, args: argparse.Namespace) -> dict[str, dict]:
    """Net id -> the earlier run's row, once its settings are checked to match."""
    try:
        earlier = json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        raise SystemExit(f"--baselines {path}: cannot read it ({exc})") from None
    for key in SAME_SETTINGS:
        theirs, ours = earlier["settings"].get(key), str(getattr(args, key))
        if theirs != ours:
            raise SystemExit(f"--baselines {path}: its {key} is {theirs}, this run's {ours}")
    return {row["net"]: row for row in earlier["results"]}


NET_NAMES = {"custom:four-way-2lane": "four-way, two-lane main road",
             "custom:pair-skewed": "four-way and skewed T, 260 m apart"}  # fmt: skip
"""The hand-made nets' table names, by scenario id without its version."""
RULE_BOUND, SIGNS_BOUND = 0.8, 0.4
"""The issue's zero-shot targets: at most this times the rule's and road signs' travel time."""


def net_label(net_id: str) -> str:
    """A results row's net as a table names it."""
    unversioned = net_id.rsplit("-v", 1)[0]
    if unversioned in NET_NAMES:
        return NET_NAMES[unversioned]
    family, _, seed = net_id.partition(":")
    return f"{family.rsplit('-v', 1)[0].replace('-', ' ')} {seed}"


def table_text(path: Path) -> str:
    """A saved run's rows as Markdown, then the counts of nets meeting each bound."""
    try:
        results = json.loads(path.read_text())["results"]
    except (OSError, ValueError, KeyError) as exc:
        raise SystemExit(f"--table {path}: cannot read its results ({exc})") from None
    lines = ["| net | rs s | courteous s | agent s | / courteous | / rs "
             "| collisions rs / rule / agent |", "|---|---|---|---|---|---|---|"]  # fmt: skip
    for row in results:
        names = (*BASELINES, agent_of(row))
        times = [row[c]["travel_time_mean"] for c in names]
        crashes = " / ".join(str(row[c]["collisions"]) for c in names)
        rule, signs = row["vs_courteous"], row["vs_rs"]
        lines.append(f"| {net_label(row['net'])} | {times[0]:.1f} | {times[1]:.1f} | "
                     f"{times[2]:.1f} | {_bold(rule, RULE_BOUND)} | {_bold(signs, SIGNS_BOUND)} "
                     f"| {crashes} |")  # fmt: skip
    n = len(results)
    rule_ok = sum(r["vs_courteous"] <= RULE_BOUND for r in results)
    signs_ok = sum(r["vs_rs"] <= SIGNS_BOUND for r in results)
    both = sum(r["vs_courteous"] <= RULE_BOUND and r["vs_rs"] <= SIGNS_BOUND for r in results)
    geo = float(np.exp(np.mean([np.log(r["vs_courteous"]) for r in results])))
    crashes = sum(r[agent_of(r)]["collisions"] for r in results)
    lines.append(f"\n{n} nets: at most {RULE_BOUND}x the rule on {rule_ok}, at most "
                 f"{SIGNS_BOUND}x road signs on {signs_ok}, both on {both}; geometric mean of "
                 f"the ratios to the rule {geo:.2f}; agent collisions {crashes}")  # fmt: skip
    return "\n".join(lines) + "\n"


def readme_table(path: Path, check: bool) -> int:
    """Write (or with ``check``, verify) the README's held-out block from a saved run."""
    try:
        shown = path.resolve().relative_to(ROOT)
    except ValueError:
        shown = path
    command = f"python experiments/universal_zero_shot.py --table {shown} --readme"
    content = f"{README_BEGIN} ({command}) -->\n\n{table_text(path)}\n{README_END}"
    return update_block(README_BEGIN, README_END, content, check, "universal_zero_shot", command)


def _bold(ratio: float, bound: float) -> str:
    return f"**{ratio:.2f}**" if ratio <= bound else f"{ratio:.2f}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--agent", help="a layout-free agent file (.pt)")
    parser.add_argument("--controller", default=AGENT,
                        help="the controller under test, given --agent as its agent_file "
                        "(default cvtsc-universal; lookahead plans on top of it)")  # fmt: skip
    parser.add_argument("--table", type=Path, help="print a saved run's results; simulate nothing")
    parser.add_argument("--readme", action="store_true",
                        help="with --table: write it into the README's held-out block")  # fmt: skip
    parser.add_argument("--check", action="store_true",
                        help="with --table: exit 1 if the README's block is stale")  # fmt: skip
    parser.add_argument("--generated", type=int, default=10, help="held-out generated nets")
    parser.add_argument("--first", type=int, default=0,
                        help="skip this many held-out seeds (10: nets 1000010 on, which no "
                        "study before 2026-12-22 played)")  # fmt: skip
    parser.add_argument("--grids", type=int, default=0, help="held-out generated grids")
    parser.add_argument("--family", default=HELD_OUT_FAMILY, choices=VERSION_NAMES,
                        help="the generated nets' version")  # fmt: skip
    parser.add_argument("--episodes", type=int, default=5)
    parser.add_argument("--duration", type=float, default=3600.0)
    parser.add_argument("--demand", default="1000-2000")
    parser.add_argument("--cav-rate", type=float, default=0.5)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", type=Path, default=HERE / "universal-zero-shot.json")
    add_controller_options(parser, "--agent-option", "an option of the universal controller")
    parser.add_argument(
        "--baselines",
        type=Path,
        help="a JSON of an earlier run: its rs and courteous rows are reused",
    )
    args = parser.parse_args()
    if args.readme or args.check:
        if args.table is None:
            parser.error("--readme and --check need --table FILE")
        raise SystemExit(readme_table(args.table, args.check))
    if args.table is not None:
        print(table_text(args.table), end="")
        return
    if args.agent is None:
        parser.error("give --agent FILE (or --table FILE to print a saved run)")
    try:
        resolve_agent_path(args.agent)
    except CvtscError as exc:
        raise SystemExit(f"--agent: {exc}") from None
    agent = args.controller
    controllers = {
        "rs": (),
        "courteous": (),
        agent: (("agent_file", args.agent), *args.agent_option),
    }
    reused = reusable_rows(args.baselines, args) if args.baselines else {}
    results = []
    for scenario in held_out_scenarios(args.generated, args.grids, args.family, args.first):
        row = {"net": scenario.id}
        for name, options in controllers.items():
            if name != agent and scenario.id in reused:
                row[name] = reused[scenario.id][name]
                continue
            config = RunConfig(scenario=scenario, controller=name, cav_rate=args.cav_rate,
                               demand=args.demand, episodes=args.episodes,
                               duration=args.duration, seed=SEED, workers=args.workers,
                               controller_options=options)  # fmt: skip
            summary = run(config, progress=False).summary
            row[name] = {k: summary[k] for k in ("travel_time_mean", "throughput", "collisions")}
        row.update(ratios(row))
        signs, rule, tested = (row[c]["travel_time_mean"] for c in (*BASELINES, agent))
        results.append(row)
        print(f"{scenario.id:28s} rs {signs:7.1f}  courteous {rule:7.1f}  agent {tested:7.1f}  "
              f"x{row['vs_courteous']:.2f} of the rule, x{row['vs_rs']:.2f} of road signs  "
              f"collisions {row[agent]['collisions']}", flush=True)  # fmt: skip
    payload = {"settings": {k: str(v) for k, v in vars(args).items()}, "results": results}
    args.out.write_text(json.dumps(payload, indent=2) + "\n")


if __name__ == "__main__":
    main()
