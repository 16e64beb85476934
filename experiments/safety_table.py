"""The README's safety block: collisions, teleports and emergency brakes of every leaderboard
controller on every suite, summed from the committed rows (never written by hand).

    python experiments/safety_table.py            # rewrite the block in README.md
    python experiments/safety_table.py --check    # exit 1 if the README block is stale

A ``cav_blind`` controller's rows at the five CAV rates are one simulation relabelled, so its
counts are taken at one rate (the lowest) rather than summed five times.
"""

from __future__ import annotations

import argparse
import csv
import sys
from collections import defaultdict
from pathlib import Path

from readme_block import update_block

ROOT = Path(__file__).resolve().parents[1]
CSV = ROOT / "leaderboard" / "leaderboard.csv"
BEGIN = "<!-- safety:begin (python experiments/safety_table.py) -->"
END = "<!-- safety:end -->"
KEYS = ("collisions", "teleports", "emergency_brakes")


def totals(rows: list[dict[str, str]]) -> dict[tuple[str, str], dict[str, int]]:
    """(suite, controller) -> summed safety counts and episodes."""
    by_rate: dict[tuple[str, str], dict[str, list[dict[str, str]]]] = defaultdict(dict)
    for row in rows:
        by_rate[(row["suite"], row["name"])].setdefault(row["cav_rate"], []).append(row)
    out: dict[tuple[str, str], dict[str, int]] = {}
    for key, rates in by_rate.items():
        # identical counts at every rate: one simulation relabelled (cav_blind)
        signatures = {tuple(tuple(r[k] for k in KEYS) for r in rs) for rs in rates.values()}
        chosen = [rates[min(rates)]] if len(signatures) == 1 and len(rates) > 1 else rates.values()
        sums = dict.fromkeys((*KEYS, "episodes"), 0)
        for rate_rows in chosen:
            for row in rate_rows:
                for k in (*KEYS, "episodes"):
                    sums[k] += int(row[k])
        out[key] = sums
    return out


def block(rows: list[dict[str, str]]) -> str:
    found = totals(rows)
    suites = sorted({s for s, _ in found})
    lines = [BEGIN, "", "| suite | controller | episodes | collisions | teleports | "
             "emergency brakes |", "|---|---|---|---|---|---|"]  # fmt: skip
    for suite in suites:
        for (s, name), sums in sorted(found.items()):
            if s == suite:
                lines.append(
                    f"| {suite} | {name} | {sums['episodes']} | {sums['collisions']} | "
                    f"{sums['teleports']} | {sums['emergency_brakes']} |"
                )
    return "\n".join([*lines, "", END])


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="fail if the README is stale")
    args = parser.parse_args(argv)
    with open(CSV, newline="") as fh:
        rows = list(csv.DictReader(fh))
    return update_block(BEGIN, END, block(rows), args.check, "safety_table")


if __name__ == "__main__":
    sys.exit(main())
