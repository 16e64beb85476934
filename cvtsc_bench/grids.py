"""``random-grid-v0``: a family of grid nets, in which a seed picks the net.

The chains of :mod:`cvtsc_bench.generator` have no loop, so a policy trained on them never
meets a gridlock: in a loop every block can fill, each queue's head waiting for room on the
next (SUMO's ``game/square``, a 2 x 2 grid, gridlocks under some light controllers). A seed
draws a :class:`GridLayout`: 2 or 3 by 2 priority junctions, the blocks' lengths, lanes and
speeds of the two road directions (the roads along x have priority) and a fringe road at
every border junction. :func:`grid_sources` writes it as netconvert's plain XML and
:func:`generated_grid` builds it once and caches it (the same seed gives the same file).
Seeds from :data:`~cvtsc_bench.generator.HELD_OUT_SEEDS` on are held out, as for the chains.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from cvtsc_bench.errors import CvtscError
from cvtsc_bench.generator import HELD_OUT_SEEDS, build_plain_net, cached_net, parse_instance

FAMILY = "random-grid"
VERSION = 0

__all__ = ["FAMILY", "HELD_OUT_SEEDS", "VERSION", "GridLayout", "draw_grid", "generated_grid",
           "parse_grid"]  # fmt: skip


@dataclass(frozen=True)
class GridLayout:
    """The shape of one generated grid, all drawn from its seed."""

    seed: int
    columns: int
    """junctions along x"""
    rows: int
    """junctions along y"""
    block_x: float
    """m between neighbouring junctions along x"""
    block_y: float
    approach: float
    """m of each fringe road, from a border junction to the net's edge"""
    main_lanes: int
    """lanes of the roads along x, which have priority"""
    side_lanes: int
    main_speed: float
    side_speed: float

    @property
    def junctions(self) -> int:
        return self.columns * self.rows


def draw_grid(seed: int) -> GridLayout:
    """The layout of seed ``seed`` (a pure function of it)."""
    if seed < 0:
        raise CvtscError(f"{FAMILY} seeds are non-negative integers, not {seed}")
    rng = np.random.default_rng([VERSION, seed, 1])
    return GridLayout(
        seed=seed,
        columns=int(rng.choice([2, 3], p=[0.6, 0.4])),
        rows=2,
        block_x=float(rng.uniform(80.0, 250.0)),
        block_y=float(rng.uniform(80.0, 250.0)),
        approach=float(rng.uniform(100.0, 250.0)),
        main_lanes=int(rng.choice([1, 2], p=[0.6, 0.4])),
        side_lanes=int(rng.choice([1, 2], p=[0.8, 0.2])),
        main_speed=float(rng.choice([11.11, 13.89, 16.67])),
        side_speed=float(rng.choice([8.33, 11.11, 13.89])),
    )


def grid_sources(layout: GridLayout) -> tuple[str, str]:
    """(nodes XML, edges XML) of a grid for netconvert: junction ``J{c}_{r}`` at column c,
    row r; the fringe nodes W, E (rows) and S, N (columns)."""
    cols, rows, bx, by = layout.columns, layout.rows, layout.block_x, layout.block_y
    nodes: dict[str, tuple[float, float]] = {}
    for c in range(cols):
        for r in range(rows):
            nodes[f"J{c}_{r}"] = (c * bx, r * by)
    for r in range(rows):
        nodes[f"W{r}"] = (-layout.approach, r * by)
        nodes[f"E{r}"] = ((cols - 1) * bx + layout.approach, r * by)
    for c in range(cols):
        nodes[f"S{c}"] = (c * bx, -layout.approach)
        nodes[f"N{c}"] = (c * bx, (rows - 1) * by + layout.approach)
    roads: list[tuple[str, str, int, int, float]] = []  # from, to, lanes, priority, speed
    main = (layout.main_lanes, 2, layout.main_speed)  # the roads along x have priority
    side = (layout.side_lanes, 1, layout.side_speed)
    for r in range(rows):
        chain = [f"W{r}", *(f"J{c}_{r}" for c in range(cols)), f"E{r}"]
        roads += [(a, b, *main) for a, b in itertools.pairwise(chain)]
    for c in range(cols):
        chain = [f"S{c}", *(f"J{c}_{r}" for r in range(rows)), f"N{c}"]
        roads += [(a, b, *side) for a, b in itertools.pairwise(chain)]
    header = f"<!-- {FAMILY}-v{VERSION} seed {layout.seed} -->"
    node_xml = [f'    <node id="{name}" x="{x:.3f}" y="{y:.3f}" type="priority"/>'
                for name, (x, y) in nodes.items()]  # fmt: skip
    edge_xml = [
        f'    <edge id="{f}_{t}" from="{f}" to="{t}" priority="{priority}" '
        f'numLanes="{lanes}" speed="{speed}"/>'
        for a, b, lanes, priority, speed in roads
        for f, t in ((a, b), (b, a))
    ]
    return (
        "\n".join(["<nodes>", header, *node_xml, "</nodes>"]) + "\n",
        "\n".join(["<edges>", header, *edge_xml, "</edges>"]) + "\n",
    )


def generated_grid(seed: int) -> Path:
    """The net of ``seed``, built on first use and cached."""
    layout = draw_grid(seed)
    return cached_net(
        f"{FAMILY}-v{VERSION}", seed,
        lambda out: build_plain_net(*grid_sources(layout), out, f"{FAMILY} seed {seed}"),
    )  # fmt: skip


def parse_grid(text: str) -> int | None:
    """The seed of ``random-grid:SEED`` or ``random-grid-v0:SEED``; None otherwise."""
    member = parse_instance(text, FAMILY, (VERSION,))
    return None if member is None else member[1]
