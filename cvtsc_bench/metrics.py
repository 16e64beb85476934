"""Per-vehicle records -> the paper's figures (Sec. III-A, IV).

* **Released**: entered an outgoing lane of the intersection.
* **Throughput**: released / due (for one intersection: released / scheduled).
* **Travel time**: from the vehicle's scheduled spawn time (or its release from the previous
  intersection on its route) to its release; vehicles not released count until the episode
  ends, so insertion delays and jams are never hidden.
* **Groups**: main-road HV, main-road CAV, side-road (all vehicles).
* **Network trip time** (multi-intersection): scheduled departure to arrival.

Statistics pool all vehicles of all episodes given, as the paper does (std with ddof=0).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

from cvtsc_bench.env import EpisodeRecord

GROUPS = ("main_hv", "main_cav", "side")
SAFETY_KEYS = ("collisions", "teleports", "emergency_brakes", "emergency_stops")

PASSAGE_FIELDS = (
    "episode",
    "vehicle",
    "junction",
    "movement",
    "group",
    "is_cav",
    "t_ref",
    "release",
    "released",
    "travel_time",
)
TRIP_FIELDS = ("episode", "vehicle", "is_cav", "scheduled", "arrival", "arrived", "trip_time")


def passage_rows(record: EpisodeRecord, episode: int) -> list[dict[str, Any]]:
    """One row per (vehicle, intersection it was due at) of an episode."""
    rows = []
    for v in record.vehicles:
        for p in v.passages:
            movements = record.movements[p.junction]
            name, main = movements[p.movement] if p.movement >= 0 else ("?", False)
            group = ("main_cav" if v.is_cav else "main_hv") if main else "side"
            end = p.release if p.release is not None else record.duration
            rows.append(
                {
                    "episode": episode,
                    "vehicle": v.id,
                    "junction": p.junction,
                    "movement": name,
                    "group": group,
                    "is_cav": int(v.is_cav),
                    "t_ref": round(p.t_ref, 2),
                    "release": "" if p.release is None else round(p.release, 2),
                    "released": int(p.release is not None),
                    "travel_time": round(end - p.t_ref, 2),
                }
            )
    return rows


def trip_rows(record: EpisodeRecord, episode: int) -> list[dict[str, Any]]:
    """One row per scheduled vehicle: its whole trip through the net."""
    rows = []
    for v in record.vehicles:
        end = v.arrival if v.arrival is not None else record.duration
        rows.append(
            {
                "episode": episode,
                "vehicle": v.id,
                "is_cav": int(v.is_cav),
                "scheduled": round(v.scheduled, 2),
                "arrival": "" if v.arrival is None else round(v.arrival, 2),
                "arrived": int(v.arrival is not None),
                "trip_time": round(end - v.scheduled, 2),
            }
        )
    return rows


def _stats(values: Sequence[float]) -> dict[str, float]:
    if not values:
        nan = float("nan")
        return {"mean": nan, "std": nan, "median": nan, "q1": nan, "q3": nan}
    arr = np.asarray(values, dtype=float)
    q1, median, q3 = np.percentile(arr, [25, 50, 75])
    return {
        "mean": float(arr.mean()),
        "std": float(arr.std()),
        "median": float(median),
        "q1": float(q1),
        "q3": float(q3),
    }


def _passage_figures(rows: Sequence[dict[str, Any]]) -> dict[str, float]:
    all_tt = [float(r["travel_time"]) for r in rows]
    rel_tt = [float(r["travel_time"]) for r in rows if r["released"]]
    every, released = _stats(all_tt), _stats(rel_tt)
    return {
        "due": len(rows),
        "released": len(rel_tt),
        "throughput": len(rel_tt) / len(rows) if rows else float("nan"),
        "travel_time_mean": every["mean"],
        "travel_time_std": every["std"],
        "released_travel_time_mean": released["mean"],
        "released_travel_time_std": released["std"],
        "released_travel_time_median": released["median"],
        "released_travel_time_q1": released["q1"],
        "released_travel_time_q3": released["q3"],
    }


def summarize(
    passages: Sequence[dict[str, Any]],
    trips: Sequence[dict[str, Any]],
    safety: Iterable[dict[str, int]],
) -> dict[str, Any]:
    """Figures over every row given (one episode, or many pooled)."""
    summary: dict[str, Any] = {"vehicles": len(trips)}
    summary.update(_passage_figures(passages))
    summary["groups"] = {
        g: _passage_figures([r for r in passages if r["group"] == g]) for g in GROUPS
    }
    junctions = sorted({r["junction"] for r in passages})
    if len(junctions) > 1:
        summary["intersections"] = {
            j: _passage_figures([r for r in passages if r["junction"] == j]) for j in junctions
        }
    trip_tt = _stats([float(t["trip_time"]) for t in trips])
    summary["trip_time_mean"] = trip_tt["mean"]
    summary["trip_time_std"] = trip_tt["std"]
    summary["arrived"] = sum(int(t["arrived"]) for t in trips)
    totals = dict.fromkeys(SAFETY_KEYS, 0)
    for item in safety:
        for key in SAFETY_KEYS:
            totals[key] += int(item.get(key, 0))
    summary.update(totals)
    return summary
