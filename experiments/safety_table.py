"""The safety blocks of the README and of docs/safety.md: collisions, teleports and
emergency brakes of every leaderboard controller on every suite, summed from the committed
rows, and every episode with a collision read from the committed evidence (never written by
hand). The second block (docs/safety.md) does the same for the suites a new scenario version
retired (``leaderboard/retired/``, kept as they were) and sets each beside its successor on
the board, controller by controller.

    python experiments/safety_table.py            # rewrite the blocks (README, docs/safety.md)
    python experiments/safety_table.py --check    # exit 1 if either block is stale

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
from cvtsc_bench.suite import get_suite

ROOT = Path(__file__).resolve().parents[1]
CSV = ROOT / "leaderboard" / "leaderboard.csv"
RETIRED = ROOT / "leaderboard" / "retired"
"""Rows and evidence of suites retired by a new scenario version, as they were."""
BEGIN = "<!-- safety:begin (python experiments/safety_table.py) -->"
END = "<!-- safety:end -->"
RETIRED_BEGIN = "<!-- retired-safety:begin (python experiments/safety_table.py) -->"
RETIRED_END = "<!-- retired-safety:end -->"
COMPARED_RATE = "0.5"
"""The CAV rate at which a retired suite's travel times are set beside its successor's."""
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


def collided_episodes(results: Path) -> list[dict]:
    """Every evaluated episode with a collision under ``results``: suite, controller, demand,
    episode, seed and the CAV rates it was scored at (a cav_blind controller's one
    simulation, several rates)."""
    found: dict[tuple, dict] = {}
    for path in sorted(results.glob("*/*/episodes.jsonl.gz")):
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


def block(rows: list[dict[str, str]], results: Path) -> list[str]:
    """The safety table of ``rows`` and the collided episodes of the evidence in ``results``."""
    found = totals(rows)
    suites = sorted({s for s, _ in found})
    lines = ["", "| suite | controller | episodes | collisions | teleports | "
             "emergency brakes |", "|---|---|---|---|---|---|"]  # fmt: skip
    for suite in suites:
        for (s, name), sums in sorted(found.items()):
            if s == suite:
                lines.append(
                    f"| {suite} | {name} | {sums['episodes']} | {sums['collisions']} | "
                    f"{sums['teleports']} | {sums['emergency_brakes']} |"
                )
    collided = collided_episodes(results)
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
    return lines


def successor(suite: str, board: set[str]) -> str | None:
    """The newest version of a retired suite (``corridor-v0`` -> ``corridor-v1``), if it is
    on the board."""
    newest = get_suite(get_suite(suite).name).id
    return newest if newest != suite and newest in board else None


def beside_successors(retired: list[dict[str, str]], board: list[dict[str, str]]) -> list[str]:
    """Mean travel time of each controller on a retired suite and on its successor, per
    demand, at :data:`COMPARED_RATE`."""
    mean = {(r["suite"], r["name"], r["demand"]): float(r["travel_time_mean"])
            for r in (*retired, *board) if r["cav_rate"] == COMPARED_RATE}  # fmt: skip
    lines = []
    for old in sorted({r["suite"] for r in retired}):
        new = successor(old, {r["suite"] for r in board})
        if new is None:
            continue
        lines += ["", f"Mean travel time (s) on {old} and on {new}, "
                  f"{100 * float(COMPARED_RATE):.0f} % CAVs:", "",
                  f"| controller | demand | {old} | {new} |", "|---|---|---|---|"]  # fmt: skip
        ours = [(k, v) for k, v in mean.items() if k[0] == old]
        for (_, name, demand), value in sorted(ours, key=lambda kv: (
                kv[0][1], float(kv[0][2].split("-")[0]))):  # fmt: skip
            if (new, name, demand) in mean:
                lines.append(f"| {name} | {demand} | {value:.1f} | {mean[new, name, demand]:.1f} |")
    return lines


def read_rows(path: Path) -> list[dict[str, str]]:
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="fail if a block is stale")
    args = parser.parse_args(argv)
    rows = read_rows(CSV)
    board = "\n".join([BEGIN, *block(rows, ROOT / "leaderboard" / "results"), "", END])
    status = update_block(BEGIN, END, board, args.check, "safety_table")
    retired = read_rows(RETIRED / "leaderboard.csv")
    lines = [*block(retired, RETIRED / "results"), *beside_successors(retired, rows)]
    old = "\n".join([RETIRED_BEGIN, *lines, "", RETIRED_END])
    return max(status, update_block(RETIRED_BEGIN, RETIRED_END, old, args.check, "safety_table",
                                    document=ROOT / "docs" / "safety.md"))  # fmt: skip


if __name__ == "__main__":
    sys.exit(main())
