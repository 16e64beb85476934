"""Traffic demand: the paper's random generator (Sec. IV-B/C), real 15-minute counts, CAV flags.

A demand episode is a list of vehicles (route, scheduled spawn time, a uniform draw ``u``).
A vehicle is a CAV at CAV rate ``p`` iff ``u < p``: one episode therefore has the same spawn
times and routes at every CAV rate, and the CAV set grows with the rate. Everything comes from
one seed, and the route file written from it is byte-identical for the same seed.
"""

from __future__ import annotations

import csv
import hashlib
import math
import re
from dataclasses import dataclass, replace
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np

from cvtsc_bench.errors import CvtscError
from cvtsc_bench.network import Route, parse_xml

DENSITY_LEVELS: tuple[tuple[float, float], ...] = (
    (0, 1000),
    (500, 1500),
    (1000, 2000),
    (1500, 2500),
    (2000, 3000),
)
"""The paper's five test density levels (total v/h)."""

MAX_FLOW_CHANGE = 1500.0
"""Training episodes: |F_end - F_begin| is at most this (v/h)."""

# Both vehicle types share one driver model: only the courtesy commands tell them apart.
VEHICLE_TYPE_ATTRS = 'length="5" minGap="2.5" accel="2.6" decel="4.5" sigma="0.5" maxSpeed="50"'
VEHICLE_SPACING = 7.5
"""length + minGap of the shipped vehicle types: a jammed lane holds one vehicle per 7.5 m."""
SUMO_DEFAULT_TYPES = ("DEFAULT_VEHTYPE", "DEFAULT_PEDTYPE", "DEFAULT_BIKETYPE", "DEFAULT_TAXITYPE")
CAV_TYPE = "cav"
HV_TYPE = "hv"


@dataclass(frozen=True)
class DemandVehicle:
    """One scheduled vehicle of a demand episode."""

    id: str
    route: str
    depart: float
    cav_draw: float
    """Uniform in [0, 1): the vehicle is a CAV at rate p iff cav_draw < p."""

    def is_cav(self, cav_rate: float) -> bool:
        return self.cav_draw < cav_rate


@dataclass(frozen=True)
class DemandEpisode:
    """The vehicles of one episode, sorted by spawn time, and how they were drawn."""

    vehicles: tuple[DemandVehicle, ...]
    duration: float
    description: str


@dataclass(frozen=True)
class DemandSpec:
    """What ``--demand`` asked for: a random range, the training generator, or real counts."""

    kind: str
    """``range`` (test generator), ``train`` (training generator) or ``counts``."""
    low: float = 0.0
    high: float = 3000.0
    period: str = ""

    @property
    def label(self) -> str:
        if self.kind == "counts":
            return self.period
        if self.kind == "train":
            return f"train:{self.low:g}-{self.high:g}"
        return f"{self.low:g}-{self.high:g}"


_RANGE = re.compile(r"^\s*(\d+(?:\.\d+)?)\s*-\s*(\d+(?:\.\d+)?)\s*$")


def parse_demand(text: str, periods: tuple[str, ...] = ()) -> DemandSpec:
    """Parse ``1000-2000``, ``train``, ``train:0-3000`` or a counts period such as ``morning``."""
    raw = text.strip()
    if raw in periods:
        return DemandSpec(kind="counts", period=raw)
    kind = "range"
    if raw.startswith("train"):
        kind, raw = "train", raw[len("train") :].lstrip(":") or "0-3000"
    match = _RANGE.match(raw)
    if not match:
        extra = f" or one of: {', '.join(periods)}" if periods else ""
        raise CvtscError(
            f"malformed demand {text!r}: expected a flow range such as 1000-2000 (v/h), "
            f"'train'{extra}"
        )
    low, high = float(match.group(1)), float(match.group(2))
    if low > high:
        raise CvtscError(f"malformed demand {text!r}: the lower flow exceeds the upper one")
    return DemandSpec(kind=kind, low=low, high=high)


def _rngs(seed: int) -> tuple[np.random.Generator, np.random.Generator]:
    """Independent streams for arrivals and CAV draws, both from one seed."""
    arrivals, cavs = np.random.SeedSequence(seed).spawn(2)
    return np.random.default_rng(arrivals), np.random.default_rng(cavs)


def _split_uniformly(total: float, n: int, rng: np.random.Generator) -> np.ndarray:
    """n non-negative flows, uniform on the simplex, that sum to ``total``."""
    return rng.dirichlet(np.ones(n)) * total


def _poisson_linear(
    begin: float, end: float, duration: float, rng: np.random.Generator
) -> np.ndarray:
    """Arrival times of a Poisson process whose rate (v/h) goes linearly from begin to end."""
    peak = max(begin, end) / 3600.0
    if peak <= 0:
        return np.empty(0)
    n = rng.poisson(peak * duration)
    times = np.sort(rng.uniform(0.0, duration, size=n))
    rate = (begin + (end - begin) * times / duration) / 3600.0
    keep = rng.uniform(0.0, 1.0, size=n) * peak < rate  # thinning
    return times[keep]


def _even_linear(begin: float, end: float, duration: float, rng: np.random.Generator) -> np.ndarray:
    """Arrival times evenly spaced under a rate (v/h) going linearly from begin to end: the
    k-th vehicle comes when the expected count reaches k + u (u uniform once per route), as
    SUMO's own ``<flow vehsPerHour>`` inserts vehicles at a steady headway."""
    b, e = begin / 3600.0, end / 3600.0
    total = (b + e) / 2.0 * duration
    targets = np.arange(rng.uniform(0.0, 1.0), total, 1.0)
    a = (e - b) / (2.0 * duration)  # expected count N(t) = a t^2 + b t
    if abs(a) < 1e-15:
        return targets / b if b > 0 else np.empty(0)
    return (-b + np.sqrt(np.maximum(b * b + 4.0 * a * targets, 0.0))) / (2.0 * a)


ARRIVALS = {"poisson": _poisson_linear, "even": _even_linear}
"""How a route's arrivals are drawn under its flow: a Poisson process (the default) or
evenly spaced (a scenario's ``[demand] arrivals``)."""


def random_flows(
    spec: DemandSpec, n_routes: int, rng: np.random.Generator
) -> tuple[float, float, np.ndarray, np.ndarray]:
    """Draw F_begin, F_end and the per-route begin/end flows (paper Sec. IV-B/C)."""
    if spec.kind == "train":
        F_begin = rng.uniform(spec.low, spec.high)
        F_end = rng.uniform(
            max(spec.low, F_begin - MAX_FLOW_CHANGE), min(spec.high, F_begin + MAX_FLOW_CHANGE)
        )
    else:  # test levels: begin and end drawn independently in the range
        F_begin = rng.uniform(spec.low, spec.high)
        F_end = rng.uniform(spec.low, spec.high)
    return (
        F_begin,
        F_end,
        _split_uniformly(F_begin, n_routes, rng),
        _split_uniformly(F_end, n_routes, rng),
    )


def _assemble(
    arrivals: list[tuple[float, str]], cav_rng: np.random.Generator, duration: float, text: str
) -> DemandEpisode:
    arrivals.sort()
    draws = cav_rng.uniform(0.0, 1.0, size=len(arrivals))
    vehicles = tuple(
        DemandVehicle(id=f"v{k:05d}", route=route, depart=round(t, 2), cav_draw=float(u))
        for k, ((t, route), u) in enumerate(zip(arrivals, draws, strict=True))
    )
    return DemandEpisode(vehicles=vehicles, duration=duration, description=text)


def random_demand(
    routes: tuple[Route, ...],
    spec: DemandSpec,
    duration: float,
    seed: int,
    arrivals_kind: str = "poisson",
) -> DemandEpisode:
    """One episode of the paper's generator over ``routes`` (``arrivals_kind``: see
    :data:`ARRIVALS`)."""
    rng, cav_rng = _rngs(seed)
    F_begin, F_end, begins, ends = random_flows(spec, len(routes), rng)
    draw = ARRIVALS[arrivals_kind]
    arrivals: list[tuple[float, str]] = []
    for route, b, e in zip(routes, begins, ends, strict=True):
        arrivals.extend((float(t), route.name) for t in draw(b, e, duration, rng))
    text = f"{spec.label} v/h: F_begin={F_begin:.0f}, F_end={F_end:.0f}"
    return _assemble(arrivals, cav_rng, duration, text)


@dataclass(frozen=True)
class CountTable:
    """15-minute counts per direction for named periods (e.g. morning, afternoon)."""

    interval: float
    periods: dict[str, list[dict[str, int]]]
    """period -> one {direction: count} per interval, in time order."""

    def duration(self, period: str) -> float:
        return self.interval * len(self.periods[period])


def load_counts(path: Path) -> CountTable:
    """Read a counts CSV with columns ``period, start, <direction>...`` (one row per interval)."""
    periods: dict[str, list[dict[str, int]]] = {}
    with open(path, newline="") as fh:
        reader = csv.DictReader(line for line in fh if not line.startswith("#"))
        fields = reader.fieldnames or []
        directions = [f for f in fields if f not in ("period", "start")]
        for row in reader:
            periods.setdefault(row["period"], []).append({d: int(row[d]) for d in directions})
    return CountTable(interval=900.0, periods=periods)


def counts_demand(
    routes: tuple[Route, ...], table: CountTable, period: str, seed: int
) -> DemandEpisode:
    """Poisson arrivals at the piecewise-constant rates of real 15-minute counts."""
    rng, cav_rng = _rngs(seed)
    names = {r.name for r in routes}
    intervals = table.periods[period]
    missing = sorted(set(intervals[0]) - names)
    if missing:
        raise CvtscError(f"count directions {', '.join(missing)} are not routes of this net")
    arrivals: list[tuple[float, str]] = []
    for k, counts in enumerate(intervals):
        start = k * table.interval
        for direction in sorted(counts):
            n = rng.poisson(counts[direction])
            times = start + rng.uniform(0.0, table.interval, size=n)
            arrivals.extend((float(t), direction) for t in times)
    text = f"{period} counts ({len(intervals)} x 15 min)"
    return _assemble(arrivals, cav_rng, table.duration(period), text)


def episode_demand(
    routes: tuple[Route, ...],
    spec: DemandSpec,
    counts: CountTable | None,
    duration: float,
    seed: int,
    arrivals_kind: str = "poisson",
) -> DemandEpisode:
    """One episode's vehicles for ``spec``: the generator's, or real counts cut to
    ``duration`` (a shorter run takes the first part of the counts)."""
    if spec.kind != "counts":
        return random_demand(routes, spec, duration, seed, arrivals_kind)
    if counts is None:
        raise CvtscError(f"demand {spec.label!r} needs counts and this scenario has none")
    episode = counts_demand(routes, counts, spec.period, seed)
    if episode.duration > duration:
        kept = tuple(v for v in episode.vehicles if v.depart < duration)
        episode = replace(episode, vehicles=kept, duration=duration)
    return episode


def is_cav_in_route_file(
    vid: str, vtype: str, seed: int, cav_rate: float | None, cav_types: tuple[str, ...]
) -> bool:
    """Whether a vehicle of a user's route file is a CAV: by its vType when no CAV rate is
    given, else a draw from a hash of (episode seed, vehicle id), the same in every run."""
    if cav_rate is None:
        return vtype in cav_types
    digest = hashlib.blake2b(f"{seed}:{vid}".encode(), digest_size=8).digest()
    return int.from_bytes(digest, "big") / 2**64 < cav_rate


def vehicle_type_attributes(overrides: tuple[tuple[str, str], ...] = ()) -> str:
    """The shipped vehicle types' attributes, with a scenario's ``[vehicles]`` overrides
    (SUMO vType attributes, e.g. ``jmTimegapMinor``) replacing or adding to them."""
    if not overrides:
        return VEHICLE_TYPE_ATTRS
    attrs = dict(re.findall(r'(\w+)="([^"]*)"', VEHICLE_TYPE_ATTRS))
    attrs.update(overrides)
    return " ".join(f"{k}={quoteattr(v)}" for k, v in attrs.items())


def write_route_file(
    path: Path,
    episode: DemandEpisode,
    routes: tuple[Route, ...],
    cav_rate: float,
    vehicle_attributes: tuple[tuple[str, str], ...] = (),
    depart_speed: str = "max",
) -> None:
    """Write a SUMO route file (deterministic bytes) for ``episode`` at ``cav_rate``;
    ``vehicle_attributes``: the scenario's vType overrides; ``depart_speed``: SUMO's
    ``departSpeed`` of every vehicle."""
    attrs = vehicle_type_attributes(vehicle_attributes)
    lines = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f"<!-- cvtsc-bench demand: {episode.description}; CAV rate {cav_rate:g} -->",
        "<routes>",
        f'    <vType id="{HV_TYPE}" {attrs} color="0.2,0.4,1"/>',
        f'    <vType id="{CAV_TYPE}" {attrs} color="0.1,0.8,0.2"/>',
    ]
    used = {v.route for v in episode.vehicles}
    for r in routes:
        if r.name in used:
            lines.append(
                f"    <route id={quoteattr(r.name)} edges={quoteattr(' '.join(r.edges))}/>"
            )
    for v in episode.vehicles:
        vtype = CAV_TYPE if v.is_cav(cav_rate) else HV_TYPE
        lines.append(
            f'    <vehicle id="{v.id}" type="{vtype}" route={quoteattr(v.route)} '
            f'depart="{v.depart:.2f}" departLane="best" departSpeed={quoteattr(depart_speed)}/>'
        )
    lines.append("</routes>")
    tmp = path.with_name(path.name + ".part")
    tmp.write_text("\n".join(lines) + "\n")
    tmp.replace(path)


def read_route_file(path: Path, network) -> dict[str, tuple[float, str, tuple[str, ...]]]:
    """Vehicles of a user route file: id -> (scheduled depart, vType, route edges).

    Checks that every referenced edge exists in ``network``. ``<flow>`` elements are accepted
    (their vehicles are registered when SUMO inserts them); trips get their route from SUMO.
    """
    if not Path(path).is_file():
        raise CvtscError(f"route file not found: {path}")
    root = parse_xml(Path(path), "route file").getroot()
    edges_ok = network.edge_ids

    def check(edges: tuple[str, ...], who: str) -> tuple[str, ...]:
        unknown = [e for e in edges if e not in edges_ok]
        if unknown:
            raise CvtscError(
                f"route file {Path(path).name}: {who} uses edge(s) not in the net: "
                f"{', '.join(unknown[:5])}"
            )
        return edges

    known_types = {t.get("id") for t in root.iter("vType")} | set(SUMO_DEFAULT_TYPES)
    named_routes: dict[str, tuple[str, ...]] = {}
    for route in root.iter("route"):
        if route.get("id"):
            named_routes[route.get("id", "")] = check(
                tuple(route.get("edges", "").split()), f"route {route.get('id')}"
            )
    vehicles: dict[str, tuple[float, str, tuple[str, ...]]] = {}
    for element in root:
        if element.tag not in ("vehicle", "trip", "flow"):
            continue
        vid = element.get("id", "")
        who = f"{element.tag} {vid}"
        vtype = element.get("type", "DEFAULT_VEHTYPE")
        if vtype not in known_types:
            raise CvtscError(f"route file {Path(path).name}: {who} uses unknown vType {vtype!r}")
        if element.tag == "trip" or (element.tag == "flow" and element.get("from")):
            ends = tuple(e for e in (element.get("from"), element.get("to")) if e)
            check(ends, who)
            edges: tuple[str, ...] = ()
        else:
            inner = element.find("route")
            if inner is not None:
                edges = check(tuple(inner.get("edges", "").split()), who)
            elif element.get("route") in named_routes:
                edges = named_routes[element.get("route", "")]
            else:
                raise CvtscError(
                    f"route file {Path(path).name}: {who} has no route "
                    f"(unknown route id {element.get('route')!r})"
                )
        if element.tag == "flow":
            continue  # vehicles registered at insertion
        try:
            depart = float(element.get("depart", "nan"))
        except ValueError:
            continue  # 'triggered' and similar: registered at insertion
        if math.isnan(depart):
            continue
        vehicles[vid] = (depart, vtype, edges)
    return vehicles
