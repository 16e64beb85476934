"""Replay every committed board episode of some controllers on a suite with today's code and
count those whose evidence differs (``tests/test_leaderboard_replay.py`` replays a few; this
replays them all, for a change that may move some episodes and not others).

    python experiments/replay_board.py --suite corridor-v1 --controllers tl,max-pressure
"""

from __future__ import annotations

import argparse
import gzip
import json
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

from cvtsc_bench.evaluate import EpisodeJob, run_job

RESULTS = Path(__file__).resolve().parents[1] / "leaderboard" / "results"


def replays(episode: dict[str, Any]) -> tuple[bool, dict[str, Any]]:
    """(the episode's evidence comes out the same, its job)."""
    outcome = run_job(EpisodeJob(**episode["job"]))
    return json.loads(json.dumps(outcome["evidence"])) == episode["evidence"], episode["job"]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--suite", required=True)
    parser.add_argument("--controllers", required=True, help="comma-separated board entries")
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args(argv)
    episodes = []
    for name in args.controllers.split(","):
        path = RESULTS / args.suite / name / "episodes.jsonl.gz"
        if not path.is_file():
            print(f"replay_board: no committed episodes at {path}", file=sys.stderr)
            return 2
        with gzip.open(path, "rt") as fh:
            episodes += [json.loads(line) for line in fh]
    differ = 0
    with ProcessPoolExecutor(args.workers) as pool:
        for same, job in pool.map(replays, episodes):
            if not same:
                differ += 1
                print(f"differs: {job}", flush=True)
    print(f"{args.suite} {args.controllers}: {differ} of {len(episodes)} episodes differ")
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
