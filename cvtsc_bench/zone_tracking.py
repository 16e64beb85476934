"""Reading one agent's zone after a step: who is in it, who entered, who was released.

:func:`observe_zone` refreshes an agent's sorted zone snapshot from the zone reader and
returns the vehicles released this step with their travel time τ (the reward's input),
recording each passage in the episode's :class:`VehicleLog`.
"""

from __future__ import annotations

import itertools
from typing import Any

from cvtsc_bench.agent import AgentState
from cvtsc_bench.records import Passage, Tracked, ZoneRow
from cvtsc_bench.vehicle_log import VehicleLog
from cvtsc_bench.zones import ZoneReader


def movement_for(agent: AgentState, vid: str, lane: str, log: VehicleLog, api: Any) -> int:
    """Index of the movement a vehicle takes through ``agent`` (-1 if none)."""
    inter = agent.inter
    movement = inter.internal_movement.get(lane, -1)
    if movement >= 0:
        return movement
    record = log.get(vid)
    if record is not None and not record.route:  # a trip: SUMO chose the route
        record.route = tuple(api.vehicle.getRoute(vid))
    route = record.route if record else tuple(api.vehicle.getRoute(vid))
    for a, b in itertools.pairwise(route):
        found = inter.movement_index(a, b)  # None unless a -> b passes this junction
        if found is not None:
            return found
    return -1


def observe_zone(
    agent: AgentState,
    busy_lanes: list[str],
    reader: ZoneReader,
    log: VehicleLog,
    now: float,
    api: Any,
) -> list[tuple[str, float]]:
    """Refresh the zone snapshot from the zone's ``busy_lanes`` (those holding vehicles);
    return the vehicles released this step with τ.

    This runs every second for every agent with vehicles near, so rows are made with
    ``tuple.__new__`` (a third of a named tuple's constructor call). Lanes are read in
    segment order and each lane's vehicles come nearest to the stop line first, so the
    snapshot comes out sorted by (segment, distance), and reading a lane stops at the first
    vehicle beyond the zone.
    """
    on_lane = reader.on_lane
    position, speed = reader.position, reader.speed
    tracked = agent.tracked
    zone: list[ZoneRow] = []
    row = tuple.__new__
    new: list[tuple[str, str, int]] = []
    """vehicles that entered this step: (id, lane, place in the zone)"""
    has_cav = False
    lanes = agent.lanes
    if len(busy_lanes) > 1:
        busy_lanes.sort(key=lambda lane: lanes[lane][0])
    for lane in busy_lanes:
        seg, base, limit, _stop_at = lanes[lane]
        for vid in on_lane[lane]:
            distance = base - position(vid)
            if distance > limit:
                break  # beyond the zone, and so is everyone behind it
            static = tracked.get(vid)
            if static is None:  # entered this step: completed below
                new.append((vid, lane, len(zone)))
                zone.append((seg, distance, vid, speed(vid)))
                continue
            has_cav = has_cav or static.is_cav
            zone.append(row(ZoneRow, (seg, distance, vid, speed(vid), *static, lane)))
    # by id: the order earlier versions tracked them in (releases, and so rewards, sum alike)
    for vid, lane, place in sorted(new):
        record = log.get(vid)
        static = tracked[vid] = Tracked(
            now, bool(record and record.is_cav), movement_for(agent, vid, lane, log, api)
        )
        has_cav = has_cav or static.is_cav
        zone[place] = row(ZoneRow, (*zone[place], *static, lane))
    agent.zone = zone
    agent.has_cav = has_cav
    released: list[tuple[str, float]] = []
    if len(tracked) > len(zone):
        inside = {z.id for z in zone}
        for vid in [v for v in tracked if v not in inside]:
            movement = tracked.pop(vid).movement
            record = log.get(vid)
            if record is None or record.arrival is not None:
                continue
            if road_of(api, vid) in agent.inter.outgoing_edges:
                t_ref = record.scheduled if record.last_release is None else record.last_release
                record.passages.append(Passage(agent.inter.id, movement, t_ref, now))
                record.last_release = now
                released.append((vid, now - t_ref))
    return released


def road_of(api: Any, vid: str) -> str:
    try:
        return str(api.vehicle.getRoadID(vid))
    except Exception:  # vehicle gone (collision removal)
        return ""
