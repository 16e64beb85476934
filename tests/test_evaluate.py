"""Suites and evaluations: seeds, resume, failures, pooled figures, worker independence."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from conftest import run_cli

from cvtsc_bench.errors import CvtscError
from cvtsc_bench.evaluate import Evaluation, run_unit
from cvtsc_bench.metrics import episode_evidence, passage_rows, pool, summarize, trip_rows
from cvtsc_bench.runner import RunConfig, run
from cvtsc_bench.scenario import get_scenario
from cvtsc_bench.suite import Suite, get_suite

TINY = Suite(
    name="tiny", version=0, scenario="t3-v0", cav_rates=(0.3, 0.7), demands=("1500-2500",),
    episodes=2, duration=200.0, seed=77, description="test suite",
)  # fmt: skip
CONTROLLERS = Path(__file__).with_name("controllers.py")


def test_seeds_are_shared_across_cav_rates() -> None:
    suite = get_suite("paper-t3")
    assert suite.id == "paper-t3-v0" and len(suite.tasks()) == 5 * 5 * 50
    by_rate: dict[float, list[int]] = {}
    for task in suite.tasks():
        by_rate.setdefault(task.setting.cav_rate, []).append(task.seed)
    assert len({tuple(seeds) for seeds in by_rate.values()}) == 1
    with pytest.raises(CvtscError, match="valid: corridor-v0, corridor-v1, paper-t3-v0"):
        get_suite("nope")


def test_pooled_evidence_matches_pooling_the_vehicles() -> None:
    config = RunConfig(scenario=get_scenario("t3"), controller="rs", demand="1500-2500",
                       episodes=3, duration=300, seed=5)  # fmt: skip
    result = run(config, progress=False)
    evidence = [episode_evidence(e.passages, e.trips, e.safety) for e in result.episodes]
    pooled = pool(evidence)
    direct = result.summary
    for key in ("vehicles", "due", "released", "throughput", "collisions", "arrived"):
        assert pooled[key] == direct[key]
    for key in ("travel_time_mean", "travel_time_std", "released_travel_time_mean",
                "trip_time_mean"):  # fmt: skip
        assert pooled[key] == pytest.approx(direct[key])
    for key in ("released_travel_time_median", "released_travel_time_q1"):
        assert pooled[key] == pytest.approx(direct[key], abs=1.0)  # 1-s histogram bins
    g = pooled["groups"]["side"]
    assert g["travel_time_mean"] == pytest.approx(direct["groups"]["side"]["travel_time_mean"])
    one = result.episodes[0]
    alone = summarize(one.passages, one.trips, [one.safety])
    assert pool(evidence[:1])["throughput"] == alone["throughput"]
    assert passage_rows and trip_rows  # the same row builders feed both paths


def test_evaluation_resumes_without_redoing_episodes(tmp_path: Path) -> None:
    folder = tmp_path / "ev"
    first = Evaluation(TINY, "rs", folder)
    summary = first.run(progress=False)
    assert set(summary) == {"cav30-1500-2500", "cav70-1500-2500"}
    files = sorted((folder / "episodes").glob("*/*.json"))
    assert len(files) == 4
    stamps = {p: p.stat().st_mtime_ns for p in files}
    files[0].unlink()  # as if the run had been killed before this episode ended
    again = Evaluation(TINY, "rs", folder)
    assert [t.index for t in again.pending()] == [0]
    resumed = again.run(progress=False)
    assert resumed == summary
    for path in files[1:]:
        assert path.stat().st_mtime_ns == stamps[path]  # untouched


def test_workers_do_not_change_the_evidence(tmp_path: Path) -> None:
    one = Evaluation(TINY, "rs", tmp_path / "one").run(workers=1, progress=False)
    two = Evaluation(TINY, "rs", tmp_path / "two").run(workers=2, progress=False)
    assert json.dumps(one, sort_keys=True) == json.dumps(two, sort_keys=True)


def test_failing_controller_fails_only_its_episodes(tmp_path: Path) -> None:
    folder = tmp_path / "bad"
    evaluation = Evaluation(TINY, f"{CONTROLLERS}:Raises", folder)
    assert evaluation.run(progress=False) == {}
    assert len(evaluation.failures()) == 4
    assert all("raised RuntimeError" in f for f in evaluation.failures())
    assert not list((folder / "episodes").glob("*/[0-9][0-9][0-9].json"))


def test_folder_of_another_controller_is_refused(tmp_path: Path) -> None:
    Evaluation(TINY, "rs", tmp_path / "ev").run(progress=False)
    with pytest.raises(CvtscError, match="another controller"):
        Evaluation(TINY, "courteous", tmp_path / "ev").run(progress=False)


def test_evaluate_cli_quick_suite(tmp_path: Path) -> None:
    done = run_cli("evaluate", "--controller", "rs", "--suite", "quick", "--workers", "2",
                   "--out", str(tmp_path / "q"), "--no-progress")  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert "Throughput [%]" in done.stdout and "CAV 50%" in done.stdout
    bad = run_cli("evaluate", "--controller", f"{CONTROLLERS}:OutOfRange", "--suite", "quick",
                  "--out", str(tmp_path / "b"), "--no-progress")  # fmt: skip
    assert bad.returncode == 1 and "4 episode(s) failed" in bad.stderr


def test_quick_suite_under_local_ray_matches_the_local_pool(tmp_path: Path) -> None:
    pytest.importorskip("ray")
    suite = get_suite("quick")
    pool_summary = Evaluation(suite, "rs", tmp_path / "pool").run(workers=2, progress=False)
    ray_summary = Evaluation(suite, "rs", tmp_path / "ray").run(
        workers=2, progress=False, ray_address="local"
    )
    assert json.dumps(ray_summary, sort_keys=True) == json.dumps(pool_summary, sort_keys=True)


@pytest.mark.parametrize("controller", ["rs", "fixed-time"])
def test_cav_blind_controllers_relabel_exactly_what_a_simulation_gives(
    tmp_path: Path, controller: str
) -> None:
    evaluation = Evaluation(TINY, controller, tmp_path / "ev")
    assert evaluation.cav_blind
    assert [len(u) for u in evaluation.units(evaluation.pending())] == [2, 2]  # one sim per seed
    evaluation.run(progress=False)
    for task in TINY.tasks():
        direct = run_unit(evaluation.job(task), (task.setting.cav_rate,))[0]
        assert json.loads(evaluation.path_of(task).read_text()) == direct
    key = "cav70-1500-2500"
    groups = evaluation.summary()[key]["groups"]
    assert groups["main_cav"]["due"] > evaluation.summary()["cav30-1500-2500"]["groups"][
        "main_cav"]["due"]  # fmt: skip
    assert groups["main_cav"]["due"] + groups["main_hv"]["due"] > 0


def test_controllers_that_see_cavs_simulate_every_rate(tmp_path: Path) -> None:
    evaluation = Evaluation(TINY, "courteous", tmp_path / "ev")
    assert not evaluation.cav_blind
    assert [len(u) for u in evaluation.units(evaluation.pending())] == [1, 1, 1, 1]


def test_identity_is_what_decides_behaviour_not_the_package_source(tmp_path: Path) -> None:
    from cvtsc_bench.evaluate import controller_fingerprint, controller_identity

    identity = controller_identity("cvtsc", "t3")
    assert identity["target"] == "cvtsc_bench.baselines.cvtsc:CvtscAgent"
    assert "a5.pt" in identity["weights"] and "source_sha256" not in identity
    assert controller_fingerprint("cvtsc-a5", "t3") != controller_fingerprint("cvtsc", "t3")
    # a default beside the weights that decides behaviour is declared, also where `tl` falls
    # back on the universal lights; controllers with none keep the identity they had
    assert controller_identity("tl-universal", "t3")["settings"] == {"change_budget": 10.0}
    assert controller_identity("tl", "corridor")["settings"] == {"change_budget": 10.0}
    assert "settings" not in controller_identity("tl", "t3")  # its specialist
    assert "settings" not in identity and "settings" not in controller_identity("rs", "t3")
    # a one-file submission is its own behaviour: an edit to it changes the identity
    mine = tmp_path / "mine.py"
    mine.write_text("class Mine:\n    def act(self, observations, infos):\n"
                    "        return dict.fromkeys(observations, 0)\n")  # fmt: skip
    before = controller_fingerprint(f"{mine}:Mine", "t3")
    mine.write_text(mine.read_text() + "# an edit\n")
    assert controller_fingerprint(f"{mine}:Mine", "t3") != before
