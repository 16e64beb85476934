"""The vehicles of one episode: when each was due, where it passed, when it arrived."""

from __future__ import annotations

import itertools
from collections.abc import Iterable

from cvtsc_bench.network import Intersection, movements_by_edges
from cvtsc_bench.records import Collision, Passage, VehicleRecord


class VehicleLog:
    """Every scheduled vehicle of an episode, by id (the env fills it in as SUMO runs)."""

    def __init__(self) -> None:
        self.records: dict[str, VehicleRecord] = {}

    def __contains__(self, vid: str) -> bool:
        return vid in self.records

    def get(self, vid: str) -> VehicleRecord | None:
        return self.records.get(vid)

    def add(self, vid: str, scheduled: float, is_cav: bool, route: tuple[str, ...]) -> None:
        self.records[vid] = VehicleRecord(id=vid, scheduled=scheduled, is_cav=is_cav, route=route)

    def arrived(self, vid: str, time: float) -> None:
        record = self.records.get(vid)
        if record is not None:
            record.arrival = time

    def mark_collided(self, collisions: Iterable[Collision]) -> None:
        """Vehicles a collision removed never arrive and are never released where they were
        due (their travel time runs to the episode's end), so a collision cannot pay."""
        for collision in collisions:
            for vid in (collision.collider, collision.victim):
                record = self.records.get(vid)
                if record is not None:
                    record.arrival = None
                    record.collided = True

    def close(self, intersections: Iterable[Intersection]) -> tuple[VehicleRecord, ...]:
        """Give each vehicle still on its way the passage it was due at (unreleased); the
        records in order of scheduled time."""
        inters = tuple(intersections)
        passing = {edges: [(inters[k].id, m) for k, m in found]
                   for edges, found in movements_by_edges(inters).items()}  # fmt: skip
        for record in self.records.values():
            pending = _pending_passage(record, passing)
            if pending is not None:
                record.passages.append(pending)
        return tuple(sorted(self.records.values(), key=lambda r: (r.scheduled, r.id)))


def _pending_passage(
    record: VehicleRecord, passing: dict[tuple[str, str], list[tuple[str, int]]]
) -> Passage | None:
    """The intersection a vehicle was due at but had not passed when the episode ended: the
    first on its route it has no passage at (``passing``: (from edge, to edge) -> each
    (junction, movement) it is, in the junctions' order)."""
    if record.arrival is not None:
        return None
    passed = {p.junction for p in record.passages}
    t_ref = record.last_release if record.last_release is not None else record.scheduled
    for edges in itertools.pairwise(record.route):
        for junction, movement in passing.get(edges, ()):
            if junction in passed:
                break
            return Passage(junction, movement, t_ref)
    return None
