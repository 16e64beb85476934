"""Every shipped learned agent loads and acts on its scenario; a5 beats road signs."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from cvtsc_bench.baselines.cvtsc import agent_index, agents_folder, choose_agent
from cvtsc_bench.controllers import load_controller
from cvtsc_bench.errors import CvtscError
from cvtsc_bench.runner import RunConfig, run
from cvtsc_bench.scenario import get_scenario, shipped_scenarios

SHIPPED = [
    (scenario.name, name)
    for scenario in shipped_scenarios().values()
    for name in agent_index(scenario.name)
]


@pytest.mark.parametrize(("scenario", "name"), SHIPPED)
def test_shipped_agent_loads_and_acts(scenario: str, name: str) -> None:
    entry = agent_index(scenario)[name]
    base = "tl" if entry["controls"] == "signals" else "cvtsc"
    spec = base if name == base else f"{base}-{name}"
    config = RunConfig(
        scenario=get_scenario(scenario), controller=spec, cav_rate=entry["cav_rate"],
        demand="1500-2500", episodes=1, duration=120, seed=3,
    )  # fmt: skip
    result = run(config, progress=False)  # the runner validates every action
    assert result.summary["vehicles"] > 20


def test_cvtsc_picks_the_agent_nearest_the_cav_rate() -> None:
    names = [n for n, e in agent_index("t3").items() if e["nearest"]]
    if not names:
        pytest.skip("no t3 CVTSC agent shipped yet")
    rates = {n: agent_index("t3")[n]["cav_rate"] for n in names}
    for rate in (0.0, 0.2, 0.5, 0.8, 1.0):
        chosen = choose_agent("t3", rate, None)
        assert abs(rates[chosen] - rate) == min(abs(r - rate) for r in rates.values())
    with pytest.raises(CvtscError, match="no agent 'a42'"):
        choose_agent("t3", 0.5, "a42")


def test_fingerprint_covers_only_the_agents_a_controller_may_load() -> None:
    def files(spec: str) -> set[str]:
        return {path.name for path in load_controller(spec).fingerprint_files("t3")}

    assert files("tl") == {"tl.pt"}
    assert files("cvtsc-a5-nors") == {"a5-nors.pt"}
    nearest = {
        e["file"] for e in agent_index("t3").values() if e["nearest"] and e["controls"] == "cav"
    }
    assert files("cvtsc") == nearest and "tl.pt" not in nearest and "a5-nors.pt" not in nearest


def test_unknown_agent_name_is_a_clear_error() -> None:
    assert load_controller("cvtsc-nope").variant == "nope"
    config = RunConfig(scenario=get_scenario("t3"), controller="cvtsc-nope", duration=30)
    with pytest.raises(CvtscError, match=r"nope|no trained"):
        run(config, progress=False)


def test_agent_file_option_loads_any_agent_file(tmp_path: Path) -> None:
    copy = tmp_path / "best.pt"
    shutil.copy(agents_folder("t3") / agent_index("t3")["a7"]["file"], copy)

    def summary(controller: str, options: tuple = ()) -> dict:
        config = RunConfig(
            scenario=get_scenario("t3"), controller=controller, cav_rate=0.5,
            demand="1500-2500", episodes=1, duration=300, seed=11, controller_options=options,
        )  # fmt: skip
        return run(config, progress=False).summary

    assert summary("cvtsc", (("agent_file", str(copy)),)) == summary("cvtsc-a7")
    with pytest.raises(CvtscError, match=r"missing\.pt not found"):
        summary("cvtsc", (("agent_file", str(tmp_path / "missing.pt")),))
    (tmp_path / "junk.pt").write_text("not weights")
    with pytest.raises(CvtscError, match="cannot load agent file"):
        summary("cvtsc", (("agent_file", str(tmp_path / "junk.pt")),))


@pytest.mark.skipif("a5" not in agent_index("t3"), reason="a5 not shipped yet")
def test_shipped_a5_beats_road_signs_on_a_fixed_heavy_episode() -> None:
    def mean_travel_time(controller: str) -> float:
        config = RunConfig(
            scenario=get_scenario("t3"), controller=controller, cav_rate=0.5,
            demand="1500-2500", episodes=1, duration=1200, seed=424242,
        )  # fmt: skip
        return run(config, progress=False).summary["travel_time_mean"]

    assert mean_travel_time("cvtsc-a5") < mean_travel_time("rs")


def test_shipped_weights_stay_small() -> None:
    from cvtsc_bench.baselines.cvtsc import agents_folder

    weights = [p for s in shipped_scenarios().values() for p in agents_folder(s.name).glob("*.pt")]
    assert weights and sum(p.stat().st_size for p in weights) <= 30 * 2**20  # issue 3: 30 MB
