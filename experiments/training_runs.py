"""The course of training runs, from their committed files: each evaluation's score (mean
travel time over the five density levels) beside road signs' and, where the run has one, the
rule's on the same episodes (``reference_eval.json``, ``rule_eval.json``), with the policy's
entropy and the update's approximate KL, each the mean over the iterations since the
previous evaluation.

    python experiments/training_runs.py training/universal-s3 training/universal-s4
"""

from __future__ import annotations

import argparse
import csv
import json
import tomllib
from pathlib import Path


def _score(evaluation: dict) -> float:
    means = [v for k, v in evaluation.items() if k.endswith("travel_time_mean")]
    return sum(means) / len(means)


def _mean(rows: list[dict], key: str) -> str:
    values = [float(r[key]) for r in rows if r.get(key)]
    return f"{sum(values) / len(values):.3f}" if values else "-"


def course(run: Path) -> list[str]:
    """Markdown rows: iteration, score, entropy and KL since the last evaluation, and the
    phase (cloning: the teacher played; DAgger: the policy played, the teacher labelled)."""
    with open(run / "progress.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    config = run / "config.toml"
    settings = tomllib.loads(config.read_text()) if config.exists() else {}
    cloned = settings.get("teacher_iterations", 0)
    lines, since = [], []
    for row in rows:
        since.append(row)
        if row.get("eval/score"):
            phase = "PPO"
            if row.get("imitation/accuracy"):
                phase = "cloning" if int(row["iteration"]) <= cloned else "DAgger"
            entropy, kl = _mean(since, "entropy"), _mean(since, "approx_kl")
            score = float(row["eval/score"])
            lines.append(f"| {row['iteration']} | {score:.1f} | {entropy} | {kl} | {phase} |")
            since = []
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", type=Path)
    args = parser.parse_args()
    for run in args.runs:
        signs = _score(json.loads((run / "reference_eval.json").read_text()))
        rule_path = run / "rule_eval.json"
        rule = ""
        if rule_path.exists():
            data = json.loads(rule_path.read_text())
            rule = f", {data['controller']} {_score(data):.1f} s"
        print(f"\n{run}: road signs {signs:.1f} s{rule} on the same evaluation episodes\n")
        print("| iteration | score (s) | entropy | approx. KL | phase |\n|---|---|---|---|---|")
        print("\n".join(course(run)))


if __name__ == "__main__":
    main()
