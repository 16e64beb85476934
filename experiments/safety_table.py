"""The README's safety block: collisions, teleports and emergency brakes of every leaderboard
controller on every suite, summed from the committed rows, and every episode with a collision
read from the committed evidence (never written by hand).

    python experiments/safety_table.py            # rewrite the block in README.md
    python experiments/safety_table.py --check    # exit 1 if the README block is stale

A ``cav_blind`` controller's rows at the suite's CAV rates are one simulation relabelled, so
its counts are taken at one rate (the lowest) rather than summed once per rate.
"""

from __future__ import annotations

import argparse
import csv
import gzip
import json
import sys
from collections import defaultdict
from pathlib import Path

from readme_block import update_block

from cvtsc_bench.controllers import load_controller

ROOT = Path(__file__).resolve().parents[1]
CSV = ROOT / "leaderboard" / "leaderboard.csv"
BEGIN = "<!-- safety:begin (python experiments/safety_table.py) -->"
END = "<!-- safety:end -->"
KEYS = ("collisions", "teleports", "emergency_brakes")


def totals(rows: list[dict[str, str]]) -> dict[tuple[str, str], dict[str, int]]:
    """(suite, controller) -> summed safety counts and episodes."""
    by_rate: dict[tuple[str, str], dict[str, list[dict[str, str]]]] = defaultdict(dict)
    controller_of: dict[tuple[str, str], str] = {}
    for row in rows:
        key = (row["suite"], row["name"])
        by_rate[key].setdefault(row["cav_rate"], []).append(row)
        controller_of[key] = row["controller"]
    blind = {spec: bool(getattr(load_controller(spec), "cav_blind", False))
             for spec in set(controller_of.values())}  # fmt: skip
    out: dict[tuple[str, str], dict[str, int]] = {}
    for key, rates in by_rate.items():
        # a cav_blind controller's rates are one simulation relabelled: counted once
        chosen = [rates[min(rates)]] if blind[controller_of[key]] else rates.values()
        sums = dict.fromkeys((*KEYS, "episodes"), 0)
        for rate_rows in chosen:
            for row in rate_rows:
                for k in (*KEYS, "episodes"):
                    sums[k] += int(row[k])
        out[key] = sums
    return out


def collided_episodes() -> list[dict]:
    """Every evaluated episode with a collision: suite, controller, demand, episode, seed and
    the CAV rates it was scored at (a cav_blind controller's one simulation, several rates)."""
    found: dict[tuple, dict] = {}
    for path in sorted((ROOT / "leaderboard" / "results").glob("*/*/episodes.jsonl.gz")):
        with gzip.open(path, "rt") as fh:
            for line in fh:
                record = json.loads(line)
                job, count = record["job"], record["evidence"]["safety"].get("collisions", 0)
                if not count:
                    continue
                key = (job["suite_id"], path.parent.name, job["demand"], job["index"],
                       job["seed"], count, job["scenario"], job["duration"])  # fmt: skip
                found.setdefault(key, {"rates": []})["rates"].append(job["cav_rate"])
    return [
        {"suite": k[0], "controller": k[1], "demand": k[2], "episode": k[3], "seed": k[4],
         "collisions": k[5], "scenario": k[6], "duration": k[7], "rates": sorted(v["rates"])}
        for k, v in sorted(found.items(), key=lambda kv: (kv[0][0], kv[0][1], kv[0][4]))
    ]  # fmt: skip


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
    collided = collided_episodes()
    if collided:
        lines += ["", "Episodes with a collision, from the committed evidence:", "",
                  "| suite | controller | demand | episode | collisions | CAV rates | rerun |",
                  "|---|---|---|---|---|---|---|"]  # fmt: skip
        for c in collided:
            rates = ", ".join(f"{100 * r:.0f} %" for r in c["rates"])
            rerun = (
                f"`cvtsc-bench run --scenario {c['scenario']} --controller "
                f"{c['controller']} --demand {c['demand']} --cav-rate {c['rates'][0]:g} "
                f"--seed {c['seed']} --episodes 1 --duration {c['duration']:g}`"
            )
            lines.append(f"| {c['suite']} | {c['controller']} | {c['demand']} | {c['episode']} "
                         f"| {c['collisions']} | {rates} | {rerun} |")  # fmt: skip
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
