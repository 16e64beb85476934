"""The README works as printed: its one-file controller runs, its generated blocks match
their sources, its Layout names every module and its links lead somewhere."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

from conftest import run_cli

README = Path(__file__).resolve().parents[1] / "README.md"


def _block_check(script: str, *arguments: str) -> subprocess.CompletedProcess:
    """``experiments/SCRIPT --check`` (with ``arguments`` before it): whether the block it
    writes is as the script would write it now."""
    path = README.parent / "experiments" / script
    return subprocess.run([sys.executable, str(path), *arguments, "--check"],
                          capture_output=True, text=True)  # fmt: skip


def test_readme_controller_runs(tmp_path: Path) -> None:
    text = README.read_text()
    block = re.search(r"```python\n(# my_controller\.py\n.*?)```", text, re.S)
    assert block, "README lost its controller example"
    path = tmp_path / "my_controller.py"
    path.write_text(block.group(1))
    done = run_cli(
        "run", "--scenario", "t3", "--controller", f"{path}:HaltWhenSideWaits",
        "--demand", "1000-2000", "--duration", "600", "--episodes", "1", "--json",
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    result = json.loads(done.stdout)
    assert result["controller"] == "HaltWhenSideWaits"
    assert result["vehicles"] > 100


def test_readme_paper_comparison_matches_the_leaderboard() -> None:
    done = _block_check("paper_comparison.py")
    assert done.returncode == 0, done.stderr


def test_readme_safety_block_matches_the_leaderboard() -> None:
    done = _block_check("safety_table.py")
    assert done.returncode == 0, done.stderr


def test_readme_layout_names_every_module() -> None:
    text = README.read_text()
    block = text[text.index("## Layout") :].split("```")[1]
    named = set(re.findall(r"[a-z_]+", block))
    package = README.parent / "cvtsc_bench"
    missing = [str(p.relative_to(README.parent)) for p in sorted(package.rglob("*.py"))
               if p.stem != "__init__" and p.stem not in named]  # fmt: skip
    assert not missing, f"README's Layout does not name {missing}"


def test_readme_calibration_table_matches_its_results() -> None:
    done = _block_check("calibrate_t3.py")
    assert done.returncode == 0, done.stderr


def test_readme_held_out_table_matches_the_shipped_policys_run() -> None:
    run = README.parent / "experiments" / "universal-zero-shot-s20-users-v1.json"
    done = _block_check("universal_zero_shot.py", "--table", str(run))
    assert done.returncode == 0, done.stderr


def _anchors(markdown: str) -> set[str]:
    """The anchors GitHub gives a page's headings (lower case, punctuation dropped, spaces as
    hyphens); headings inside code blocks do not count."""
    prose = re.sub(r"```.*?```", "", markdown, flags=re.S)
    headings = re.findall(r"^#+ (.+)$", prose, flags=re.M)
    return {re.sub(r"[^\w\- ]", "", h.strip().lower()).replace(" ", "-") for h in headings}


def test_readme_links_lead_to_pages_and_headings_that_exist() -> None:
    text = README.read_text()
    links = re.findall(r"\]\(((?:docs|leaderboard)/[^)#]+)?(?:#([^)]+))?\)", text)
    assert any(page for page, _ in links), "README lost its links to docs/"
    broken = []
    for page, anchor in links:
        target = README.parent / page if page else README
        if not target.is_file():
            broken.append(page)
        elif anchor and target.suffix == ".md" and anchor not in _anchors(target.read_text()):
            broken.append(f"{page}#{anchor}")
    assert not broken, f"README links lead nowhere: {broken}"
