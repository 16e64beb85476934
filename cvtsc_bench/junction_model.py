"""Where SUMO's junction model lets vehicles meet by itself: merges no internal junction watches.

Inside a junction netconvert splits a turning link at an internal junction (the point where
a turner waits for the traffic it yields to); the lane after that point is an internal lane
of its own, and the internal junction lists the lanes its vehicles must watch. Where two
such second parts end on the same lane and neither internal junction lists the other's
second part, two vehicles that have both passed their waiting points merge with nothing to
order them, and SUMO's junction collision check (on in every scenario) can see them side by
side. No controller causes that, but one that keeps both links green exposes vehicles to
it: on SUMO's ``game/fkk_in`` Ingolstadt net every collision of ``tl-universal`` without
driver impatience lies on such a pair (``docs/tl-universal-runs.md``). ``cvtsc-bench
scenarios show`` counts them per junction; ``experiments/merge_hazards.py`` lists them.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections import Counter, defaultdict
from functools import lru_cache
from pathlib import Path
from typing import NamedTuple

from cvtsc_bench.network import internal_junction, open_xml


class UnwatchedMerge(NamedTuple):
    """Two internal lanes after waiting points that end on one lane, neither watched."""

    first: str
    second: str
    target: str

    @property
    def junction(self) -> str:
        """The junction the pair lies in (internal lane ``:J_k_l`` lies in junction ``J``)."""
        return internal_junction(self.first)


def unwatched_merges(net_file: Path) -> list[UnwatchedMerge]:
    """Every unwatched merge of a net (plain or gzipped ``.net.xml``), in lane order."""
    watched: dict[str, set[str]] = {}
    target: dict[str, str] = {}
    with open_xml(Path(net_file)) as fh:
        for _, element in ET.iterparse(fh):
            if element.tag == "junction" and element.get("type") == "internal":
                watched[element.get("id", "")] = set(element.get("intLanes", "").split())
            elif element.tag == "connection" and element.get("from", "").startswith(":"):
                lane = f"{element.get('from')}_{element.get('fromLane')}"
                target[lane] = f"{element.get('to')}_{element.get('toLane')}"
            element.clear()
    by_target: dict[str, list[str]] = defaultdict(list)
    for lane, to in sorted(target.items()):
        if lane in watched:  # an internal junction has the id of the lane that starts there
            by_target[to].append(lane)
    merges = []
    for to, lanes in by_target.items():
        for i, a in enumerate(lanes):
            merges.extend(UnwatchedMerge(a, b, to) for b in lanes[i + 1 :]
                          if b not in watched[a] and a not in watched[b])  # fmt: skip
    return merges


@lru_cache(maxsize=8)
def merge_partners(net_file: Path) -> dict[str, frozenset[str]]:
    """Each internal lane of a net's unwatched merges -> the lanes it merges with (the env's
    merge guard, ``Scenario.merge_guard``); read once per net and process."""
    partners: dict[str, set[str]] = defaultdict(set)
    for merge in unwatched_merges(net_file):
        partners[merge.first].add(merge.second)
        partners[merge.second].add(merge.first)
    return {lane: frozenset(found) for lane, found in partners.items()}


def merges_by_junction(merges: list[UnwatchedMerge]) -> dict[str, int]:
    """Junction -> how many unwatched merges it has, most first (ties in id order)."""
    counts = Counter(m.junction for m in merges)
    return dict(sorted(counts.items(), key=lambda kv: (-kv[1], kv[0])))
