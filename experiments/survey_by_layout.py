"""Where a universal agent wins and loses, by the shape of the net: training-net surveys
(``survey_training_nets.py``) grouped by each feature of the generated layouts.

    python experiments/survey_by_layout.py experiments/training-nets-survey-s20.json \\
        experiments/training-nets-survey-s20-100-299.json \\
        experiments/training-nets-survey-s20-300-599.json \\
        experiments/training-nets-survey-s20-600-999.json

Per group: its nets, the geometric means of the agent's mean travel time over the rule's and
over road signs', the rule's over road signs', and on how many nets the agent is above the
rule. These are training nets: what this finds may steer training. A held-out study
(``universal_zero_shot.py``'s ``--out``) reads the same; its hand-made nets are left out.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections import defaultdict
from pathlib import Path

from compare_surveys import AGENT, ROAD_SIGNS, RULE, geometric_mean

from cvtsc_bench.generator import JunctionLayout, draw_layout


def features(layout: JunctionLayout) -> dict[str, object]:
    """The layout's features that the groups are made of."""
    four_ways = sum(len(legs) == 2 for legs in layout.side_legs)
    share = "none" if not four_ways else "all" if four_ways == layout.junctions else "some"
    return {
        "junctions": layout.junctions,
        "four-ways": share,
        "main lanes": layout.main_lanes,
        "side lanes": layout.side_lanes,
        "crossing road has priority": layout.side_has_priority,
        "turn pockets": layout.turn_pockets > 0,
    }


def table(rows: list[dict]) -> list[str]:
    """The grouped table's lines (Markdown)."""
    groups: dict[tuple[str, object], list[tuple[float, float, float]]] = defaultdict(list)
    for row in rows:
        agent, rule, road = (row[n]["travel_time_mean"] for n in (AGENT, RULE, ROAD_SIGNS))
        layout = draw_layout(int(row["net"].rpartition(":")[2]))
        for key, value in features(layout).items():
            groups[key, value].append((agent / rule, agent / road, rule / road))
    lines = ["| feature | value | nets | agent / rule | agent / rs | rule / rs | agent above "
             "rule |", "|---|---|---|---|---|---|---|"]  # fmt: skip
    for (key, value), found in sorted(groups.items(), key=lambda kv: (kv[0][0], str(kv[0][1]))):
        means = [geometric_mean([f[i] for f in found]) for i in range(3)]
        above = sum(f[0] > 1 for f in found)
        lines.append(f"| {key} | {value} | {len(found)} | {means[0]:.3f} | {means[1]:.3f} | "
                     f"{means[2]:.3f} | {above} |")  # fmt: skip
    return lines


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("surveys", type=Path, nargs="+")
    args = parser.parse_args(argv)
    try:
        rows = [r for path in args.surveys for r in json.loads(path.read_text())["results"]]
        generated = [r for r in rows if r["net"].startswith("random-junction")]
        lines = table([r for r in generated if all(n in r for n in (AGENT, RULE, ROAD_SIGNS))])
    except (OSError, ValueError, KeyError) as exc:
        print(f"survey_by_layout: {exc}", file=sys.stderr)
        return 2
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
