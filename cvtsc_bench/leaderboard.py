"""The scored leaderboard: a CSV regenerated from committed per-episode evidence, never edited.

* ``leaderboard/results/SUITE/NAME/`` holds one submission's evidence: ``entry.json`` (who,
  what, versions, checksum) and ``episodes.jsonl.gz`` (one line per finished episode).
* ``leaderboard/leaderboard.csv`` is a pure function of that evidence (``--rebuild``).
* **Score**: the mean travel time over *all* scheduled vehicles of a setting, lower is
  better. Vehicles not released count until the episode ends, so a controller cannot buy a
  low travel time with a low throughput; it is the paper's headline figure (Fig. 4).
* Appends take a lock and write atomically; a CSV that no longer matches its evidence (hand
  edits, damage) is refused and never silently overwritten.
"""

from __future__ import annotations

import csv
import datetime as dt
import fcntl
import gzip
import hashlib
import io
import json
import os
import shutil
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from cvtsc_bench import shipped
from cvtsc_bench.errors import CvtscError
from cvtsc_bench.evaluate import Evaluation
from cvtsc_bench.metrics import GROUPS, pool
from cvtsc_bench.suite import Setting, get_suite

COLUMNS = (
    "rank", "suite", "scenario", "cav_rate", "demand", "name", "score", "throughput",
    "travel_time_mean", "travel_time_std", "released_travel_time_mean",
    "released_travel_time_std",
    *(f"{g}_{m}" for g in GROUPS for m in ("throughput", "travel_time_median", "travel_time_q1",
                                           "travel_time_q3")),
    "collisions", "teleports", "emergency_brakes", "episodes", "controller", "fingerprint",
    "package_version", "sumo_version", "date", "evidence_sha256",
)  # fmt: skip
NAME_OK = set("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_.")


def working_tree_board() -> Path | None:
    """The ``leaderboard/`` of the cvtsc-bench working tree around the current directory.

    That is the current directory's or a parent's (a clone), else the clone the package was
    imported from; None for an installed package used outside any clone.
    """
    here = Path.cwd()
    for folder in (here, *here.parents):
        if (folder / "leaderboard" / "leaderboard.csv").is_file():
            return folder / "leaderboard"
    checkout = shipped.source_checkout()
    if checkout is not None and (checkout / "leaderboard").is_dir():
        return checkout / "leaderboard"
    return None


@contextmanager
def _locked(root: Path) -> Iterator[None]:
    root.mkdir(parents=True, exist_ok=True)
    with open(root / ".lock", "w") as fh:
        fcntl.flock(fh, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(fh, fcntl.LOCK_UN)


def _checksum(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _read_episodes(path: Path) -> list[dict[str, Any]]:
    with gzip.open(path, "rt") as fh:
        return [json.loads(line) for line in fh if line.strip()]


def _entries(root: Path) -> list[tuple[Path, dict[str, Any]]]:
    out = []
    for entry_path in sorted((root / "results").glob("*/*/entry.json")):
        entry = json.loads(entry_path.read_text())
        episodes = entry_path.parent / "episodes.jsonl.gz"
        if not episodes.exists() or _checksum(episodes) != entry["evidence_sha256"]:
            raise CvtscError(
                f"evidence of {entry_path.parent} is missing or does not match its checksum"
            )
        out.append((entry_path.parent, entry))
    return out


def build_rows(root: Path) -> list[dict[str, Any]]:
    """Every leaderboard row, recomputed from the committed evidence, ranked per setting."""
    rows: list[dict[str, Any]] = []
    for folder, entry in _entries(root):
        suite = get_suite(entry["suite"])
        by_setting: dict[str, list[dict[str, Any]]] = {}
        settings: dict[str, dict[str, Any]] = {}
        for episode in _read_episodes(folder / "episodes.jsonl.gz"):
            job = episode["job"]
            key = Setting(job["cav_rate"], job["demand"]).key
            by_setting.setdefault(key, []).append(episode["evidence"])
            settings[key] = job
        for key, evidence in by_setting.items():
            s = pool(evidence)
            job = settings[key]
            row: dict[str, Any] = {
                "suite": suite.id,
                "scenario": suite.scenario,
                "cav_rate": job["cav_rate"],
                "demand": job["demand"],
                "name": entry["name"],
                "score": s["travel_time_mean"],
                "throughput": s["throughput"],
                "travel_time_mean": s["travel_time_mean"],
                "travel_time_std": s["travel_time_std"],
                "released_travel_time_mean": s["released_travel_time_mean"],
                "released_travel_time_std": s["released_travel_time_std"],
                "collisions": s["collisions"],
                "teleports": s["teleports"],
                "emergency_brakes": s["emergency_brakes"],
                "episodes": s["episodes"],
                "controller": entry["controller"],
                "fingerprint": entry["fingerprint"],
                "package_version": entry["package_version"],
                "sumo_version": entry["sumo_version"],
                "date": entry["date"],
                "evidence_sha256": entry["evidence_sha256"],
            }
            for g in GROUPS:
                gs = s["groups"][g]
                row[f"{g}_throughput"] = gs["throughput"]
                row[f"{g}_travel_time_median"] = gs["released_travel_time_median"]
                row[f"{g}_travel_time_q1"] = gs["released_travel_time_q1"]
                row[f"{g}_travel_time_q3"] = gs["released_travel_time_q3"]
            rows.append(row)

    return rank_rows(rows)


def collided(row: dict[str, Any]) -> bool:
    """A row whose episodes had a collision."""
    return int(row["collisions"]) > 0


def rank_rows(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Sort and rank rows per setting (suite, demand, CAV rate): every collision-free row
    first, by score, then every row with a collision, by score (a collision never pays)."""

    def order(r: dict[str, Any]) -> tuple:
        demands = get_suite(r["suite"]).demands
        return (r["suite"], demands.index(r["demand"]), float(r["cav_rate"]), collided(r),
                float(r["score"]), r["name"])  # fmt: skip

    rows.sort(key=order)
    rank, previous = 0, None
    for row in rows:
        setting = (row["suite"], row["demand"], row["cav_rate"])
        rank = 1 if setting != previous else rank + 1
        previous = setting
        row["rank"] = rank
    return rows


def render_csv(rows: list[dict[str, Any]]) -> str:
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=list(COLUMNS), lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in row.items()})
    return buffer.getvalue()


def verify(root: Path, csv_path: Path) -> None:
    """Refuse a CSV that is not exactly what its evidence gives (schema, values, checksums)."""
    if not csv_path.exists():
        return
    text = csv_path.read_text()
    header = text.splitlines()[0] if text else ""
    if header != ",".join(COLUMNS):
        raise CvtscError(f"{csv_path} has an unknown schema: it was edited or damaged")
    if text != render_csv(build_rows(root)):
        raise CvtscError(
            f"{csv_path} does not match its evidence in {root / 'results'} (hand-edited or "
            "damaged); it is left as it is: `cvtsc-bench leaderboard --rebuild` regenerates it"
        )


def write_csv(root: Path, csv_path: Path) -> list[dict[str, Any]]:
    rows = build_rows(root)
    tmp = csv_path.with_name(csv_path.name + f".{os.getpid()}.part")
    tmp.write_text(render_csv(rows))
    tmp.replace(csv_path)
    return rows


def submit(
    evaluation: Evaluation, name: str, root: Path, csv_path: Path, replace: bool = False
) -> list[dict[str, Any]]:
    """Add a complete evaluation's evidence under ``name`` and regenerate the CSV."""
    if not name or set(name) - NAME_OK:
        raise CvtscError(f"invalid name {name!r}: use letters, digits, '-', '_' and '.'")
    if not evaluation.complete():
        raise CvtscError("the evaluation is not complete: no row is added")
    if evaluation.failures():
        raise CvtscError("the evaluation has failed episodes: no row is added")
    suite = evaluation.suite
    with _locked(root):
        verify(root, csv_path)
        target = root / "results" / suite.id / name
        if target.exists() and not replace:
            raise CvtscError(f"{name!r} is already on the {suite.id} leaderboard (use --replace)")
        staging = Path(tempfile.mkdtemp(prefix=".submit-", dir=root))
        try:
            lines = []
            for task in suite.tasks():
                lines.append(json.dumps(json.loads(evaluation.path_of(task).read_text()),
                                        sort_keys=True))  # fmt: skip
            with gzip.GzipFile(staging / "episodes.jsonl.gz", "wb", mtime=0) as fh:
                fh.write(("\n".join(lines) + "\n").encode())
            manifest = evaluation.manifest()
            entry = {
                "name": name,
                "suite": suite.id,
                "controller": manifest["controller"],
                "label": manifest["label"],
                "fingerprint": manifest["fingerprint"],
                "identity": manifest["identity"],
                "package_version": manifest["package_version"],
                "commit": manifest["commit"],
                "sumo_version": manifest["sumo_version"],
                "date": dt.date.today().isoformat(),
                "evidence_sha256": _checksum(staging / "episodes.jsonl.gz"),
            }
            (staging / "entry.json").write_text(json.dumps(entry, indent=2) + "\n")
            target.parent.mkdir(parents=True, exist_ok=True)
            if target.exists():
                shutil.rmtree(target)
            os.replace(staging, target)
        finally:
            shutil.rmtree(staging, ignore_errors=True)
        return write_csv(root, csv_path)


def format_ranking(rows: list[dict[str, Any]], suite: str | None, cav_rate: float | None) -> str:
    """A ranked plain-text table, one block per setting."""
    picked = [
        r
        for r in rows
        if (suite is None or r["suite"] == get_suite(suite).id)
        and (cav_rate is None or abs(float(r["cav_rate"]) - cav_rate) < 1e-9)
    ]
    if not picked:
        return "no leaderboard rows match"
    lines = []
    previous = None
    for r in picked:
        setting = (r["suite"], r["demand"], r["cav_rate"])
        if setting != previous:
            lines.append("")
            lines.append(f"{r['suite']}  demand {r['demand']}  CAV rate {float(r['cav_rate']):g}")
            lines.append(f"{'rank':>4}  {'name':20}{'score':>9}{'through':>9}{'TT std':>9}"
                         f"{'side TT':>9}{'episodes':>9}{'coll.':>7}{'e-brakes':>9}")  # fmt: skip
            previous = setting
        mark = " !" if collided(r) else ""
        lines.append(
            f"{r['rank']:>4}  {r['name']:20}{float(r['score']):9.1f}"
            f"{100 * float(r['throughput']):8.1f}%{float(r['travel_time_std']):9.1f}"
            f"{float(r['side_travel_time_median']):9.1f}{r['episodes']:>9}"
            f"{r['collisions']:>7}{r['emergency_brakes']:>9}{mark}"
        )
    if any(collided(r) for r in picked):
        lines += ["", "! collided: ranked below every collision-free row of its setting"]
    return "\n".join(lines).lstrip("\n")
