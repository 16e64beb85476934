"""``random-junction``: a family of junction nets in which a seed picks the net.

A seed draws a :class:`JunctionLayout`: one to three priority junctions along a main road,
three or four legs each at varied angles, one or two lanes per approach, optional turn
pockets, and which road has priority. :func:`plain_sources` writes it as netconvert's plain
XML, :func:`generated_net` builds it once and caches it (the same seed gives the same net),
and :func:`generated_scenario` makes it a scenario. Demand is the generic fringe-route demand
of any net (``--demand`` is the total inflow).

Seeds from :data:`HELD_OUT_SEEDS` on are kept out of training: they measure zero-shot results.

Every version of the family draws the same layouts (:data:`DRAW_VERSION`):
``random-junction-v0`` without the clearances, as first published; ``random-junction-v1``
as a user's net runs, both clearances on (``scenario.generated_scenario``);
``random-junction-v2`` as v1, its nets built with netconvert's ``roadCenter`` lane spread
(:data:`NET_BUILDS`). Under the default spread a turn pocket widens its approach outwards,
so the main road's straight moves a lane sideways inside the junction, into the opposite
left turner's waiting place, and SUMO itself collides there under plain road signs
(``experiments/pocket_collisions.py``). Nets without turn pockets are the same in v0-v2.
``random-junction-v3`` (the newest, what ``random-junction:SEED`` names) as v2, with the
internal junctions (where a turning vehicle waits inside the junction for the traffic it
yields to) placed for a 2.5 m wide vehicle instead of netconvert's 1.8 m: at 1.8 m a main-road
left turner can drive into a side-road vehicle waiting at such a point, under plain road
signs too (``experiments/internal_junction_width.py``).
"""

from __future__ import annotations

import itertools
import math
import os
import re
import subprocess
import tempfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from cvtsc_bench.errors import CvtscError

FAMILY = "random-junction"
VERSIONS = (0, 1, 2, 3)
VERSION = VERSIONS[-1]
"""The family's newest version (``random-junction:SEED``)."""
VERSION_NAMES = tuple(f"{FAMILY}-v{v}" for v in VERSIONS)
"""``random-junction-v0`` and on: what names one version."""
DRAW_VERSION = 0
"""The draw of the layouts (:func:`draw_layout`), which every version shares."""
INTERNAL_JUNCTION_WIDTH = 2.5
"""m: the vehicle width for which build 2 places the internal junctions (netconvert: 1.8)."""
NET_BUILDS: dict[int, tuple[str, ...]] = {
    0: (),
    1: ("--default.spreadtype", "roadCenter"),
    2: ("--default.spreadtype", "roadCenter",
        "--internal-junctions.vehicle-width", f"{INTERNAL_JUNCTION_WIDTH:g}"),
}  # fmt: skip
"""netconvert options of each build of the nets beside :data:`NETCONVERT_OPTIONS`: 0 the
default lane spread (``right``), 1 ``roadCenter`` (turn pockets widen the road on both sides
of its centre line; nets without pockets come out the same), 2 as 1 with the internal
junctions placed for a wider vehicle (:data:`INTERNAL_JUNCTION_WIDTH`)."""
NET_BUILD_OF_VERSION = {0: 0, 1: 0, 2: 1, 3: 2}
"""The build of the nets each version of the family runs."""
HELD_OUT_SEEDS = 1_000_000
"""Seeds at or above this are held out: training refuses them, zero-shot results use them."""
NETCONVERT_OPTIONS = ("--no-turnarounds", "true", "--offset.disable-normalization", "true")


@dataclass(frozen=True)
class JunctionLayout:
    """The shape of one generated net, all drawn from its seed."""

    seed: int
    spacing: float
    """m between neighbouring junctions along the main road."""
    approach: float
    """m of each road from the outermost junctions to the net's edge."""
    side_legs: tuple[tuple[float, ...], ...]
    """Per junction, the bearings (degrees, counterclockwise from the main road's direction
    of increasing x) of its side legs: one leg for a T, two for a four-way."""
    main_lanes: int
    side_lanes: int
    main_speed: float
    side_speed: float
    side_has_priority: bool
    """A single four-way whose crossing road has priority (the 'main road' yields)."""
    turn_pockets: float
    """Length (m) of an extra lane on the main road before each junction (netconvert gives
    it turns); 0: none."""

    @property
    def junctions(self) -> int:
        return len(self.side_legs)


def draw_layout(seed: int) -> JunctionLayout:
    """The layout of seed ``seed`` (a pure function of it)."""
    if seed < 0:
        raise CvtscError(f"{FAMILY} seeds are non-negative integers, not {seed}")
    rng = np.random.default_rng([DRAW_VERSION, seed])
    count = int(rng.choice([1, 2, 3], p=[0.6, 0.25, 0.15]))
    legs: list[tuple[float, ...]] = []
    for _ in range(count):
        north = 90.0 + float(rng.uniform(-20.0, 20.0))
        south = 270.0 + float(rng.uniform(-20.0, 20.0))
        shape = rng.choice(["north", "south", "both"], p=[0.3, 0.3, 0.4])
        legs.append({"north": (north,), "south": (south,), "both": (north, south)}[str(shape)])
    four_way_alone = count == 1 and len(legs[0]) == 2
    return JunctionLayout(
        seed=seed,
        spacing=float(rng.uniform(200.0, 350.0)),
        approach=float(rng.uniform(200.0, 350.0)),
        side_legs=tuple(legs),
        main_lanes=int(rng.choice([1, 2], p=[0.6, 0.4])),
        side_lanes=int(rng.choice([1, 2], p=[0.8, 0.2])),
        main_speed=float(rng.choice([11.11, 13.89, 16.67])),
        side_speed=float(rng.choice([8.33, 11.11, 13.89])),
        side_has_priority=bool(four_way_alone and rng.random() < 0.3),
        turn_pockets=float(rng.uniform(30.0, 60.0)) if rng.random() < 0.3 else 0.0,
    )


LAYOUT_FEATURES = (
    "single", "chain", "three-legs-only", "four-ways-only", "mixed-legs",
    "two-main-lanes", "two-side-lanes", "crossing-priority", "turn-pockets",
)  # fmt: skip
"""What :func:`layout_features` can name: one junction or more; every junction a T, every one
a four-way, or both kinds; two lanes on the main or on the side roads; a crossing road with
priority; turn pockets."""


def layout_features(layout: JunctionLayout) -> frozenset[str]:
    """The :data:`LAYOUT_FEATURES` that ``layout`` has."""
    legs = {len(side) for side in layout.side_legs}
    found = {
        "single": layout.junctions == 1,
        "chain": layout.junctions > 1,
        "three-legs-only": legs == {1},
        "four-ways-only": legs == {2},
        "mixed-legs": legs == {1, 2},
        "two-main-lanes": layout.main_lanes == 2,
        "two-side-lanes": layout.side_lanes == 2,
        "crossing-priority": layout.side_has_priority,
        "turn-pockets": layout.turn_pockets > 0,
    }
    return frozenset(name for name, present in found.items() if present)


def seeds_with_features(low: int, high: int, wanted: tuple[str, ...]) -> tuple[int, ...]:
    """The seeds from ``low`` to ``high`` (both included) whose layout matches at least one
    of the ``wanted`` alternatives; an alternative is a feature or several joined by ``+``,
    all of which the layout must have (``single+four-ways-only``)."""
    alternatives = [frozenset(w.split("+")) for w in wanted]
    unknown = sorted(set().union(*alternatives) - set(LAYOUT_FEATURES))
    if unknown:
        raise CvtscError(f"unknown layout feature(s) {', '.join(unknown)}; "
                         f"known: {', '.join(LAYOUT_FEATURES)}")  # fmt: skip
    found = ((s, layout_features(draw_layout(s))) for s in range(low, high + 1))
    return tuple(s for s, features in found if any(a <= features for a in alternatives))


def plain_sources(
    layout: JunctionLayout, rotate: float = 0.0, mirror: bool = False, prefix: str = ""
) -> tuple[str, str]:
    """(nodes XML, edges XML) of a layout for netconvert.

    ``rotate`` (degrees, about the origin), ``mirror`` (y -> -y) and ``prefix`` (put before
    every id) give the same junctions placed or named otherwise: what the layout-free
    observation must not notice."""
    nodes: dict[str, tuple[float, float]] = {}
    xs = [k * layout.spacing for k in range(layout.junctions)]
    nodes["W"] = (-layout.approach, 0.0)
    nodes["E"] = (xs[-1] + layout.approach, 0.0)
    for k, x in enumerate(xs):
        nodes[f"J{k}"] = (x, 0.0)
        for leg, bearing in enumerate(layout.side_legs[k]):
            rad = math.radians(bearing)
            nodes[f"J{k}L{leg}"] = (x + layout.approach * math.cos(rad),
                                    layout.approach * math.sin(rad))  # fmt: skip
    main_priority, side_priority = (1, 2) if layout.side_has_priority else (2, 1)
    roads: list[tuple[str, str, int, int, float]] = []  # from, to, lanes, priority, speed
    chain = ["W", *(f"J{k}" for k in range(layout.junctions)), "E"]
    for a, b in itertools.pairwise(chain):
        roads.append((a, b, layout.main_lanes, main_priority, layout.main_speed))
    for k in range(layout.junctions):
        for leg in range(len(layout.side_legs[k])):
            roads.append((f"J{k}L{leg}", f"J{k}", layout.side_lanes, side_priority,
                          layout.side_speed))  # fmt: skip
    cos_r, sin_r = math.cos(math.radians(rotate)), math.sin(math.radians(rotate))
    node_lines = []
    for name, (x, y) in nodes.items():
        if mirror:
            y = -y
        x, y = x * cos_r - y * sin_r, x * sin_r + y * cos_r
        node_lines.append(
            f'    <node id="{prefix}{name}" x="{x:.3f}" y="{y:.3f}" type="priority"/>'
        )
    edge_lines = []
    for a, b, lanes, priority, speed in roads:
        for f, t in ((a, b), (b, a)):
            attributes = (
                f'id="{prefix}{f}_{t}" from="{prefix}{f}" to="{prefix}{t}" '
                f'priority="{priority}" numLanes="{lanes}" speed="{speed}"'
            )
            pocket = layout.turn_pockets and lanes == layout.main_lanes and t.startswith("J")
            if pocket and "L" not in f:
                after = " ".join(str(i) for i in range(lanes + 1))
                split = f'<split pos="-{layout.turn_pockets:.1f}" lanes="{after}"/>'
                edge_lines.append(f"    <edge {attributes}>{split}</edge>")
            else:
                edge_lines.append(f"    <edge {attributes}/>")
    header = f"<!-- {FAMILY}-v{DRAW_VERSION} seed {layout.seed} -->"
    return (
        "\n".join(["<nodes>", header, *node_lines, "</nodes>"]) + "\n",
        "\n".join(["<edges>", header, *edge_lines, "</edges>"]) + "\n",
    )


def build_net(layout: JunctionLayout, out: Path, build: int = 0, **placement: object) -> Path:
    """Build a layout's net with netconvert into ``out`` as build ``build`` of
    :data:`NET_BUILDS` (``placement``: see plain_sources; a mirrored net drives on the
    left, so that it is the mirror image of the traffic too)."""
    nodes, edges = plain_sources(layout, **placement)  # type: ignore[arg-type]
    options = [*NETCONVERT_OPTIONS, *NET_BUILDS[build]]
    if placement.get("mirror"):
        options += ["--lefthand", "true"]
    return build_plain_net(nodes, edges, out, f"{FAMILY} seed {layout.seed}", tuple(options))


def build_plain_net(
    nodes: str, edges: str, out: Path, what: str, options: tuple[str, ...] = NETCONVERT_OPTIONS
) -> Path:
    """Build a net from plain nodes and edges XML with netconvert into ``out``, the same bytes
    for the same input; ``what`` names it in an error."""
    from cvtsc_bench.sumo_home import sumo_binary

    with tempfile.TemporaryDirectory(prefix="cvtsc-gen-") as tmp:
        (Path(tmp) / "net.nod.xml").write_text(nodes)
        (Path(tmp) / "net.edg.xml").write_text(edges)
        cmd = [
            sumo_binary("netconvert"), "--node-files", "net.nod.xml", "--edge-files",
            "net.edg.xml", *options, "--no-warnings", "true", "-o", "net.net.xml",
        ]  # fmt: skip
        done = subprocess.run(cmd, cwd=tmp, capture_output=True, text=True)
        if done.returncode != 0:
            raise CvtscError(f"netconvert failed for {what}: {done.stderr.strip()[:300]}")
        text = (Path(tmp) / "net.net.xml").read_text()
    # without the build time (the file names in its header are fixed): one seed, one file
    Path(out).write_text(re.sub(r"generated on \S+ by", "generated by", text, count=1))
    return Path(out)


def cache_folder(family: str) -> Path:
    """Where a family's generated nets are kept: under ``$CVTSC_BENCH_CACHE`` or the user's
    cache folder."""
    root = os.environ.get("CVTSC_BENCH_CACHE") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache"), "cvtsc-bench"
    )
    return Path(root) / family


def cached_net(family: str, seed: int, build: Callable[[Path], object]) -> Path:
    """Member ``seed`` of ``family`` (a cache folder's name, :func:`net_family`), made by
    ``build(path)`` on first use and cached (written atomically, so that parallel workers
    never read half a file)."""
    path = cache_folder(family) / f"{seed}.net.xml"
    if not path.is_file():
        path.parent.mkdir(parents=True, exist_ok=True)
        part = path.with_name(f"{path.name}.{os.getpid()}.part")
        try:
            build(part)
            part.replace(path)
        finally:
            part.unlink(missing_ok=True)
    return path


def net_family(build: int) -> str:
    """The cache folder's name of a build of the nets (build 0 keeps its first name)."""
    return f"{FAMILY}-v0" if build == 0 else f"{FAMILY}-build{build}"


def generated_net(seed: int, version: int = VERSION) -> Path:
    """The net of ``seed`` in version ``version`` of the family, built on first use and
    cached."""
    build = NET_BUILD_OF_VERSION[version]
    return cached_net(net_family(build), seed, lambda out: build_net(draw_layout(seed), out, build))


def parse_instance(
    text: str, family: str = FAMILY, versions: tuple[int, ...] = VERSIONS
) -> tuple[int, int] | None:
    """``(version, seed)`` of ``random-junction:SEED`` (the newest version) or
    ``random-junction-vN:SEED`` (of ``family`` at one of ``versions``); None otherwise."""
    name, sep, seed = text.partition(":")
    named = {f"{family}-v{v}": v for v in versions}
    if not sep or (name != family and name not in named):
        if name.startswith(family + "-v") and sep:
            have = ", ".join(named)
            raise CvtscError(f"{name} does not exist; {family} has {have}")
        return None
    if not seed.isdigit():
        raise CvtscError(f"{text}: the part after ':' is the seed, a non-negative integer")
    return named.get(name, max(versions)), int(seed)
