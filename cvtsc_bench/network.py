"""Reading a SUMO net: controllable intersections, their movements, courtesy actions and zones.

Everything the env needs to know about a junction is derived here from the ``.net.xml`` alone,
so any SUMO net works the same way as the shipped scenarios:

* an **intersection** (agent) is a junction of type ``priority`` with at least one yielding
  connection in its ``<request>`` rows;
* a **movement** is an (incoming edge, outgoing edge) pair through it;
* each **action** is the set of movements one yielding movement must yield to, read from the
  junction's response matrix, plus the empty action 0, duplicates removed;
* the **zone** is every lane within ``zone_range`` metres along the road from the junction
  centre, split into lane segments with a capacity each (the observation layout).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

from cvtsc_bench.errors import CvtscError


@dataclass(frozen=True)
class Movement:
    """One way through an intersection: from an incoming edge to an outgoing edge."""

    index: int
    name: str
    from_edge: str
    to_edge: str
    main_road: bool
    """True when ``from_edge`` has the highest priority among the junction's incoming edges."""
    yields_to: frozenset[int]
    """Indices of the movements this one must yield to (empty for a priority movement)."""


@dataclass(frozen=True)
class LaneSegment:
    """A lane (or the part of it inside the zone); the unit of the observation layout."""

    lane: str
    kind: Literal["approach", "internal"]
    length: float
    """Length of the lane (not clipped to the zone)."""
    offset: float
    """approach: distance from the lane's end to the stop line; internal: distance from the
    stop line to the start of this internal lane."""
    centre_offset: float
    """approach: distance from the stop line of this approach to the junction centre."""
    capacity: int
    """Most vehicles the segment holds in a jam (slots in the observation)."""


@dataclass(frozen=True)
class Intersection:
    """A controllable junction: an agent of the env."""

    id: str
    x: float
    y: float
    movements: tuple[Movement, ...]
    actions: tuple[frozenset[int], ...]
    """Action k halts CAVs on these movement indices; action 0 is always the empty set."""
    segments: tuple[LaneSegment, ...]
    incoming_edges: frozenset[str]
    outgoing_edges: frozenset[str]
    internal_movement: dict[str, int] = field(hash=False, compare=False)
    """Internal lane id -> the movement it belongs to."""
    tls_links: tuple[int, ...] = ()
    """Signalized variant only: the movement index of each traffic-light link index."""
    tls_id: str = ""
    """Signalized variant only: the traffic light controlling this junction."""

    @property
    def signal_phases(self) -> tuple[frozenset[int], ...]:
        """Green phases for the signalized variant, derived from the road's own rules.

        1. every main-road movement that yields to no other main-road movement;
        2. for each main-road movement that does (a left turn), a protected phase with the
           main-road movements compatible with it;
        3. one phase per side-road approach with all its movements.

        No phase holds a permissive (yielding) main-road turn: in SUMO a permissive left-turner
        waiting inside the junction collided with amber runners at the next phase change.
        """
        main = [m for m in self.movements if m.main_road]
        main_ids = {m.index for m in main}
        phases: list[frozenset[int]] = [
            frozenset(m.index for m in main if not (m.yields_to & main_ids))
        ]
        for turn in (m for m in main if m.yields_to):
            compatible = {
                m.index
                for m in main
                if m.index not in turn.yields_to and turn.index not in m.yields_to
            }
            phases.append(frozenset(compatible | {turn.index}))
        for edge in sorted({m.from_edge for m in self.movements if not m.main_road}):
            phases.append(frozenset(m.index for m in self.movements if m.from_edge == edge))
        unique: list[frozenset[int]] = []
        for phase in phases:
            if phase and phase not in unique:
                unique.append(phase)
        return tuple(unique)

    def phase_names(self) -> list[str]:
        return [
            "(" + ", ".join(self.movements[i].name for i in sorted(p)) + ")"
            for p in self.signal_phases
        ]

    def movement_index(self, from_edge: str, to_edge: str) -> int | None:
        """Index of the movement ``from_edge -> to_edge``, or None if there is none."""
        for m in self.movements:
            if m.from_edge == from_edge and m.to_edge == to_edge:
                return m.index
        return None

    def action_names(self) -> list[str]:
        """Readable names such as ``()`` or ``(W-E, W-S)``, one per action."""
        return [
            "(" + ", ".join(self.movements[i].name for i in sorted(a)) + ")" for a in self.actions
        ]


@dataclass(frozen=True)
class Route:
    """An origin-destination path over the net (edge ids), named ``ORIGIN-DESTINATION``."""

    name: str
    edges: tuple[str, ...]


@dataclass
class Network:
    """A parsed net: its controllable intersections and its origin-destination routes."""

    path: Path
    intersections: tuple[Intersection, ...]
    routes: tuple[Route, ...]
    edge_ids: frozenset[str]
    lane_shapes: dict[str, list[tuple[float, float]]]
    lane_widths: dict[str, float]
    bounds: tuple[float, float, float, float]

    def intersection(self, junction_id: str) -> Intersection:
        for inter in self.intersections:
            if inter.id == junction_id:
                return inter
        raise KeyError(junction_id)


def load_network(
    net_path: str | Path,
    zone_range: float = 150.0,
    vehicle_spacing: float = 7.5,
    agents: list[str] | None = None,
    signalized: bool = False,
) -> Network:
    """Parse ``net_path`` into a :class:`Network`.

    ``vehicle_spacing`` (vehicle length plus minimum gap) sets each segment's capacity;
    ``agents`` restricts the controllable junctions to these ids (default: all eligible).
    ``signalized``: the net is a scenario's signalized variant, whose agents are its
    traffic-light junctions (``agents`` then names them).
    Raises :class:`CvtscError` with one clear line for a missing, corrupt or uncontrollable net.
    """
    import sumolib

    path = Path(net_path)
    if not path.is_file():
        raise CvtscError(f"net file not found: {path}")
    try:
        ET.parse(path)  # a quick well-formedness check gives a readable error
        net = sumolib.net.readNet(str(path), withInternal=True)
    except ET.ParseError as exc:
        raise CvtscError(f"net file {path} is not valid XML: {exc}") from None
    except Exception as exc:
        raise CvtscError(f"cannot read net file {path}: {exc}") from None
    if not net.getEdges(withInternal=False):
        raise CvtscError(f"net file {path} has no edges: is it a SUMO .net.xml?")

    def eligible_node(node) -> bool:
        if signalized:
            return node.getType().startswith("traffic_light")
        return _is_controllable(node)

    eligible = [node for node in net.getNodes() if eligible_node(node)]
    if agents is not None:
        known = {node.getID(): node for node in net.getNodes()}
        missing = [a for a in agents if a not in known]
        if missing:
            raise CvtscError(f"junction(s) {', '.join(missing)} not in net {path.name}")
        not_ok = [a for a in agents if not eligible_node(known[a])]
        if not_ok:
            raise CvtscError(
                f"junction(s) {', '.join(not_ok)} in {path.name} are not priority junctions "
                "with yielding connections"
            )
        eligible = [known[a] for a in agents]
    if not eligible:
        raise CvtscError(
            f"net {path.name} has no controllable intersection (a junction of type 'priority' "
            "with at least one yielding connection)"
        )
    agent_ids = {node.getID() for node in eligible}
    intersections = tuple(
        _build_intersection(net, node, zone_range, vehicle_spacing, agent_ids)
        for node in sorted(eligible, key=lambda n: n.getID())
    )
    lanes = [lane for edge in net.getEdges(withInternal=True) for lane in edge.getLanes()]
    xmin, ymin, xmax, ymax = net.getBoundary()
    return Network(
        path=path,
        intersections=intersections,
        routes=_od_routes(net),
        edge_ids=frozenset(e.getID() for e in net.getEdges(withInternal=False)),
        lane_shapes={lane.getID(): list(lane.getShape()) for lane in lanes},
        lane_widths={lane.getID(): lane.getWidth() for lane in lanes},
        bounds=(xmin, ymin, xmax, ymax),
    )


def _is_controllable(node) -> bool:
    if node.getType() != "priority":
        return False
    return any("1" in response for response in node._prohibits.values())


def _normal_connections(node) -> list:
    return [
        c
        for c in node.getConnections()
        if c.getFrom().getFunction() != "internal" and c.getJunctionIndex() >= 0
    ]


def _end_node(edge, upstream: bool, agent_ids: set[str]):
    """The node a road starts (ends) at, walking through plain lane splits and joins."""
    for _ in range(50):
        node = edge.getFromNode() if upstream else edge.getToNode()
        back = edge.getToNode() if upstream else edge.getFromNode()  # skip the reverse edge
        if node.getID() in agent_ids or node.getType() == "dead_end":
            return node
        nxt = [
            e
            for e in (node.getIncoming() if upstream else node.getOutgoing())
            if e.getFunction() != "internal"
            and (e.getFromNode() if upstream else e.getToNode()) is not back
        ]
        if len(nxt) != 1:
            return node
        edge = nxt[0]
    return node


def _movement_name(from_edge, to_edge, used: set[str], agent_ids: set[str]) -> str:
    origin = _end_node(from_edge, upstream=True, agent_ids=agent_ids)
    destination = _end_node(to_edge, upstream=False, agent_ids=agent_ids)
    name = f"{origin.getID()}-{destination.getID()}"
    if name in used:
        name = f"{from_edge.getID()}->{to_edge.getID()}"
    return name


def _build_intersection(
    net, node, zone_range: float, spacing: float, agent_ids: set[str]
) -> Intersection:
    conns = _normal_connections(node)
    incoming = [e for e in node.getIncoming() if e.getFunction() != "internal"]
    top_priority = max(e.getPriority() for e in incoming)

    # movements in a fixed order: by incoming edge id, then outgoing edge id
    pairs = sorted({(c.getFrom().getID(), c.getTo().getID()) for c in conns})
    used: set[str] = set()
    names = []
    for f, t in pairs:
        name = _movement_name(net.getEdge(f), net.getEdge(t), used, agent_ids)
        used.add(name)
        names.append(name)
    index_of = {pair: i for i, pair in enumerate(pairs)}
    link_movement = {
        c.getJunctionIndex(): index_of[(c.getFrom().getID(), c.getTo().getID())] for c in conns
    }
    yields: dict[int, set[int]] = {i: set() for i in range(len(pairs))}
    for link, response in node._prohibits.items():
        if link not in link_movement:
            continue
        mine = link_movement[link]
        for bit, flag in enumerate(reversed(response)):
            if flag == "1" and bit in link_movement and link_movement[bit] != mine:
                yields[mine].add(link_movement[bit])
    movements = tuple(
        Movement(
            index=i,
            name=names[i],
            from_edge=f,
            to_edge=t,
            main_road=net.getEdge(f).getPriority() == top_priority,
            yields_to=frozenset(yields[i]),
        )
        for i, (f, t) in enumerate(pairs)
    )
    halt_sets = {frozenset(m.yields_to) for m in movements if m.yields_to}
    actions = (frozenset(), *sorted(halt_sets, key=lambda s: (len(s), sorted(s))))

    cx, cy = node.getCoord()
    segments: list[LaneSegment] = []
    internal_movement: dict[str, int] = {}
    tls_id = ""
    tls_links: dict[int, int] = {}
    for c in conns:
        if c.getTLSID():
            tls_id = c.getTLSID()
            tls_links[c.getTLLinkIndex()] = link_movement[c.getJunctionIndex()]
    # approach lanes, walking upstream until the zone ends
    walked: set[str] = set()
    for edge in sorted(incoming, key=lambda e: e.getID()):
        for lane in edge.getLanes():
            end = lane.getShape()[-1]
            centre_offset = math.hypot(end[0] - cx, end[1] - cy)
            _walk_upstream(
                net, lane, 0.0, centre_offset, zone_range, spacing, agent_ids, segments, walked
            )
    # internal lanes of the junction itself, one segment per lane, following via chains
    for c in sorted(conns, key=lambda c: c.getJunctionIndex()):
        movement = link_movement[c.getJunctionIndex()]
        via = c.getViaLaneID()
        offset = 0.0
        seen: set[str] = set()
        while via and via not in seen:
            seen.add(via)
            lane = net.getLane(via)
            internal_movement[via] = movement
            if all(s.lane != via for s in segments):
                segments.append(
                    LaneSegment(
                        lane=via,
                        kind="internal",
                        length=lane.getLength(),
                        offset=offset,
                        centre_offset=0.0,
                        capacity=max(1, math.ceil(lane.getLength() / spacing)),
                    )
                )
            offset += lane.getLength()
            nxt = [o.getViaLaneID() for o in lane.getOutgoing() if o.getViaLaneID()]
            via = nxt[0] if nxt else ""
    return Intersection(
        id=node.getID(),
        x=cx,
        y=cy,
        movements=movements,
        actions=actions,
        segments=tuple(segments),
        incoming_edges=frozenset(e.getID() for e in incoming),
        outgoing_edges=frozenset(
            e.getID() for e in node.getOutgoing() if e.getFunction() != "internal"
        ),
        internal_movement=internal_movement,
        tls_links=tuple(tls_links[i] for i in sorted(tls_links)),
        tls_id=tls_id,
    )


def _walk_upstream(
    net,
    lane,
    offset: float,
    centre_offset: float,
    zone_range: float,
    spacing: float,
    agent_ids: set[str],
    segments: list[LaneSegment],
    seen: set[str],
) -> None:
    """Add ``lane`` (ending ``offset`` m before the stop line) and its upstream lanes in zone."""
    lane_id = lane.getID()
    reach = zone_range - centre_offset - offset  # zone length left at this lane's end
    if reach <= 0 or lane_id in seen:
        return
    seen.add(lane_id)
    in_zone = min(lane.getLength(), reach)
    segments.append(
        LaneSegment(
            lane=lane_id,
            kind="approach",
            length=lane.getLength(),
            offset=offset,
            centre_offset=centre_offset,
            capacity=max(1, math.ceil(in_zone / spacing)),
        )
    )
    upstream_node = lane.getEdge().getFromNode()
    if upstream_node.getID() in agent_ids or lane.getLength() >= reach:
        return
    for feeder in sorted(lane.getIncoming(), key=lambda f: f.getID()):
        via_len = 0.0
        for conn in feeder.getOutgoing():
            if conn.getToLane() is lane and conn.getViaLaneID():
                via_id = conn.getViaLaneID()
                via_len = net.getLane(via_id).getLength()
                if via_id not in seen:
                    seen.add(via_id)
                    segments.append(
                        LaneSegment(
                            lane=via_id,
                            kind="approach",
                            length=via_len,
                            offset=offset + lane.getLength(),
                            centre_offset=centre_offset,
                            capacity=max(1, math.ceil(via_len / spacing)),
                        )
                    )
        _walk_upstream(
            net,
            feeder,
            offset + lane.getLength() + via_len,
            centre_offset,
            zone_range,
            spacing,
            agent_ids,
            segments,
            seen,
        )


def _od_routes(net) -> tuple[Route, ...]:
    """Shortest routes between every origin (no incoming connections) and destination edge."""
    edges = [e for e in net.getEdges(withInternal=False)]
    origins = [e for e in edges if not e.getIncoming()]
    destinations = [e for e in edges if not e.getOutgoing()]
    routes = []
    used: set[str] = set()
    for o in sorted(origins, key=lambda e: e.getID()):
        for d in sorted(destinations, key=lambda e: e.getID()):
            if d.getToNode() is o.getFromNode():
                continue  # a U-turn back to where the vehicle came from
            path, _cost = net.getShortestPath(o, d)
            if not path:
                continue
            name = f"{o.getFromNode().getID()}-{d.getToNode().getID()}"
            if name in used:
                name = f"{o.getID()}->{d.getID()}"
            used.add(name)
            routes.append(Route(name=name, edges=tuple(e.getID() for e in path)))
    return tuple(routes)
