"""Leaderboard: submit, rank, rebuild exactly, refuse damage and duplicates, render a page."""

from __future__ import annotations

import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest
from conftest import run_cli

from cvtsc_bench.errors import CvtscError
from cvtsc_bench.evaluate import Evaluation
from cvtsc_bench.leaderboard import build_rows, render_csv, submit, verify, write_csv
from cvtsc_bench.suite import SUITES, Suite

TINY = Suite(
    name="tiny-board", version=0, scenario="t3-v0", cav_rates=(0.5,), demands=("1500-2500",),
    episodes=1, duration=150.0, seed=99, description="test suite",
)  # fmt: skip


@pytest.fixture(autouse=True)
def _tiny_suite():
    SUITES[TINY.id] = TINY
    yield
    SUITES.pop(TINY.id, None)


def _evaluated(tmp_path: Path, controller: str) -> Evaluation:
    folder = tmp_path / "evaluations" / controller.replace("/", "_").replace(":", "_")
    evaluation = Evaluation(TINY, controller, folder)
    evaluation.run(progress=False)
    return evaluation


def test_submit_ranks_and_rebuilds_exactly(tmp_path: Path) -> None:
    root = tmp_path / "board"
    csv_path = root / "leaderboard.csv"
    submit(_evaluated(tmp_path, "rs"), "rs", root, csv_path)
    rows = submit(_evaluated(tmp_path, "courteous"), "courteous", root, csv_path)
    assert [r["rank"] for r in rows] == [1, 2]
    assert rows[0]["score"] <= rows[1]["score"]
    assert {r["name"] for r in rows} == {"rs", "courteous"}
    text = csv_path.read_text()
    csv_path.unlink()
    write_csv(root, csv_path)
    assert csv_path.read_text() == text  # --rebuild gives the same bytes
    verify(root, csv_path)


def test_existing_name_refused_unless_replace(tmp_path: Path) -> None:
    root = tmp_path / "board"
    evaluation = _evaluated(tmp_path, "rs")
    submit(evaluation, "rs", root, root / "leaderboard.csv")
    with pytest.raises(CvtscError, match="already on the"):
        submit(evaluation, "rs", root, root / "leaderboard.csv")
    submit(evaluation, "rs", root, root / "leaderboard.csv", replace=True)


def test_hand_edit_and_damaged_evidence_are_detected(tmp_path: Path) -> None:
    root = tmp_path / "board"
    csv_path = root / "leaderboard.csv"
    submit(_evaluated(tmp_path, "rs"), "rs", root, csv_path)
    original = csv_path.read_text()
    csv_path.write_text(original.replace(",rs,", ",me,", 1))
    with pytest.raises(CvtscError, match="does not match its evidence"):
        submit(_evaluated(tmp_path, "courteous"), "courteous", root, csv_path)
    assert csv_path.read_text() == original.replace(",rs,", ",me,", 1)  # left as it was
    csv_path.write_text("name,score\nx,1\n")
    with pytest.raises(CvtscError, match="unknown schema"):
        verify(root, csv_path)
    evidence = next((root / "results").glob("*/rs/episodes.jsonl.gz"))
    evidence.write_bytes(evidence.read_bytes()[:-5])
    with pytest.raises(CvtscError, match="checksum"):
        build_rows(root)


def test_incomplete_or_failed_evaluation_adds_no_row(tmp_path: Path) -> None:
    root = tmp_path / "board"
    ctrl = Path(__file__).with_name("controllers.py")
    failed = _evaluated(tmp_path, f"{ctrl}:Raises")
    with pytest.raises(CvtscError, match="not complete"):
        submit(failed, "bad", root, root / "leaderboard.csv")
    fresh = Evaluation(TINY, "rs", tmp_path / "never-run")
    with pytest.raises(CvtscError, match="not complete"):
        submit(fresh, "rs", root, root / "leaderboard.csv")
    assert not (root / "leaderboard.csv").exists()


def test_two_submits_at_once_both_land(tmp_path: Path) -> None:
    """Two processes submit to one board at the same moment: both rows are there."""
    root = tmp_path / "board"
    _evaluated(tmp_path, "rs")  # one finished evaluation, submitted twice under two names
    script = (
        "import sys; from pathlib import Path\n"
        "sys.path.insert(0, sys.argv[4])\n"
        "import test_leaderboard as t\n"
        "from cvtsc_bench.suite import SUITES; SUITES[t.TINY.id] = t.TINY\n"
        "from cvtsc_bench.evaluate import Evaluation\n"
        "from cvtsc_bench.leaderboard import submit\n"
        "e = Evaluation(t.TINY, 'rs', Path(sys.argv[1]))\n"
        "submit(e, sys.argv[2], Path(sys.argv[3]), Path(sys.argv[3]) / 'leaderboard.csv')\n"
    )
    here = str(Path(__file__).parent)
    procs = [
        subprocess.Popen(
            [
                sys.executable,
                "-c",
                script,
                str(tmp_path / "evaluations" / "rs"),
                name,
                str(root),
                here,
            ]
        )
        for name in ("first", "second")
    ]
    assert [p.wait(timeout=120) for p in procs] == [0, 0]
    rows = build_rows(root)
    assert {r["name"] for r in rows} == {"first", "second"}
    assert (root / "leaderboard.csv").read_text() == render_csv(rows)


def test_page_renders_in_headless_chromium(tmp_path: Path) -> None:
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if chromium is None:
        pytest.skip("chromium is not installed (.ci/run installs it)")
    root = tmp_path / "board"
    submit(_evaluated(tmp_path, "rs"), "rs", root, root / "leaderboard.csv")
    from cvtsc_bench.report import write_html

    page = write_html(build_rows(root), tmp_path / "site")
    profile = tempfile.mkdtemp()
    dom = subprocess.run(
        [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
         "--no-first-run", "--disable-background-networking", "--disable-component-update",
         "--disable-sync", f"--user-data-dir={profile}", "--virtual-time-budget=5000",
         "--dump-dom", page.as_uri()],
        capture_output=True, text=True, timeout=120,
    ).stdout  # fmt: skip
    shutil.rmtree(profile, ignore_errors=True)
    assert "<table>" in dom and "<td>rs</td>" in dom
    assert "images loaded: 2/2" in dom


def test_submit_and_leaderboard_cli(tmp_path: Path) -> None:
    board = str(tmp_path / "board" / "leaderboard.csv")
    args = ["--suite", "quick", "--leaderboard", board, "--no-progress", "--workers", "2"]
    done = run_cli("submit", "--controller", "rs", "--name", "rs", *args, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert "added 'rs'" in done.stdout
    again = run_cli("submit", "--controller", "rs", "--name", "rs", *args, cwd=tmp_path)
    assert again.returncode == 2 and "already on the" in again.stderr
    listed = run_cli("leaderboard", "--leaderboard", board, "--suite", "quick", cwd=tmp_path)
    assert listed.returncode == 0 and "   1  rs" in listed.stdout
    rebuilt = run_cli("leaderboard", "--leaderboard", board, "--rebuild", cwd=tmp_path)
    assert rebuilt.returncode == 0 and "rebuilt" in rebuilt.stdout


def _row(name: str, score: float, collisions: int) -> dict:
    return {"suite": TINY.id, "demand": "1500-2500", "cav_rate": 0.5, "name": name,
            "score": score, "collisions": collisions, "throughput": 0.9, "travel_time_std": 1.0,
            "side_travel_time_median": 1.0, "episodes": 1, "emergency_brakes": 0}  # fmt: skip


def test_a_row_with_a_collision_ranks_below_every_collision_free_row() -> None:
    from cvtsc_bench.leaderboard import format_ranking, rank_rows

    rows = rank_rows([_row("fast-but-crashes", 20.0, 1), _row("slow", 60.0, 0),
                      _row("slower", 70.0, 0)])  # fmt: skip
    assert [(r["name"], r["rank"]) for r in rows] == [
        ("slow", 1),
        ("slower", 2),
        ("fast-but-crashes", 3),
    ]
    table = format_ranking(rows, TINY.id, None)
    marked = [line for line in table.splitlines() if line.endswith(" !")]
    assert len(marked) == 1 and "fast-but-crashes" in marked[0]
    assert "ranked below every collision-free row" in table


def test_the_page_shades_a_row_with_a_collision() -> None:
    from cvtsc_bench.report import _table

    page = _table([_row("crashes", 20.0, 2), _row("fine", 30.0, 0)],
                  [("name", "name"), ("collisions", "collisions")])  # fmt: skip
    assert page.count("class='collided'") == 1
    assert page.index("class='collided'") < page.index("crashes") < page.index("fine")


RECKLESS = '''
from cvtsc_bench.controllers import Controller


class Reckless(Controller):
    """Road signs, but side-road drivers ignore right of way (SUMO's speed mode 0)."""

    name = "reckless"

    def reset(self, env):
        self.env = env

    def act(self, observations, infos):
        api = self.env.sumo
        for vid in api.edge.getLastStepVehicleIDs("S2C"):
            api.vehicle.setSpeedMode(vid, 0)
        return dict.fromkeys(observations, 0)
'''


def test_submit_warns_when_a_submission_collides(tmp_path: Path) -> None:
    (tmp_path / "reckless.py").write_text(RECKLESS)
    board = str(tmp_path / "board" / "leaderboard.csv")
    done = run_cli("submit", "--controller", "reckless.py:Reckless", "--name", "reckless",
                   "--suite", "quick", "--leaderboard", board, "--no-progress", "--workers", "1",
                   cwd=tmp_path)  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert "warning: 'reckless' had" in done.stderr and "collision(s) on quick-v0" in done.stderr
    listed = run_cli("leaderboard", "--leaderboard", board, "--suite", "quick", cwd=tmp_path)
    assert "! collided" in listed.stdout
