"""Shared fixtures: tiny route files and helpers that keep the real-SUMO tests fast."""

from __future__ import annotations

import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

from cvtsc_bench.scenario import Scenario, get_scenario, with_overrides
from cvtsc_bench.sumo_home import sumo_binary

T3_NET = get_scenario("t3").net_file


def at_netconverts_width(scenario: Scenario) -> Scenario:
    """A user's net with its internal junctions where netconvert puts them by default (for a
    1.8 m vehicle), as the shipped scenarios have them: the hazards some tests reproduce
    arise there, and not at the users' 2.5 m (``Scenario.internal_junction_width``)."""
    return with_overrides(scenario, internal_junction_width=None)


def route_file(path: Path, vehicles: list[tuple[str, str, str, float]]) -> Path:
    """Write a route file for the t3 net: (id, vType, route name like 'W-E', depart)."""
    edges = {
        "W-E": "W2C C2E",
        "W-S": "W2C C2S",
        "E-W": "E2C C2W",
        "E-S": "E2C C2S",
        "S-W": "S2C C2W",
        "S-E": "S2C C2E",
    }
    lines = ["<routes>"]
    for vtype in sorted({v[1] for v in vehicles} | {"cav", "hv"}):
        lines.append(
            f'  <vType id="{vtype}" length="5" minGap="2.5" accel="2.6" decel="4.5" sigma="0"/>'
        )
    for name, e in edges.items():
        lines.append(f'  <route id="{name}" edges="{e}"/>')
    for vid, vtype, route, depart in sorted(vehicles, key=lambda v: v[3]):
        lines.append(
            f'  <vehicle id="{vid}" type="{vtype}" route="{route}" depart="{depart}" '
            'departSpeed="max"/>'
        )
    lines.append("</routes>")
    path.write_text("\n".join(lines) + "\n")
    return path


def run_cli(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    """Run the installed ``cvtsc-bench`` entry point in a fresh process."""
    return subprocess.run(
        [sys.executable, "-m", "cvtsc_bench.cli", *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=300,
    )


def netconvert(out: Path, nodes: str, edges: str, *extra: str) -> Path:
    """Build a small net from inline node/edge XML."""
    nod = out.with_suffix(".nod.xml")
    edg = out.with_suffix(".edg.xml")
    nod.write_text(nodes)
    edg.write_text(edges)
    subprocess.run(
        [sumo_binary("netconvert"), "-n", str(nod), "-e", str(edg), "-o", str(out), *extra],
        check=True,
        capture_output=True,
    )
    return out


@pytest.fixture
def closing() -> Iterator[list]:
    """Collects envs and closes them after the test, even when it fails."""
    envs: list = []
    yield envs
    for env in envs:
        env.close()
