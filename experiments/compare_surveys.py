"""Compare a training-net survey with earlier ones on the same episodes (same nets, seeds and
settings): per controller, the geometric mean of its travel time over the earlier one's, the
nets more than 20 % slower and faster, its collisions on both sides, and for the agent its
ratios to the earlier rule and road signs.

    python experiments/compare_surveys.py \\
        experiments/training-nets-survey-s20-serve-after-45.json \\
        --before experiments/training-nets-survey-s20.json

``--before`` takes several files (the four s20 surveys cover nets 0-999 between them); a net
in the new survey and none of them is an error. Controllers missing on either side are left
out. The new side takes several files too, and held-out studies (``universal_zero_shot.py``'s
``--out``) read the same way; a net in several files (the hand-made nets of every block)
counts once, from the last:

    python experiments/compare_surveys.py \\
        experiments/universal-zero-shot-s37-v3-fresh1{3,4,5}.json \\
        --before experiments/universal-zero-shot-s20-v3-fresh1{3,4,5}.json

``--agent NAME`` compares another controller as the agent on the new side (e.g. ``lookahead``,
a planner on top of the policy) with ``--before-agent NAME`` on the earlier side (both
``cvtsc-universal`` unless given); its line is then named ``NAME``.

The agent's line gives a 90 % interval of its geometric-mean ratio, resampling the nets
(bootstrap, seeded): with two episodes per net, a move inside it is within what the nets'
draw swings.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

AGENT, RULE, ROAD_SIGNS = "cvtsc-universal", "courteous", "rs"
BOOTSTRAP_DRAWS = 2000
MOVED = 1.2
"""A net counts as slower (faster) when its time is over this times (under 1 / this) the
earlier."""


def rows_by_net(paths: list[Path], by_seed: bool = False) -> dict[str, dict]:
    """Every survey row of ``paths`` by its net id, or with ``by_seed`` by the id's seed
    alone (another version of the family; a later file wins)."""
    found: dict[str, dict] = {}
    for path in paths:
        for row in json.loads(path.read_text())["results"]:
            found[net_key(row["net"], by_seed)] = row
    return found


def net_key(net: str, by_seed: bool) -> str:
    return net.rpartition(":")[2] if by_seed else net


def geometric_mean(values: list[float]) -> float:
    return math.exp(sum(math.log(v) for v in values) / len(values)) if values else math.nan


def time_of(row: dict, name: str) -> float:
    return float(row[name]["travel_time_mean"])


def bootstrap_interval(ratios: list[float], draws: int = BOOTSTRAP_DRAWS) -> tuple[float, float]:
    """The 5th and 95th percentiles of the geometric mean of ``ratios`` resampled with
    replacement (numpy's generator, seed 0)."""
    logs = np.log(np.asarray(ratios, dtype=float))
    picks = np.random.default_rng(0).integers(len(logs), size=(draws, len(logs)))
    means = np.exp(logs[picks].mean(axis=1))
    return float(np.quantile(means, 0.05)), float(np.quantile(means, 0.95))


def renamed(rows: list[dict], name: str) -> list[dict]:
    """``rows`` with controller ``name``'s figures under :data:`AGENT` (the agent compared);
    unchanged when ``name`` is the agent already."""
    if name == AGENT:
        return rows
    missing = [r["net"] for r in rows if name not in r]
    if missing:
        raise ValueError(f"no {name} row for {', '.join(missing[:5])}")
    return [{**{k: v for k, v in r.items() if k != AGENT}, AGENT: r[name]} for r in rows]


def compare(
    after: list[dict], before: dict[str, dict], by_seed: bool = False, label: str = AGENT
) -> list[str]:
    """The comparison's lines; ``label`` names the agent's."""
    missing = [r["net"] for r in after if net_key(r["net"], by_seed) not in before]
    if missing:
        raise ValueError(f"no earlier row for {', '.join(missing[:5])}")
    pairs = [(r, before[net_key(r["net"], by_seed)]) for r in after]
    names = [n for n in (ROAD_SIGNS, RULE, AGENT) if all(n in a and n in b for a, b in pairs)]
    lines = [f"{len(pairs)} nets"]
    for name in names:
        ratios = [time_of(a, name) / time_of(b, name) for a, b in pairs]
        ratio = geometric_mean(ratios)
        slower, faster = sum(r > MOVED for r in ratios), sum(r < 1 / MOVED for r in ratios)
        hits = (sum(r[name]["collisions"] for r, _ in pairs),
                sum(r[name]["collisions"] for _, r in pairs))  # fmt: skip
        nets = (sum(bool(r[name]["collisions"]) for r, _ in pairs),
                sum(bool(r[name]["collisions"]) for _, r in pairs))  # fmt: skip
        interval = ""
        if name == AGENT and len(ratios) > 1:
            low, high = bootstrap_interval(ratios)
            interval = f" (90 % over nets: {low:.3f}-{high:.3f})"
        shown = label if name == AGENT else name
        lines.append(f"{shown}: travel time {ratio:.3f}x the earlier (geometric mean){interval}, "
                     f"{MOVED:g}x slower on {slower} nets and faster on {faster}; "
                     f"collisions {hits[0]} on {nets[0]} nets "
                     f"(earlier {hits[1]} on {nets[1]})")  # fmt: skip
    if AGENT in names and all(RULE in b and ROAD_SIGNS in b for _, b in pairs):
        rule = [time_of(b, RULE) for _, b in pairs]
        road = [time_of(b, ROAD_SIGNS) for _, b in pairs]
        for label, side in (("now", 0), ("earlier", 1)):
            agent = [time_of(p[side], AGENT) for p in pairs]
            trio = list(zip(agent, rule, road, strict=True))
            ratio = geometric_mean([a / r for a, r, _ in trio])
            above = sum(a > r for a, r, _ in trio)
            both = sum(a <= 0.8 * r and a <= 0.4 * s for a, r, s in trio)
            lines.append(f"agent {label}: {ratio:.3f}x the earlier rule (geometric mean), "
                         f"above it on {above}, at most 0.8x it and 0.4x road signs on "
                         f"{both}")  # fmt: skip
    return lines


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("survey", type=Path, nargs="+")
    parser.add_argument("--before", type=Path, nargs="+", required=True)
    parser.add_argument("--by-seed", action="store_true",
                        help="pair nets by seed alone (surveys of two versions)")  # fmt: skip
    parser.add_argument(
        "--agent", default=AGENT, help=f"the new side's controller compared as the agent ({AGENT})"
    )
    parser.add_argument(
        "--before-agent",
        default=AGENT,
        help=f"the earlier side's controller compared with it ({AGENT})",
    )
    args = parser.parse_args(argv)
    try:
        after = renamed(list(rows_by_net(args.survey).values()), args.agent)
        earlier = rows_by_net(args.before, args.by_seed)
        earlier = dict(zip(earlier, renamed(list(earlier.values()), args.before_agent),
                           strict=True))  # fmt: skip
        lines = compare(after, earlier, args.by_seed, args.agent)
    except (OSError, ValueError, KeyError) as exc:
        print(f"compare_surveys: {exc}", file=sys.stderr)
        return 2
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
