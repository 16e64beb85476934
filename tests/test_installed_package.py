"""The package as a user installs it: the wheel in a fresh venv, used as the README says.

Every command of the README's "Use" section runs on the installed package from a folder that
is not the clone, with short episodes; the commands that once failed only in the clone's root
(where Python imports the source folder, not the installed package) run there too. Set
``CVTSC_TEST_VENV=DIR`` to reuse a venv between local runs (only the wheel is reinstalled).
"""

from __future__ import annotations

import json
import os
import re
import shlex
import shutil
import subprocess
import time
from dataclasses import dataclass
from pathlib import Path

import pytest
from conftest import route_file
from wheel_support import ROOT, build_wheel, install_in_venv, user_environment

README = ROOT / "README.md"
SHORT_RUN = ("--episodes", "1", "--duration", "120")


@dataclass(frozen=True)
class Installed:
    bin: Path
    env: dict[str, str]

    def run(self, args: list[str], cwd: Path, stdin: str | None = None, timeout: float = 300):
        """Run a program of the venv (``cvtsc-bench``, ``python``) as the user would."""
        return subprocess.run(
            [str(self.bin / args[0]), *args[1:]],
            cwd=cwd, env=self.env, input=stdin, capture_output=True, text=True, timeout=timeout,
        )  # fmt: skip

    def ok(self, args: list[str], cwd: Path, stdin: str | None = None) -> str:
        done = self.run(args, cwd, stdin)
        assert done.returncode == 0, f"{shlex.join(args)} in {cwd}:\n{done.stderr[-3000:]}"
        return done.stdout


@pytest.fixture(scope="module")
def installed(tmp_path_factory: pytest.TempPathFactory) -> Installed:
    out = tmp_path_factory.mktemp("wheel")
    wheel = build_wheel(out)
    reuse = os.environ.get("CVTSC_TEST_VENV")
    venv = Path(reuse) if reuse else out / "venv"
    bin_folder = install_in_venv(wheel, venv)
    yield Installed(bin_folder, user_environment(bin_folder))
    if not reuse:
        shutil.rmtree(venv, ignore_errors=True)


def readme_use_section() -> str:
    text = README.read_text()
    return text[text.index("\n## Use") : text.index("\n## The scenarios")]


def readme_commands() -> list[str]:
    """The ``cvtsc-bench`` lines of the Use section's bash blocks, comments dropped."""
    blocks = re.findall(r"```bash\n(.*?)```", readme_use_section(), re.S)
    lines = [line.split("  #")[0].strip() for block in blocks for line in block.splitlines()]
    return [line for line in lines if line.startswith("cvtsc-bench ")]


def readme_python(first_line: str) -> str:
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), re.S)
    (block,) = [b for b in blocks if b.startswith(first_line)]
    return block


def shortened(command: str) -> list[list[str]]:
    """A README command as the test runs it: short episodes, the quick suite, both variants
    of an optional ``[...]`` part."""
    variants = [command]
    optional = re.search(r"\s*\[(.*?)\]", command)
    if optional:
        variants = [command.replace(optional.group(0), ""), command.replace(
            optional.group(0), " " + optional.group(1))]  # fmt: skip
    out = []
    for text in variants:
        args = shlex.split(text.replace("--suite paper-t3", "--suite quick"))
        if args[1] == "run" and "--gui" not in args:
            args += SHORT_RUN
        out.append(args)
    return out


def stage_readme_files(folder: Path) -> None:
    """The files the README's commands name: a net, its routes, the one-file controller."""
    shutil.copy(ROOT / "scenarios" / "t3" / "t3.net.xml", folder / "my.net.xml")
    route_file(folder / "my.rou.xml", [(f"v{i}", "cav" if i % 2 else "hv", "S-E", 2.0 * i)
                                       for i in range(20)])  # fmt: skip
    (folder / "my_controller.py").write_text(readme_python("# my_controller.py"))


def test_every_readme_use_command_works_on_the_installed_package(
    installed: Installed, tmp_path: Path
) -> None:
    stage_readme_files(tmp_path)
    commands = readme_commands()
    assert len(commands) >= 12, "the README's Use section lost its commands"
    inline = "cvtsc-bench run --scenario t3 --controller my_controller.py:HaltWhenSideWaits"
    assert inline in readme_use_section()
    # `--controller-option agent_file=runs/t3-a5/best.pt` names a run of `train`: make one
    installed.ok(["cvtsc-bench", "train", "--scenario", "t3", "--steps", "2400",
                  "--out", "runs/t3-a5", "--no-progress"], tmp_path)  # fmt: skip
    for command in [*commands, inline]:
        for args in shortened(command):
            if "--gui" in args:
                continue  # below: it must fail at once without a display
            stdout = installed.ok(args, tmp_path)
            assert stdout.strip(), shlex.join(args)
    assert (tmp_path / "results" / "summary.json").is_file()
    assert (tmp_path / "site" / "index.html").is_file()
    assert "mine" in (tmp_path / "leaderboard" / "leaderboard.csv").read_text()


def test_gui_without_a_display_fails_at_once_in_one_line(
    installed: Installed, tmp_path: Path
) -> None:
    (command,) = [c for c in readme_commands() if "--gui" in c]
    start = time.monotonic()
    done = installed.run(shlex.split(command), tmp_path)
    assert time.monotonic() - start < 30
    assert done.returncode == 2
    assert done.stderr.count("\n") == 1 and "display" in done.stderr, done.stderr


@pytest.mark.parametrize("where", ["elsewhere", "clone-root"])
def test_learned_controllers_train_python_and_ray_work_from_any_folder(
    installed: Installed, tmp_path: Path, where: str
) -> None:
    cwd = tmp_path if where == "elsewhere" else ROOT
    for spec in (["--scenario", "tulla", "--controller", "cvtsc"],
                 ["--scenario", "t3", "--controller", "tl"],
                 ["--scenario", "t3", "--controller", "rs"]):  # fmt: skip
        stdout = installed.ok(["cvtsc-bench", "run", *spec, *SHORT_RUN], cwd)
        assert "all vehicles" in stdout
    run = tmp_path / "run"
    installed.ok(["cvtsc-bench", "train", "--scenario", "t3", "--steps", "2400", "--out",
                  str(run), "--no-progress"], cwd)  # fmt: skip
    stdout = installed.ok(["cvtsc-bench", "run", "--scenario", "t3", "--controller", "cvtsc",
                           "--controller-option", f"agent_file={run / 'final.pt'}", *SHORT_RUN,
                           "--json"], cwd)  # fmt: skip
    assert json.loads(stdout)["vehicles"] > 0
    snippet = readme_python("import cvtsc_bench")
    installed.ok(["python", "-"], cwd, stdin=snippet)  # stdin: the folder itself is on sys.path
    installed.ok(["cvtsc-bench", "evaluate", "--controller", "rs", "--suite", "quick", "--ray",
                  "local", "--out", str(tmp_path / "ev"), "--no-progress"], cwd)  # fmt: skip
