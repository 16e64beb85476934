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

import math
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

from cvtsc_bench.records import EpisodeRecord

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
    by_group: dict[str, list[dict[str, Any]]] = {g: [] for g in GROUPS}
    by_junction: dict[str, list[dict[str, Any]]] = {}
    for row in passages:  # one pass: nets have hundreds of junctions
        if row["group"] in by_group:
            by_group[row["group"]].append(row)
        by_junction.setdefault(row["junction"], []).append(row)
    summary["groups"] = {g: _passage_figures(rows) for g, rows in by_group.items()}
    if len(by_junction) > 1:
        summary["intersections"] = {
            j: _passage_figures(by_junction[j]) for j in sorted(by_junction)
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


# ---------------------------------------------------------------- poolable evidence

HISTOGRAM_BIN = 1.0
"""s: released travel times are kept as 1-s histograms, so quantiles pool across episodes."""


def _moments(values: Sequence[float]) -> dict[str, float]:
    return {"n": len(values), "sum": float(sum(values)), "sumsq": float(sum(v * v for v in values))}


def _histogram(values: Sequence[float]) -> dict[str, int]:
    counts: dict[str, int] = {}
    for v in values:
        key = str(int(v // HISTOGRAM_BIN))
        counts[key] = counts.get(key, 0) + 1
    return counts


def _evidence_of(rows: Sequence[dict[str, Any]]) -> dict[str, Any]:
    every = [float(r["travel_time"]) for r in rows]
    released = [float(r["travel_time"]) for r in rows if r["released"]]
    return {
        "all": _moments(every),
        "released": _moments(released),
        "histogram": _histogram(released),
    }


def episode_evidence(
    passages: Sequence[dict[str, Any]], trips: Sequence[dict[str, Any]], safety: dict[str, int]
) -> dict[str, Any]:
    """What one episode contributes to pooled figures: moments and histograms, per group."""
    return {
        "vehicles": len(trips),
        "overall": _evidence_of(passages),
        "groups": {g: _evidence_of([r for r in passages if r["group"] == g]) for g in GROUPS},
        "intersections": {
            j: _evidence_of([r for r in passages if r["junction"] == j])
            for j in sorted({r["junction"] for r in passages})
        },
        "trips": {
            **_moments([float(t["trip_time"]) for t in trips]),
            "arrived": sum(int(t["arrived"]) for t in trips),
        },
        "safety": {k: int(safety.get(k, 0)) for k in SAFETY_KEYS},
    }


def _mean_std(m: dict[str, float]) -> tuple[float, float]:
    if not m["n"]:
        return float("nan"), float("nan")
    mean = m["sum"] / m["n"]
    return mean, math.sqrt(max(m["sumsq"] / m["n"] - mean * mean, 0.0))


def _quantiles(histogram: dict[str, int]) -> tuple[float, float, float]:
    """q1, median, q3 from a histogram (bin centres; exact to half a bin)."""
    total = sum(histogram.values())
    if not total:
        nan = float("nan")
        return nan, nan, nan
    bins = sorted((int(k), c) for k, c in histogram.items())
    out = []
    for q in (0.25, 0.5, 0.75):
        target, seen = q * total, 0
        for b, c in bins:
            seen += c
            if seen >= target:
                out.append((b + 0.5) * HISTOGRAM_BIN)
                break
    return out[0], out[1], out[2]


def _merge(parts: Sequence[dict[str, Any]]) -> dict[str, Any]:
    merged: dict[str, Any] = {
        "all": {"n": 0, "sum": 0.0, "sumsq": 0.0},
        "released": {"n": 0, "sum": 0.0, "sumsq": 0.0},
        "histogram": {},
    }
    for p in parts:
        for key in ("all", "released"):
            for m in ("n", "sum", "sumsq"):
                merged[key][m] += p[key][m]
        for b, c in p["histogram"].items():
            merged["histogram"][b] = merged["histogram"].get(b, 0) + c
    return merged


def _figures(e: dict[str, Any]) -> dict[str, float]:
    mean, std = _mean_std(e["all"])
    rmean, rstd = _mean_std(e["released"])
    q1, median, q3 = _quantiles(e["histogram"])
    due = e["all"]["n"]
    return {
        "due": due,
        "released": e["released"]["n"],
        "throughput": e["released"]["n"] / due if due else float("nan"),
        "travel_time_mean": mean,
        "travel_time_std": std,
        "released_travel_time_mean": rmean,
        "released_travel_time_std": rstd,
        "released_travel_time_median": median,
        "released_travel_time_q1": q1,
        "released_travel_time_q3": q3,
    }


def pool(evidence: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """Figures over several episodes' evidence, pooled over all their vehicles."""
    summary: dict[str, Any] = {"episodes": len(evidence)}
    summary["vehicles"] = sum(e["vehicles"] for e in evidence)
    summary.update(_figures(_merge([e["overall"] for e in evidence])))
    summary["groups"] = {g: _figures(_merge([e["groups"][g] for e in evidence])) for g in GROUPS}
    junctions = sorted({j for e in evidence for j in e["intersections"]})
    if len(junctions) > 1:
        summary["intersections"] = {
            j: _figures(
                _merge([e["intersections"][j] for e in evidence if j in e["intersections"]])
            )
            for j in junctions
        }
    trips = {"n": sum(e["trips"]["n"] for e in evidence),
             "sum": sum(e["trips"]["sum"] for e in evidence),
             "sumsq": sum(e["trips"]["sumsq"] for e in evidence)}  # fmt: skip
    summary["trip_time_mean"], summary["trip_time_std"] = _mean_std(trips)
    summary["arrived"] = sum(e["trips"]["arrived"] for e in evidence)
    for key in SAFETY_KEYS:
        summary[key] = sum(e["safety"][key] for e in evidence)
    return summary
