"""Build the wheel from the working tree's files, and install it in a fresh venv."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
# Source folder -> where its files land in the wheel (see setup.py).
WHEEL_PLACES = {
    "cvtsc_bench/": "cvtsc_bench/",
    "scenarios/": "cvtsc_bench/scenarios/",
    "baselines/": "cvtsc_bench/baselines/",
}


def source_files() -> list[str]:
    """Tracked files plus new ones git does not ignore (what the next commit would hold)."""
    done = subprocess.run(
        ["git", "ls-files", "--cached", "--others", "--exclude-standard"],
        cwd=ROOT, capture_output=True, text=True, check=True,
    )  # fmt: skip
    return [f for f in done.stdout.splitlines() if (ROOT / f).is_file()]


def expected_wheel_files(files: list[str]) -> set[str]:
    """Where each source file of the package folders must land in the wheel."""
    out = set()
    for name in files:
        for folder, place in WHEEL_PLACES.items():
            if name.startswith(folder):
                out.add(place + name[len(folder) :])
    return out


def build_wheel(out: Path) -> Path:
    """Build the wheel from a clean copy of the source files (no stale build/ folder)."""
    copy = out / "src"
    for name in source_files():
        target = copy / name
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(ROOT / name, target)
    subprocess.run(
        [sys.executable, "-m", "build", "--wheel", "--no-isolation", "-o", str(out), str(copy)],
        capture_output=True, text=True, check=True,
    )  # fmt: skip
    shutil.rmtree(copy)
    (wheel,) = out.glob("*.whl")
    return wheel


def install_in_venv(wheel: Path, venv: Path) -> Path:
    """Install ``wheel`` (with Ray) into ``venv``, creating it when missing; its bin folder.

    A new venv gets every dependency from the package's own metadata, as a user's would; an
    existing one (``CVTSC_TEST_VENV``, to save a minute between local runs) only gets the wheel.
    """
    pip = [str(venv / "bin" / "python"), "-m", "pip", "install", "--quiet"]
    if not (venv / "bin" / "python").exists():
        subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
        cmd = [*pip, f"{wheel}[ray]"]
    else:
        cmd = [*pip, "--force-reinstall", "--no-deps", str(wheel)]
    subprocess.run(cmd, capture_output=True, text=True, check=True)
    return venv / "bin"


def user_environment(bin_folder: Path) -> dict[str, str]:
    """A new user's shell: the venv first on PATH, no SUMO_HOME, no PYTHONPATH, no display."""
    env = {k: v for k, v in os.environ.items() if k not in {"SUMO_HOME", "PYTHONPATH", "DISPLAY"}}
    env["PATH"] = f"{bin_folder}{os.pathsep}{env.get('PATH', '')}"
    env["VIRTUAL_ENV"] = str(bin_folder.parent)
    return env
