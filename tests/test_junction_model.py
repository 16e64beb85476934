"""Merges SUMO's junction model leaves unwatched: found in a real net, absent from ours, and
shown by ``scenarios show``."""

from __future__ import annotations

from pathlib import Path

from cvtsc_bench.cli import describe_scenario
from cvtsc_bench.junction_model import merges_by_junction, unwatched_merges
from cvtsc_bench.scenario import custom_scenario, get_scenario
from cvtsc_bench.sumo_home import ensure_sumo_home

INGOLSTADT = Path(ensure_sumo_home() or ".") / "tools" / "game" / "fkk_in" / "ingolstadt.net.xml.gz"


def test_ingolstadts_collision_merge_is_found() -> None:
    """The pair every tl-universal collision there lay on (docs/tl-universal-runs.md): the
    right turner's lane after its waiting point and the left turner's, into one lane, in
    the net as users' nets run (re-processed); the gzipped net as published has as many."""
    merges = unwatched_merges(custom_scenario(INGOLSTADT).run_net_file())
    pairs = {(m.first, m.second, m.target) for m in merges}
    assert (":gneJ21_32_0", ":gneJ21_39_0", "-148050455#1_2") in pairs
    assert merges_by_junction(merges) == {"gneJ21": 9, "335525545": 1}
    assert merges_by_junction(unwatched_merges(INGOLSTADT)) == merges_by_junction(merges)


def test_a_watched_merge_is_not_reported() -> None:
    """t3's side-road turners merge into the main road through watched internal lanes."""
    assert unwatched_merges(get_scenario("t3").run_net_file()) == []


def test_scenarios_show_counts_them_per_junction() -> None:
    shown = describe_scenario(custom_scenario(INGOLSTADT)).splitlines()[-1]
    assert shown.startswith("SUMO's junction model: 10 merges no internal junction watches")
    assert shown.endswith("gneJ21 (9), 335525545 (1)")
    assert "junction model" not in describe_scenario(get_scenario("t3"))
