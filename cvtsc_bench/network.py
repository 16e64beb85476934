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

import gzip
import math
import xml.etree.ElementTree as ET
from collections.abc import Iterable
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import IO, Any, Literal

from cvtsc_bench.errors import CvtscError

ROUTE_VCLASS = "passenger"
"""Generated demand is passenger cars (the vTypes of ``demand`` have SUMO's default class)."""
MAX_ROUTES = 200
"""At most this many origin-destination routes per net; larger nets keep a fixed sample."""
ROUTE_SAMPLE_SEED = 20261214
"""Seed of that sample: part of what a generated demand means on a large net."""


def open_xml(path: Path) -> IO[bytes]:
    """A SUMO XML file opened for reading, gzipped (``.gz``, or by its magic bytes) or plain."""
    with open(path, "rb") as fh:
        magic = fh.read(2)
    return gzip.open(path, "rb") if magic == b"\x1f\x8b" else open(path, "rb")


def read_text(path: Path) -> str:
    """The text of a (possibly gzipped) file."""
    with open_xml(path) as fh:
        return fh.read().decode()


def parse_xml(path: Path, what: str) -> ET.ElementTree:
    """Parse a (possibly gzipped) XML file; one clear line for a damaged one."""
    try:
        with open_xml(path) as fh:
            return ET.parse(fh)
    except (ET.ParseError, OSError, EOFError) as exc:
        raise CvtscError(f"{what} {path} is not valid XML: {exc}") from None


def _root_element(path: Path) -> ET.Element:
    """A (possibly gzipped) XML file's root element with its attributes, read without
    parsing the rest of the file."""
    with open_xml(path) as fh:
        for _event, element in ET.iterparse(fh, events=("start",)):
            return element
    raise CvtscError(f"{path} holds no XML element")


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
    turn: str = "straight"
    """``left``, ``straight``, ``right`` or ``uturn`` (from netconvert's link direction)."""
    heading: float = 0.0
    """Direction of travel at the end of the incoming edge, degrees counterclockwise from +x."""
    exit_heading: float = 0.0
    """Direction of travel at the start of the outgoing edge, the same way."""
    from_lanes: int = 1
    """Lanes of the incoming edge."""
    to_lanes: int = 1
    """Lanes of the outgoing edge."""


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
    """Signalized variant only: the movement index of each traffic-light link index (-1 for a
    link that is no movement of this table, such as a pedestrian crossing: kept red). A link
    that serves several movements (a hand-made program may give one index to a lane's left
    turn and U-turn) names one of them here; :attr:`link_movements` has them all."""
    link_movements: tuple[frozenset[int], ...] = ()
    """Signalized variant only: every movement each link index lets in (a movement from a
    road with several lanes has one link per lane, and a program may green them apart)."""
    tls_id: str = ""
    """Signalized variant only: the traffic light controlling this junction."""
    movement_by_edges: dict[tuple[str, str], int] = field(
        default_factory=dict, hash=False, compare=False
    )
    """(incoming edge, outgoing edge) -> movement index."""
    program_states: tuple[str, ...] = ()
    """A net's own light only: the distinct green states of its program, in program order;
    they are the phases light controllers choose among (the derived rule below does not fit
    a junction whose approaches share one priority)."""
    lefthand: bool = False
    """The net drives on the left (netconvert's ``--lefthand``)."""

    @cached_property
    def signal_phases(self) -> tuple[frozenset[int], ...]:
        """Green phases for the signalized variant, derived from the road's own rules.

        1. every main-road movement that yields to no other main-road movement;
        2. for each main-road movement that does (a left turn), a protected phase with the
           main-road movements compatible with it;
        3. one phase per side-road approach with all its movements.

        No phase holds a permissive (yielding) main-road turn: in SUMO a permissive left-turner
        waiting inside the junction collided with amber runners at the next phase change.
        A net's own light has its program's green states instead (``program_states``, read
        by :func:`program_phases`).
        """
        if self.program_states:
            return program_phases(self.program_states, self.link_movements)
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
        return self.movement_by_edges.get((from_edge, to_edge))

    def action_names(self) -> list[str]:
        """Readable names such as ``()`` or ``(W-E, W-S)``, one per action."""
        return [
            "(" + ", ".join(self.movements[i].name for i in sorted(a)) + ")" for a in self.actions
        ]


def movements_by_edges(
    intersections: Iterable[Intersection],
) -> dict[tuple[str, str], list[tuple[int, int]]]:
    """(from edge, to edge) -> each (intersection's place in ``intersections``, movement
    index) that pair of edges is, in the intersections' order: a route's pairs name every
    movement it takes, junction by junction."""
    found: dict[tuple[str, str], list[tuple[int, int]]] = {}
    for k, inter in enumerate(intersections):
        for edges, movement in inter.movement_by_edges.items():
            found.setdefault(edges, []).append((k, movement))
    return found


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
    edge_ids: frozenset[str]
    lane_shapes: dict[str, list[tuple[float, float]]]
    lane_widths: dict[str, float]
    bounds: tuple[float, float, float, float]
    courtesy_junctions: int = 0
    """Junctions of the net fit for courtesy control (priority, with a yielding connection)."""
    light_junctions: int = 0
    """Junctions with a traffic light of their own (one light, this junction alone)."""
    shared_lights: int = 0
    """Traffic lights that span several junctions: they keep their own programs."""
    edge_junctions: dict[str, str] = field(default_factory=dict)
    """Edge id -> the junction it leads into."""

    @cached_property
    def routes(self) -> tuple[Route, ...]:
        """The origin-destination routes generated demand uses (:func:`_od_routes`), found
        when first asked for (the net parsed again): a run on the user's own route file
        never pays for them, and the parse is not kept in memory meanwhile."""
        import sumolib

        return _od_routes(sumolib.net.readNet(str(self.path), withInternal=True))

    def junction_of_lane(self, lane: str) -> str:
        """The junction a lane belongs to: the one it is inside (``:J_0_0``) or leads into."""
        if lane.startswith(":"):
            return internal_junction(lane)
        return self.edge_junctions.get(lane.rsplit("_", 1)[0], "")

    def require_agents(self, signalized: bool = False, name: str = "") -> Network:
        """This network, or one clear error when it has no agent, naming the net ``name``
        (the file the user gave, where this one is a copy made from it; default: its own)."""
        if not self.intersections:
            raise CvtscError(
                _nothing_to_control(
                    name or self.path.name,
                    signalized,
                    self.courtesy_junctions,
                    self.light_junctions,
                    self.shared_lights,
                )
            )
        return self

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
    require_agents: bool = True,
    own_programs: bool = False,
) -> Network:
    """Parse ``net_path`` into a :class:`Network`.

    ``vehicle_spacing`` (vehicle length plus minimum gap) sets each segment's capacity;
    ``agents`` restricts the controllable junctions to these ids (default: all eligible).
    ``signalized``: the net is a scenario's signalized variant, whose agents are its
    traffic-light junctions (``agents`` then names them; None: the net's own lights).
    ``require_agents``: a net without any agent is an error (else ``intersections`` is empty).
    ``own_programs``: the agents are the net's own lights, their phases its programs' greens.
    Raises :class:`CvtscError` with one clear line for a missing, corrupt or uncontrollable net.
    """
    import sumolib

    path = Path(net_path)
    if not path.is_file():
        raise CvtscError(f"net file not found: {path}")
    try:
        net = sumolib.net.readNet(str(path), withInternal=True, withPrograms=own_programs)
    except Exception as exc:
        parse_xml(path, "net file")  # a damaged file: the XML parser's readable line
        raise CvtscError(f"cannot read net file {path}: {exc}") from None
    root = _root_element(path)
    if root.tag != "net":
        raise CvtscError(f"{path} is not a SUMO net: its root element is <{root.tag}>, a net's "
                         "is <net> (netconvert writes one from node and edge files)")  # fmt: skip
    lefthand = root.get("lefthand", "false").lower() == "true"
    if not net.getEdges(withInternal=False):
        raise CvtscError(f"net file {path} has no edges: is it a SUMO .net.xml?")

    nodes = net.getNodes()
    courtesy_nodes = [node for node in nodes if _is_controllable(node)]
    light_nodes = [node for node in nodes if _is_single_light(net, node)]
    eligible = light_nodes if signalized else courtesy_nodes
    if agents is not None:
        known = {node.getID(): node for node in nodes}
        missing = [a for a in agents if a not in known]
        if missing:
            raise CvtscError(f"junction(s) {', '.join(missing)} not in net {path.name}")
        fit = {node.getID() for node in eligible}
        not_ok = [a for a in agents if a not in fit]
        if not_ok:
            kind = (
                "traffic lights of their own" if signalized
                else "priority junctions with yielding connections"
            )  # fmt: skip
            raise CvtscError(f"junction(s) {', '.join(not_ok)} in {path.name} are not {kind}")
        eligible = [known[a] for a in agents]
    courtesy, lights = len(courtesy_nodes), len(light_nodes)
    shared = sum(len(_light_junctions(tls)) > 1 for tls in net.getTrafficLights())
    if not eligible and require_agents:
        raise CvtscError(_nothing_to_control(path.name, signalized, courtesy, lights, shared))
    agent_ids = {node.getID() for node in eligible}
    intersections = tuple(
        _build_intersection(
            net, node, zone_range, vehicle_spacing, agent_ids, own_programs, lefthand
        )
        for node in sorted(eligible, key=lambda n: n.getID())
    )
    lanes = [lane for edge in net.getEdges(withInternal=True) for lane in edge.getLanes()]
    xmin, ymin, xmax, ymax = net.getBoundary()
    return Network(
        path=path,
        intersections=intersections,
        edge_ids=frozenset(e.getID() for e in net.getEdges(withInternal=False)),
        lane_shapes={lane.getID(): list(lane.getShape()) for lane in lanes},
        lane_widths={lane.getID(): lane.getWidth() for lane in lanes},
        bounds=(xmin, ymin, xmax, ymax),
        courtesy_junctions=courtesy,
        light_junctions=lights,
        shared_lights=shared,
        edge_junctions={e.getID(): e.getToNode().getID() for e in net.getEdges(withInternal=False)},
    )


def _nothing_to_control(
    name: str, signalized: bool, courtesy: int, lights: int, shared: int = 0
) -> str:
    """The one line for a net without junctions of the kind a controller needs."""
    spanning = (
        f"; its {shared} traffic light(s) each span several junctions, which the light "
        "controllers cannot drive yet (they keep their own programs)"
        if shared
        else ""
    )
    if not courtesy and not lights:
        return (
            f"net {name} has no controllable intersection: neither a priority junction with a "
            "yielding connection (courtesy controllers) nor a traffic light of one junction "
            f"(light controllers){spanning}"
        )
    if signalized:
        return f"net {name} has no traffic light to drive here{spanning}"
    return (
        f"net {name} has no controllable intersection for courtesy control (a junction of type "
        f"'priority' with a yielding connection); it has {lights} traffic light(s): run a light "
        "controller (fixed-time, actuated, max-pressure)"
    )


def _is_single_light(net, node) -> bool:
    """A traffic-light junction whose light controls this junction alone (a light shared by
    several junctions keeps its own program: its state covers all of them)."""
    if not node.getType().startswith("traffic_light"):
        return False
    tls_ids = {c.getTLSID() for c in _normal_connections(node) if c.getTLSID()}
    if len(tls_ids) != 1:
        return False
    (tls_id,) = tls_ids
    return _light_junctions(net.getTLS(tls_id)) == {node.getID()}


def _light_junctions(tls) -> set[str]:
    """The junctions a traffic light's links lead into."""
    return {
        lane.getEdge().getToNode().getID()
        for lane, _out, _link in tls.getConnections()
        if lane.getEdge().getFunction() != "internal"
    }


def _is_controllable(node) -> bool:
    if node.getType() != "priority":
        return False
    return any("1" in response for response in node._prohibits.values())


def _link_indices(node) -> dict[Any, int]:
    """Connection -> its link index at ``node`` (the bit of the junction's foe strings), all
    in one pass: what sumolib's ``Connection.getJunctionIndex`` finds by a scan per call."""
    indices: dict[Any, int] = {}
    incoming = {e.getID(): e for e in node.getIncoming()}
    for lane_id in node._incLanes:
        edge_id, _, lane_index = lane_id.rpartition("_")
        if not edge_id or edge_id not in incoming:
            continue
        for conn in incoming[edge_id].getLane(int(lane_index)).getOutgoing():
            source = conn.getFromLane().getEdge().getFunction()
            target = conn.getToLane().getEdge().getFunction()
            if target == "walkingarea" or (source == "walkingarea" and target != "crossing"):
                continue
            indices[conn] = len(indices)
    return indices


def _normal_connections(node) -> dict[Any, int]:
    """The node's connections from normal edges -> their link indices (sumolib's order)."""
    indices = _link_indices(node)
    return {
        c: indices[c]
        for c in node.getConnections()
        if c.getFrom().getFunction() != "internal" and c in indices
    }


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


def internal_junction(internal_lane: str) -> str:
    """The junction an internal lane lies in (``:J_3_0`` -> ``J``; junction ids may hold
    ``_``)."""
    return internal_lane[1:].rsplit("_", 2)[0]


def _movement_name(from_edge, to_edge, used: set[str], agent_ids: set[str]) -> str:
    origin = _end_node(from_edge, upstream=True, agent_ids=agent_ids)
    destination = _end_node(to_edge, upstream=False, agent_ids=agent_ids)
    name = f"{origin.getID()}-{destination.getID()}"
    if name in used:
        name = f"{from_edge.getID()}->{to_edge.getID()}"
    return name


def program_phases(
    states: tuple[str, ...], link_movements: tuple[frozenset[int], ...]
) -> tuple[frozenset[int], ...]:
    """The movements each green state of a light's own program serves: those whose every
    link (one per entry lane) it shows green. A movement that no state shows whole belongs
    to the states that green any of its links. So a lane's vehicles are counted on the
    phase that lets that lane go: on Ingolstadt's main light (``game/fkk_in``) one left
    turn has a link on one lane in five states and its other two lanes' link in one, and a
    controller that took all five for it left those two lanes red for the whole hour."""
    links_of: dict[int, list[int]] = {}
    for k, movements in enumerate(link_movements):
        for m in movements:
            links_of.setdefault(m, []).append(k)

    def green(state: str, k: int) -> bool:
        return k < len(state) and state[k] in "Gg"

    shown_whole = {m: any(all(green(s, k) for k in links) for s in states)
                   for m, links in links_of.items()}  # fmt: skip

    def serves(m: int, state: str) -> bool:
        test = all if shown_whole[m] else any
        return test(green(state, k) for k in links_of[m])

    return tuple(frozenset(m for m in links_of if serves(m, state)) for state in states)


def _green_states(tls) -> tuple[str, ...]:
    """The distinct green states of a light's first program (no amber, some green)."""
    programs = tls.getPrograms()
    if not programs:
        return ()
    program = programs[sorted(programs)[0]]
    states: list[str] = []
    for phase in program.getPhases():
        state = phase.state
        green = any(c in "Gg" for c in state) and not any(c in "yYuoO" for c in state)
        if green and state not in states:
            states.append(state)
    return tuple(states)


TURNS = {"l": "left", "s": "straight", "r": "right", "t": "uturn"}
"""netconvert's link directions (``L``/``R``: partly left/right, lower-cased first)."""


def _heading(edge, at_end: bool) -> float:
    """Direction of travel (degrees counterclockwise from +x) over an edge's last (first)
    shape segment."""
    shape = edge.getShape()
    a, b = (shape[-2], shape[-1]) if at_end else (shape[0], shape[1])
    return math.degrees(math.atan2(b[1] - a[1], b[0] - a[0])) % 360.0


def _build_intersection(
    net,
    node,
    zone_range: float,
    spacing: float,
    agent_ids: set[str],
    own_programs: bool = False,
    lefthand: bool = False,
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
        link: index_of[(c.getFrom().getID(), c.getTo().getID())] for c, link in conns.items()
    }
    yields: dict[int, set[int]] = {i: set() for i in range(len(pairs))}
    for link, response in node._prohibits.items():
        if link not in link_movement:
            continue
        mine = link_movement[link]
        for bit, flag in enumerate(reversed(response)):
            if flag == "1" and bit in link_movement and link_movement[bit] != mine:
                yields[mine].add(link_movement[bit])
    direction = {}
    for c in conns:
        direction.setdefault((c.getFrom().getID(), c.getTo().getID()), c.getDirection())
    movements = tuple(
        Movement(
            index=i,
            name=names[i],
            from_edge=f,
            to_edge=t,
            main_road=net.getEdge(f).getPriority() == top_priority,
            yields_to=frozenset(yields[i]),
            turn=TURNS.get(direction[(f, t)].lower(), "straight"),
            heading=_heading(net.getEdge(f), at_end=True),
            exit_heading=_heading(net.getEdge(t), at_end=False),
            from_lanes=net.getEdge(f).getLaneNumber(),
            to_lanes=net.getEdge(t).getLaneNumber(),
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
    link_movements: dict[int, set[int]] = {}
    for c in conns:
        if c.getTLSID():
            tls_id = c.getTLSID()
            movement = link_movement[conns[c]]
            tls_links[c.getTLLinkIndex()] = movement
            link_movements.setdefault(c.getTLLinkIndex(), set()).add(movement)
    n_links = 0
    if tls_id:  # the light's state string covers all its links, crossings included
        links = [link for *_, link in net.getTLS(tls_id).getConnections()]
        n_links = max([*links, *tls_links]) + 1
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
    for c in sorted(conns, key=conns.__getitem__):
        movement = link_movement[conns[c]]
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
        movement_by_edges={(m.from_edge, m.to_edge): m.index for m in movements},
        tls_links=tuple(tls_links.get(i, -1) for i in range(n_links)),
        link_movements=tuple(frozenset(link_movements.get(i, ())) for i in range(n_links)),
        tls_id=tls_id,
        program_states=_green_states(net.getTLS(tls_id)) if own_programs and tls_id else (),
        lefthand=lefthand,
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


def _allows(edge, vclass: str) -> bool:
    return any(lane.allows(vclass) for lane in edge.getLanes())


def _through_connections(connections: dict, vclass: str) -> list:
    """The connections of an edge's ``getIncoming()``/``getOutgoing()`` that ``vclass`` may
    use, turnarounds left out (netconvert adds one at every dead end by default)."""
    turns = {"t", "T"}  # LINKDIR_TURN, LINKDIR_TURN_LEFTHAND
    return [
        c
        for cs in connections.values()
        for c in cs
        if c.getDirection() not in turns
        and c.getFromLane().allows(vclass)
        and c.getToLane().allows(vclass)
    ]


def _od_routes(net, vclass: str = ROUTE_VCLASS, max_routes: int = MAX_ROUTES) -> tuple[Route, ...]:
    """Shortest ``vclass`` routes between the net's fringe edges, as SUMO's own tools pick them.

    An origin is an edge ``vclass`` may drive with no way in but a turnaround; a destination,
    one with no way out but a turnaround. A closed net (a grid, a spider web) has none: its
    origins are then the edges that enter it from its outer boundary, its destinations those
    that leave towards it (:func:`_boundary_edges`); so are they where the fringe edges lead
    nowhere. Every origin-destination pair whose path
    (lane permissions and connections respected) exists is a route, except a U-turn back to
    where the vehicle came from. Where there are more than ``max_routes`` pairs, a fixed
    sample of them (always the same for the same net) is kept. Routes are sorted by origin and
    destination edge, which fixes how generated demand is split over them.
    """
    edges = [e for e in net.getEdges(withInternal=False) if _allows(e, vclass)]
    by_id = lambda e: e.getID()  # noqa: E731
    origins = sorted(
        (e for e in edges if not _through_connections(e.getIncoming(), vclass)), key=by_id
    )
    destinations = sorted(
        (e for e in edges if not _through_connections(e.getOutgoing(), vclass)), key=by_id
    )
    routes = _shortest_routes(net, origins, destinations, vclass, max_routes)
    if not routes:  # a closed net, or fringe edges that lead nowhere (a race track's pits)
        routes = _shortest_routes(net, *_boundary_edges(edges), vclass, max_routes)
    return routes


def _shortest_routes(
    net, origins: list, destinations: list, vclass: str, max_routes: int
) -> tuple[Route, ...]:
    """The shortest path of every origin-destination pair that has one (a fixed sample of
    ``max_routes`` where there are more), in the order of the pairs."""
    pairs = [(o, d) for o in origins for d in destinations if d.getToNode() is not o.getFromNode()]
    order = range(len(pairs))
    if len(pairs) > max_routes:
        import numpy as np

        order = np.random.default_rng(ROUTE_SAMPLE_SEED).permutation(len(pairs)).tolist()
    found: list[tuple[int, tuple[str, ...]]] = []
    for k in order:
        o, d = pairs[k]
        path, _cost = net.getShortestPath(o, d, vClass=vclass)
        if path:
            found.append((k, tuple(e.getID() for e in path)))
            if len(found) == max_routes:
                break
    routes = []
    used: set[str] = set()
    for k, path in sorted(found):
        o, d = pairs[k]
        name = f"{o.getFromNode().getID()}-{d.getToNode().getID()}"
        if name in used:
            name = f"{o.getID()}->{d.getID()}"
        used.add(name)
        routes.append(Route(name=name, edges=path))
    return tuple(routes)


def _boundary_edges(edges: list) -> tuple[list, list]:
    """Edges entering a closed net from its outer boundary, and edges leaving towards it.

    The boundary is the convex hull of the edges' end nodes, collinear nodes included (every
    border node of a grid). Entering edges go from a boundary node to an inner one; where
    there are none (a net that is all boundary), every edge at the boundary counts.
    """
    nodes = {n.getID(): n for e in edges for n in (e.getFromNode(), e.getToNode())}
    on_hull = _hull_ids({i: n.getCoord()[:2] for i, n in nodes.items()})
    by_id = lambda e: e.getID()  # noqa: E731
    entering = [e for e in edges if e.getFromNode().getID() in on_hull
                and e.getToNode().getID() not in on_hull]  # fmt: skip
    leaving = [e for e in edges if e.getToNode().getID() in on_hull
               and e.getFromNode().getID() not in on_hull]  # fmt: skip
    if not entering or not leaving:
        entering = [e for e in edges if e.getFromNode().getID() in on_hull]
        leaving = [e for e in edges if e.getToNode().getID() in on_hull]
    return sorted(entering, key=by_id), sorted(leaving, key=by_id)


def _hull_ids(points: dict[str, tuple[float, float]], tolerance: float = 1e-6) -> set[str]:
    """Ids of the points on the convex hull, points on its sides included (monotone chain)."""
    ordered = sorted(points.items(), key=lambda item: (item[1], item[0]))
    if len(ordered) <= 2:
        return {i for i, _ in ordered}

    def cross(o: tuple[float, float], a: tuple[float, float], b: tuple[float, float]) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    def chain(items: list) -> list:
        out: list = []
        for item in items:
            while len(out) >= 2 and cross(out[-2][1], out[-1][1], item[1]) < -tolerance:
                out.pop()
            out.append(item)
        return out

    return {i for i, _ in chain(ordered)} | {i for i, _ in chain(ordered[::-1])}
