"""Which of issue 14's zero-shot bounds a held-out net leaves room for: its free-flow floor.

Courtesy only ever halts vehicles, so no controller brings a net's mean travel time below
what its vehicles take when they drive almost alone. This script measures that floor as road
signs' mean travel time at a light demand (``--light``, 60 v/h by default: about one vehicle
a minute over the whole net) with the study's CAV rate, episodes, duration and seeds, and
sets it beside each bound of the study: 0.4x road signs' and 0.8x the rule's time at the
study's demand. A bound below the floor cannot be met on that net by any controller.

    python experiments/target_floor.py experiments/universal-zero-shot-s20-v3-fresh13.json \\
        experiments/universal-zero-shot-s20-v3-fresh14.json --out experiments/target-floor.json
    python experiments/target_floor.py --table experiments/target-floor.json

The study files are ``universal_zero_shot.py``'s ``--out``; their nets are rebuilt from their
settings, and a net in several files (the hand-made ones) runs once; rows of a net this
package now builds in another version (the hand-made nets of blocks played under older users'
nets versions) are left out, with a line saying so.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from universal_zero_shot import (
    RULE_BOUND,
    SEED,
    SIGNS_BOUND,
    agent_of,
    held_out_scenarios,
    net_label,
)

from cvtsc_bench.runner import RunConfig, run

HERE = Path(__file__).resolve().parent
LIGHT_DEMAND = 60.0
"""v/h over the whole net: light enough that vehicles rarely meet."""


def study_nets(paths: list[Path]) -> tuple[list, dict[str, dict], dict[str, str]]:
    """The studies' scenarios (each net once), their rows by net id, and their settings."""
    scenarios: dict[str, object] = {}
    rows: dict[str, dict] = {}
    settings: dict[str, str] = {}
    for path in paths:
        study = json.loads(path.read_text())
        mine = study["settings"]
        for key in ("episodes", "duration", "cav_rate"):
            if settings.setdefault(key, mine[key]) != mine[key]:
                raise ValueError(f"{path}: its {key} is {mine[key]}, the first study's "
                                 f"{settings[key]}")  # fmt: skip
        nets = held_out_scenarios(int(mine["generated"]), int(mine.get("grids", 0)),
                                  mine["family"], int(mine.get("first", 0)))  # fmt: skip
        mine_rows = {row["net"]: row for row in study["results"]}
        for scenario in nets:
            if scenario.id in mine_rows:
                scenarios.setdefault(scenario.id, scenario)
        older = sorted(set(mine_rows) - {n.id for n in nets})
        if older:  # the hand-made nets of an older users' nets version
            print(f"{path}: skipped {', '.join(older)}: this package builds another version",
                  file=sys.stderr)  # fmt: skip
        rows.update(mine_rows)
    return list(scenarios.values()), rows, settings


def floor_rows(paths: list[Path], light: float, workers: int) -> list[dict]:
    """Per net: its floor, the study's road signs, rule and agent, and both bounds."""
    scenarios, rows, settings = study_nets(paths)
    found = []
    for scenario in scenarios:
        config = RunConfig(scenario=scenario, controller="rs", demand=f"{light:g}-{light:g}",
                           cav_rate=float(settings["cav_rate"]),
                           episodes=int(settings["episodes"]),
                           duration=float(settings["duration"]), seed=SEED,
                           workers=workers)  # fmt: skip
        floor = float(run(config, progress=False).summary["travel_time_mean"])
        row = rows[scenario.id]
        signs, rule = (row[n]["travel_time_mean"] for n in ("rs", "courteous"))
        found.append({
            "net": scenario.id, "floor": floor, "rs": signs, "courteous": rule,
            "agent": row[agent_of(row)]["travel_time_mean"],
            "signs_bound": SIGNS_BOUND * signs, "rule_bound": RULE_BOUND * rule,
        })  # fmt: skip
        print(f"{scenario.id:28s} floor {floor:6.1f}  0.4x rs {SIGNS_BOUND * signs:6.1f}  "
              f"0.8x rule {RULE_BOUND * rule:6.1f}", flush=True)  # fmt: skip
    return found


def table_lines(rows: list[dict]) -> list[str]:
    """The Markdown table, then how many nets leave room for each bound."""
    lines = ["| net | floor s | 0.4x rs s | 0.8x rule s | agent s | room for the rs bound | "
             "for the rule bound |", "|---|---|---|---|---|---|---|"]  # fmt: skip
    for r in rows:
        signs_room, rule_room = r["signs_bound"] > r["floor"], r["rule_bound"] > r["floor"]
        room = " | ".join("yes" if ok else "no" for ok in (signs_room, rule_room))
        lines.append(f"| {net_label(r['net'])} | {r['floor']:.1f} | {r['signs_bound']:.1f} | "
                     f"{r['rule_bound']:.1f} | {r['agent']:.1f} | {room} |")  # fmt: skip
    signs = sum(r["signs_bound"] > r["floor"] for r in rows)
    room = [r for r in rows if min(r["signs_bound"], r["rule_bound"]) > r["floor"]]
    met = sum(r["agent"] <= min(r["signs_bound"], r["rule_bound"]) for r in room)
    rule_missed = sum(r["agent"] > r["rule_bound"] for r in room)
    signs_missed = sum(r["agent"] > r["signs_bound"] for r in room)
    lines.append("")
    lines.append(f"{len(rows)} nets: room above the floor for 0.4x road signs on {signs}, "
                 f"for both bounds on {len(room)}; of those the agent meets both on {met}, "
                 f"misses the rule's bound on {rule_missed} and road signs' on "
                 f"{signs_missed}")  # fmt: skip
    return lines


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("studies", type=Path, nargs="*")
    parser.add_argument("--light", type=float, default=LIGHT_DEMAND,
                        help="v/h of the light demand that measures the floor")  # fmt: skip
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", type=Path, default=HERE / "target-floor.json")
    parser.add_argument("--table", type=Path, help="print a saved run's table; simulate nothing")
    args = parser.parse_args(argv)
    try:
        if args.table is not None:
            rows = json.loads(args.table.read_text())["results"]
        elif not args.studies:
            parser.error("give the held-out studies (or --table FILE)")
        else:
            if args.light <= 0:
                raise ValueError("--light is a flow in v/h above 0")
            rows = floor_rows(args.studies, args.light, args.workers)
            settings = {"studies": [str(p) for p in args.studies], "light": args.light}
            args.out.write_text(json.dumps({"settings": settings, "results": rows}, indent=2)
                                + "\n")  # fmt: skip
    except (OSError, ValueError, KeyError) as exc:
        print(f"target_floor: {exc}", file=sys.stderr)
        return 2
    print("\n".join(table_lines(rows)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
