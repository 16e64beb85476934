"""random-junction: a seed picks the net, the same seed gives the same file, nets run."""

from __future__ import annotations

import re
from collections import Counter
from pathlib import Path

import pytest

from cvtsc_bench.env import CvtscParallelEnv
from cvtsc_bench.errors import CvtscError
from cvtsc_bench.generator import HELD_OUT_SEEDS, build_net, draw_layout, generated_net
from cvtsc_bench.scenario import get_scenario


@pytest.fixture(autouse=True)
def _cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("CVTSC_BENCH_CACHE", str(tmp_path / "cache"))


def test_the_same_seed_gives_the_same_net_file(tmp_path: Path) -> None:
    first = build_net(draw_layout(11), tmp_path / "a.net.xml").read_bytes()
    second = build_net(draw_layout(11), tmp_path / "b.net.xml").read_bytes()
    assert first == second
    other = build_net(draw_layout(12), tmp_path / "c.net.xml").read_bytes()
    assert other != first
    cached = generated_net(11, version=1)
    assert cached.read_bytes() == first and generated_net(11, version=1) == cached  # built once


def net_body(net: Path) -> str:
    """A net file without its comments (netconvert's options) and its spread attribute."""
    text = re.sub(r"<!--.*?-->", "", net.read_text(), flags=re.S)
    return text.replace(' spreadType="roadCenter"', "", 1)


def test_v2_changes_only_the_nets_with_turn_pockets() -> None:
    """roadCenter (v2) keeps a pocket's main lanes in line with the exit; a net without
    pockets is the same as v1's but for the header's options and spread attribute."""
    plain = next(s for s in range(50) if not draw_layout(s).turn_pockets)
    pockets = next(s for s in range(50) if draw_layout(s).turn_pockets)
    for seed, same in ((plain, True), (pockets, False)):
        old, new = generated_net(seed, version=1), generated_net(seed, version=2)
        assert old != new and new.read_text() != old.read_text()
        assert (net_body(new) == net_body(old)) is same


def test_v3_moves_the_internal_junctions_of_every_net_and_nothing_else() -> None:
    """v3 is v2 with netconvert's internal junctions (the waiting points inside a junction)
    placed for a wider vehicle: on a net without pockets, the lanes and connections are v2's;
    only internal junctions and internal lanes (split where those points sit) move."""
    plain = next(s for s in range(50) if not draw_layout(s).turn_pockets)
    old, new = net_body(generated_net(plain, version=2)), net_body(generated_net(plain, 3))
    assert old != new
    outer = re.compile(r'<(?:edge|lane) id="[^:][^"]*".*?>|<connection from="[^:].*?/>')
    assert outer.findall(new) == outer.findall(old)


def test_seeds_cover_the_family() -> None:
    layouts = [draw_layout(seed) for seed in range(200)]
    assert Counter(la.junctions for la in layouts).keys() == {1, 2, 3}
    legs = {len(side) + 2 for la in layouts for side in la.side_legs}
    assert legs == {3, 4}
    assert {la.main_lanes for la in layouts} == {1, 2} and {la.side_lanes for la in layouts} == {
        1,
        2,
    }
    assert any(la.turn_pockets for la in layouts) and not all(la.turn_pockets for la in layouts)
    assert any(la.side_has_priority for la in layouts)
    bearings = [b for la in layouts for side in la.side_legs for b in side]
    assert len({round(b) for b in bearings}) > 40  # varied angles, not a few fixed shapes


def test_scenario_names_and_bad_ones() -> None:
    scenario = get_scenario("random-junction:5")
    assert (
        scenario.id == "random-junction-v3:5" and get_scenario("random-junction-v3:5") is scenario
    )
    guarded = get_scenario("random-junction-v1:5")
    first = get_scenario("random-junction-v0:5")  # as published: the same net, unguarded
    pockets = get_scenario("random-junction-v2:5")  # its turn pockets built another way
    assert first.net_file == guarded.net_file != pockets.net_file != scenario.net_file
    assert guarded.courtesy_clearance and guarded.min_green == scenario.min_green
    assert scenario.sumo_options == guarded.sumo_options  # only the nets differ
    assert scenario.courtesy_clearance and scenario.light_clearance and scenario.min_green > 0
    assert not (first.courtesy_clearance or first.light_clearance or first.min_green)
    assert scenario.notes["held_out"] == "false"
    assert get_scenario(f"random-junction:{HELD_OUT_SEEDS}").notes["held_out"] == "true"
    for bad, says in (("random-junction:x", "seed"), ("random-junction-v7:3", "does not exist")):
        with pytest.raises(CvtscError, match=says):
            get_scenario(bad)


def test_a_generated_chain_runs_with_one_agent_per_junction() -> None:
    seed = next(s for s in range(100) if draw_layout(s).junctions == 3)
    env = CvtscParallelEnv(f"random-junction:{seed}", cav_rate=0.5, demand="1000-2000",
                           duration=240, seed=3)  # fmt: skip
    try:
        env.reset()
        assert len(env.possible_agents) == 3
        while env.agents:
            env.step(dict.fromkeys(env.agents, 0))
        record = env.episode_record()
    finally:
        env.close()
    assert sum(v.arrival is not None for v in record.vehicles) > 20
