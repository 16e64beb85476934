"""The shipped leaderboard reproduces: episodes of its committed evidence, simulated again with
today's code, give the same evidence to the last digit (a guard for refactors of the env)."""

from __future__ import annotations

import gzip
import json
from pathlib import Path

import pytest

from cvtsc_bench.evaluate import EpisodeJob, run_job

RESULTS = Path(__file__).resolve().parents[1] / "leaderboard" / "results"
REPLAYED = [  # (suite, controller, CAV rate, demand, episode index): courtesy, lights, corridor
    ("paper-t3-v0", "cvtsc", 0.5, "1000-2000", 3),
    ("paper-t3-v0", "courteous", 0.3, "1500-2500", 0),
    ("tulla-real-v0", "tl", 0.5, "morning", 0),
    ("corridor-v1", "cvtsc", 0.5, "1000-2000", 1),
    ("corridor-v1", "actuated", 0.5, "1500-2500", 1),  # with the junction clearance
    ("corridor-v1", "tl", 0.5, "1500-2500", 2),  # the clearance on the env's own phases
    ("paper-t3-v0", "gap-out", 0.5, "1000-2000", 0),  # a builtin rule's code is not in its id
]


def committed(suite: str, controller: str, rate: float, demand: str, index: int) -> dict:
    with gzip.open(RESULTS / suite / controller / "episodes.jsonl.gz", "rt") as fh:
        for line in fh:
            episode = json.loads(line)
            job = episode["job"]
            if (job["cav_rate"], job["demand"], job["index"]) == (rate, demand, index):
                return episode
    raise LookupError(f"{suite}/{controller} has no episode {rate} {demand} #{index}")


@pytest.mark.parametrize("case", REPLAYED, ids=lambda c: f"{c[0]}-{c[1]}-{c[3]}")
def test_committed_episode_replays_exactly(case: tuple) -> None:
    episode = committed(*case)
    outcome = run_job(EpisodeJob(**episode["job"]))
    assert json.loads(json.dumps(outcome["evidence"])) == episode["evidence"]
