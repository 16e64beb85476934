"""random-grid-v0: a seed picks a grid (roads that form loops), the same seed the same file;
grids run under both controls and join a training mixture only when asked."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest
import sumolib

from cvtsc_bench.controllers import load_controller
from cvtsc_bench.env import CvtscParallelEnv
from cvtsc_bench.errors import CvtscError
from cvtsc_bench.generator import build_plain_net, draw_layout, seeds_with_features
from cvtsc_bench.grids import HELD_OUT_SEEDS, draw_grid, generated_grid, grid_sources
from cvtsc_bench.learn.config import TrainConfig
from cvtsc_bench.learn.rollout import MIXTURE, episode_scenario
from cvtsc_bench.learn.trainer import Trainer
from cvtsc_bench.runner import control_of, observation_of
from cvtsc_bench.scenario import get_scenario


@pytest.fixture(autouse=True)
def _cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("CVTSC_BENCH_CACHE", str(tmp_path / "cache"))


def test_the_same_seed_gives_the_same_grid_file(tmp_path: Path) -> None:
    first = build_plain_net(*grid_sources(draw_grid(4)), tmp_path / "a.net.xml", "a").read_bytes()
    again = build_plain_net(*grid_sources(draw_grid(4)), tmp_path / "b.net.xml", "b").read_bytes()
    assert first == again
    assert generated_grid(4).read_bytes() == first and generated_grid(5).read_bytes() != first


def test_seeds_cover_the_family() -> None:
    layouts = [draw_grid(seed) for seed in range(100)]
    assert {la.columns for la in layouts} == {2, 3} and {la.rows for la in layouts} == {2}
    assert {la.main_lanes for la in layouts} == {1, 2} and {la.side_lanes for la in layouts} == {
        1,
        2,
    }
    assert len({round(la.block_x / 10) for la in layouts}) > 10  # varied blocks, not a few


def test_grid_names_and_bad_ones() -> None:
    scenario = get_scenario("random-grid:5")
    assert scenario.id == "random-grid-v0:5" and get_scenario("random-grid-v0:5") is scenario
    assert scenario.notes["held_out"] == "false"
    assert scenario.courtesy_clearance and scenario.light_clearance and scenario.min_green > 0
    assert get_scenario(f"random-grid:{HELD_OUT_SEEDS}").notes["held_out"] == "true"
    for bad, says in (("random-grid:x", "seed"), ("random-grid-v3:1", "does not exist")):
        with pytest.raises(CvtscError, match=says):
            get_scenario(bad)


def test_a_grid_has_a_loop_and_one_agent_per_junction() -> None:
    seed = next(s for s in range(50) if draw_grid(s).columns == 3)
    scenario = get_scenario(f"random-grid:{seed}")
    net = sumolib.net.readNet(str(scenario.net_file))
    junctions = {f"J{c}_{r}" for c in range(3) for r in range(2)}
    inner = [e for e in net.getEdges()
             if {e.getFromNode().getID(), e.getToNode().getID()} <= junctions]  # fmt: skip
    assert len(inner) == 2 * 7  # 3 x 2 junctions joined by 7 roads, both ways: loops
    for controller in ("rs", "max-pressure"):
        rule = load_controller(controller)
        env = CvtscParallelEnv(scenario, cav_rate=0.5, demand="1000-2000", duration=300,
                               seed=3, control=control_of(rule, scenario),
                               observation=observation_of(rule, scenario))  # fmt: skip
        try:
            observations, infos = env.reset(seed=3)
            rule.reset(env)
            assert set(env.possible_agents) == junctions
            while env.agents:
                observations, _, _, _, infos = env.step(rule.act(observations, infos))
            record = env.episode_record()
        finally:
            env.close()
        assert sum(v.arrival is not None for v in record.vehicles) > 30, controller


def test_a_mixture_draws_grids_only_when_asked() -> None:
    base = TrainConfig(scenario=MIXTURE)
    seeds = range(40)
    plain = [episode_scenario(base, s).id for s in seeds]
    assert not any(name.startswith("random-grid") for name in plain)
    some = [episode_scenario(replace(base, grid_share=0.5), s).id for s in seeds]
    grids = [k for k, name in enumerate(some) if name.startswith("random-grid")]
    assert 5 < len(grids) < 25
    for k, name in enumerate(some):  # every other episode keeps its net; a grid takes the seed
        seed = plain[k].rpartition(":")[2]
        assert name == (f"random-grid-v0:{seed}" if k in grids else plain[k])
    every = [episode_scenario(replace(base, grid_share=1.0), s).id for s in seeds]
    assert all(name.startswith(("random-grid", "t3", "tulla", "corridor")) for name in every)


def test_shipped_weights_tilt_a_mixture_towards_some_shipped_scenarios(tmp_path: Path) -> None:
    base = TrainConfig(scenario=MIXTURE, shipped_share=1.0)
    seeds = range(60)
    plain = [episode_scenario(base, s).id for s in seeds]
    assert plain == [episode_scenario(replace(base, shipped_weights=()), s).id for s in seeds]
    t3_only = [episode_scenario(replace(base, shipped_weights=(1, 0, 0)), s).id for s in seeds]
    assert set(t3_only) == {"t3-v0"}
    tilted = [episode_scenario(replace(base, shipped_weights=(4, 1, 1)), s).id for s in seeds]
    assert tilted.count("t3-v0") > 2 * plain.count("t3-v0") - 10 > 0
    for weights in ((1, 1), (-1, 1, 1), (0, 0, 0)):
        with pytest.raises(CvtscError, match="shipped_weights"):
            Trainer(replace(base, shipped_weights=weights), tmp_path)
    with pytest.raises(CvtscError, match="shipped_weights"):
        Trainer(TrainConfig(scenario="t3", shipped_weights=(1, 1, 1)), tmp_path)
    written = tmp_path / "tilted.toml"
    written.write_text(replace(base, shipped_weights=(4, 1, 1)).to_toml())
    assert TrainConfig.from_toml(written).shipped_weights == (4.0, 1.0, 1.0)


def test_generated_seeds_narrow_a_mixture_to_some_training_nets(tmp_path: Path) -> None:
    base = TrainConfig(scenario=MIXTURE, shipped_share=0.0)
    seeds = range(60)
    plain = [episode_scenario(base, s).id for s in seeds]
    assert len(set(plain)) > 50
    assert plain == [episode_scenario(replace(base, generated_seeds=()), s).id for s in seeds]
    narrow = {episode_scenario(replace(base, generated_seeds=(10, 12)), s).id for s in seeds}
    assert narrow == {f"random-junction-v1:{n}" for n in (10, 11, 12)}
    for bad in ((5,), (12, 10), (0, 1000), (-1, 3)):
        with pytest.raises(CvtscError, match="generated_seeds"):
            Trainer(replace(base, generated_seeds=bad), tmp_path)
    written = tmp_path / "narrow.toml"
    written.write_text(replace(base, generated_seeds=(10, 12)).to_toml())
    assert TrainConfig.from_toml(written).generated_seeds == (10, 12)


def test_generated_features_draw_only_the_nets_of_those_layouts(tmp_path: Path) -> None:
    """A mixture asked for single four-ways or two-lane side roads plays no other generated
    net, and the features it names are those of the drawn layouts."""
    wanted = ("single+four-ways-only", "two-side-lanes")
    focus = replace(TrainConfig(scenario=MIXTURE, shipped_share=0.0), generated_features=wanted)
    members = {int(episode_scenario(focus, s).id.rpartition(":")[2]) for s in range(80)}
    assert len(members) > 40
    for member in members:
        layout = draw_layout(member)
        single_four_way = layout.junctions == 1 and len(layout.side_legs[0]) == 2
        assert single_four_way or layout.side_lanes == 2
    assert set(seeds_with_features(0, 999, wanted)) > members
    assert (
        len(seeds_with_features(0, 999, ("single",))) + len(seeds_with_features(0, 999, ("chain",)))
        == 1000
    )
    half = {
        int(episode_scenario(replace(focus, generated_features_share=0.5), s).id.rpartition(":")[2])
        for s in range(80)
    }
    assert half - members and half & members
    with pytest.raises(CvtscError, match="generated_features_share"):
        Trainer(replace(focus, generated_features_share=1.5), tmp_path)
    written = tmp_path / "focus.toml"
    written.write_text(focus.to_toml())
    assert TrainConfig.from_toml(written).generated_features == wanted
    with pytest.raises(CvtscError, match=r"unknown layout feature.*four-way;"):
        Trainer(replace(focus, generated_features=("four-way",)), tmp_path)
    with pytest.raises(CvtscError, match="no generated net among seeds 0-0"):
        Trainer(replace(focus, generated_features=("single",), generated_seeds=(0, 0)), tmp_path)
    with pytest.raises(CvtscError, match="for a mixture"):
        Trainer(TrainConfig(scenario="t3", generated_features=("chain",)), tmp_path)


def test_a_mixture_plays_its_pinned_junction_version(tmp_path: Path) -> None:
    """junction_version pins the generated nets (1 by default, as before the field), so a
    run's episodes stay the same when the family gets a new version."""
    base = TrainConfig(scenario=MIXTURE, shipped_share=0.0, generated_seeds=(69, 70))
    seeds = range(6)
    pinned = [episode_scenario(base, s) for s in seeds]
    newer = [episode_scenario(replace(base, junction_version=2), s) for s in seeds]
    assert {s.id.partition(":")[0] for s in pinned} == {"random-junction-v1"}
    assert [s.id for s in newer] == [s.id.replace("-v1:", "-v2:") for s in pinned]
    assert newer[0].net_file != pinned[0].net_file
    for bad in (4, -1):
        with pytest.raises(CvtscError, match="junction_version"):
            Trainer(replace(base, junction_version=bad), tmp_path)


def test_training_refuses_held_out_seeds_and_a_grid_share_outside_a_mixture(
    tmp_path: Path,
) -> None:
    for scenario in (f"random-grid:{HELD_OUT_SEEDS + 2}", f"random-junction:{HELD_OUT_SEEDS}"):
        with pytest.raises(CvtscError, match="held out"):
            Trainer(TrainConfig(scenario=scenario), tmp_path)
    with pytest.raises(CvtscError, match="grid_share"):
        Trainer(TrainConfig(scenario="t3", grid_share=0.5), tmp_path)
