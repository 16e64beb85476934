"""Evaluating a controller on a suite: one evidence file per episode, written as it ends.

An interrupted evaluation (Ctrl-C, a killed worker, a SUMO crash) resumes by running the same
command: finished episodes are never redone nor lost. A controller that raises or returns an
invalid action fails its own episodes, each with an ``.error.json`` report, and nothing else.

Layout of an evaluation folder::

    manifest.json                 suite, controller, its identity (fingerprint), versions
    episodes/SETTING/NNN.json     evidence of one episode (see metrics.episode_evidence)
    episodes/SETTING/NNN.error.json   why that episode failed (rerun to retry it)
"""

from __future__ import annotations

import hashlib
import json
import os
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, Future, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Any

from cvtsc_bench import shipped
from cvtsc_bench.controllers import controller_label, load_controller, registered_names
from cvtsc_bench.errors import CvtscError
from cvtsc_bench.metrics import episode_evidence, pool
from cvtsc_bench.runner import RunConfig, run_episode
from cvtsc_bench.scenario import get_scenario
from cvtsc_bench.suite import Suite, Task
from cvtsc_bench.sumo_home import sumo_version
from cvtsc_bench.workers import connect_ray, process_pool


def package_version() -> str:
    from cvtsc_bench import __version__

    return __version__


def controller_identity(spec: str, scenario_name: str) -> dict[str, Any]:
    """What decides a controller's behaviour, declared: the class it names, its options, the
    sha256 of each weight file it may load on the scenario, the defaults it declares beside
    them (``declared_settings``, where any), and, for a one-file submission
    (``file.py:Class``), that file's sha256. Package source edits (a refactor, a comment)
    leave it alone: whether behaviour changed is the replay test's question
    (``tests/test_leaderboard_replay.py`` re-simulates committed episodes)."""
    names = registered_names()
    base = spec.partition("-")[0]
    target = names.get(spec) or (names.get(base) if base in names else spec)
    identity: dict[str, Any] = {"controller": spec, "target": target, "options": {}}
    module_name = target.partition(":")[0]
    if module_name.endswith(".py"):
        identity["source_sha256"] = _sha256(Path(module_name))
    controller = load_controller(spec)
    extra = getattr(controller, "fingerprint_files", None)
    files = list(extra(scenario_name)) if callable(extra) else []
    identity["weights"] = {Path(f).name: _sha256(Path(f)) for f in files}
    settings = getattr(controller, "declared_settings", None)
    declared = settings(scenario_name) if callable(settings) else {}
    if declared:  # defaults beside the weights that decide behaviour (a change budget)
        identity["settings"] = declared
    return identity


def controller_fingerprint(spec: str, scenario_name: str) -> str:
    """A short sha256 of :func:`controller_identity`: the key of evaluations and rows."""
    return fingerprint_of(controller_identity(spec, scenario_name))


def fingerprint_of(identity: dict[str, Any]) -> str:
    """The short sha256 of an identity record."""
    return hashlib.sha256(json.dumps(identity, sort_keys=True).encode()).hexdigest()[:16]


def _sha256(path: Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def source_commit() -> str:
    """The commit of the clone the package runs from (``+`` if it has local changes), or
    empty for an installed package."""
    import subprocess

    checkout = shipped.source_checkout()
    if checkout is None:
        return ""
    try:
        head = subprocess.run(["git", "-C", str(checkout), "rev-parse", "HEAD"],
                              capture_output=True, text=True, timeout=10)  # fmt: skip
        dirty = subprocess.run(["git", "-C", str(checkout), "status", "--porcelain",
                                "--untracked-files=no"],
                               capture_output=True, text=True, timeout=10)  # fmt: skip
    except (OSError, subprocess.SubprocessError):
        return ""
    if head.returncode != 0:
        return ""
    return head.stdout.strip() + ("+" if dirty.stdout.strip() else "")


@dataclass(frozen=True)
class EpisodeJob:
    """Everything a worker needs for one suite episode."""

    suite_id: str
    scenario: str
    controller: str
    cav_rate: float
    demand: str
    duration: float | None
    index: int
    seed: int


def run_job(job: EpisodeJob) -> dict[str, Any]:
    """One suite episode -> its evidence (runs in a worker process)."""
    return run_unit(job, (job.cav_rate,))[0]


def run_unit(job: EpisodeJob, rates: tuple[float, ...]) -> list[dict[str, Any]]:
    """Simulate ``job`` once; the outcome for each CAV rate in ``rates`` (in that order).

    Rates other than ``job.cav_rate`` are only valid for a ``cav_blind`` controller: the
    vehicles are relabelled (a CAV at rate p iff its draw < p), which changes their groups and
    nothing else, because CAVs and HVs share one driver model.
    """
    config = RunConfig(
        scenario=get_scenario(job.scenario),
        controller=job.controller,
        cav_rate=job.cav_rate,
        demand=job.demand,
        episodes=1,
        duration=job.duration,
        seed=job.seed,
    )
    result = run_episode(config, 0)
    outcomes = []
    for rate in rates:
        passages, trips = result.passages, result.trips
        if rate != job.cav_rate:
            passages, trips = _relabel(result.passages, result.trips, result.cav_draws, rate)
        outcomes.append({
            "job": asdict(replace(job, cav_rate=rate)),
            "evidence": episode_evidence(passages, trips, result.safety),
        })  # fmt: skip
    return outcomes


def _relabel(
    passages: list[dict[str, Any]],
    trips: list[dict[str, Any]],
    draws: dict[str, float],
    rate: float,
) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """The rows as they would read at CAV rate ``rate``."""
    if not draws:
        raise CvtscError("CAV rates can only be relabelled for generated demand")

    def cav(vid: str) -> bool:
        return draws[vid] < rate

    new_passages = []
    for row in passages:
        row = dict(row, is_cav=int(cav(row["vehicle"])))
        if row["group"] != "side":
            row["group"] = "main_cav" if row["is_cav"] else "main_hv"
        new_passages.append(row)
    return new_passages, [dict(t, is_cav=int(cav(t["vehicle"]))) for t in trips]


class Evaluation:
    """A suite evaluation folder for one controller."""

    def __init__(self, suite: Suite, controller: str, folder: Path) -> None:
        self.suite, self.controller, self.folder = suite, controller, Path(folder)
        self.scenario = get_scenario(suite.scenario)
        probe = load_controller(controller)
        self.label = controller_label(controller, probe)
        self.cav_blind = bool(getattr(probe, "cav_blind", False))
        self.identity = controller_identity(controller, self.scenario.name)
        self.fingerprint = fingerprint_of(self.identity)

    def manifest(self) -> dict[str, Any]:
        return {
            "suite": self.suite.id,
            "scenario": self.scenario.id,
            "controller": self.controller,
            "label": self.label,
            "fingerprint": self.fingerprint,
            "identity": self.identity,
            "package_version": package_version(),
            "commit": source_commit(),
            "sumo_version": sumo_version(),
        }

    def _check_manifest(self) -> None:
        path = self.folder / "manifest.json"
        mine = self.manifest()
        if path.exists():
            theirs = json.loads(path.read_text())
            for key in ("suite", "controller", "fingerprint", "sumo_version"):
                if theirs.get(key) != mine[key]:
                    raise CvtscError(
                        f"{self.folder} holds an evaluation with another {key} "
                        f"({theirs.get(key)!r}, now {mine[key]!r}): use another --out"
                    )
        else:
            self.folder.mkdir(parents=True, exist_ok=True)
            _write_json(path, mine)

    def path_of(self, task: Task) -> Path:
        return self.folder / "episodes" / task.setting.key / f"{task.index:03d}.json"

    def finished(self, task: Task) -> bool:
        path = self.path_of(task)
        if not path.exists():
            return False
        try:
            json.loads(path.read_text())
        except (OSError, json.JSONDecodeError):
            return False
        return True

    def pending(self) -> list[Task]:
        return [t for t in self.suite.tasks() if not self.finished(t)]

    def units(self, todo: list[Task]) -> list[list[Task]]:
        """Pending tasks grouped into simulations: one each, or for a ``cav_blind``
        controller one per (demand, episode) covering every pending CAV rate."""
        if not self.cav_blind:
            return [[t] for t in todo]
        groups: dict[tuple[str, int], list[Task]] = {}
        for task in todo:
            groups.setdefault((task.setting.demand, task.index), []).append(task)
        return list(groups.values())

    def failures(self) -> list[str]:
        return sorted(
            json.loads(p.read_text())["error"]
            for p in (self.folder / "episodes").glob("*/*.error.json")
        )

    def job(self, task: Task) -> EpisodeJob:
        return EpisodeJob(
            self.suite.id,
            self.scenario.id,
            self.controller,
            task.setting.cav_rate,
            task.setting.demand,
            self.suite.duration,
            task.index,
            task.seed,
        )

    def run(
        self, workers: int = 1, progress: bool = True, ray_address: str | None = None
    ) -> dict[str, Any]:
        """Run every pending episode; return the pooled summary per setting.

        ``ray_address``: run the episodes as tasks on a Ray cluster (``"local"`` starts one
        on this machine with ``workers`` CPUs); results are identical to the local pool.
        """
        self._check_manifest()
        todo = self.pending()
        bar = None
        if progress and todo:
            from tqdm import tqdm

            bar = tqdm(total=len(self.suite.tasks()), initial=len(self.suite.tasks()) - len(todo),
                       desc=f"{self.suite.id} {self.label}", unit="episode")  # fmt: skip
        try:
            if ray_address is not None:
                self._run_ray(todo, ray_address, workers, bar)
            elif workers <= 1:
                for unit in self.units(todo):
                    self._record_unit(unit, _capture(run_unit, *self._unit_job(unit)))
                    if bar is not None:
                        bar.update(len(unit))
            else:
                self._run_parallel(todo, workers, bar)
        finally:
            if bar is not None:
                bar.close()
        return self.summary()

    def _run_parallel(self, todo: list[Task], workers: int, bar: Any) -> None:
        executor = process_pool(workers)
        futures: dict[Future, list[Task]] = {}
        queue = self.units(todo)
        try:
            while queue or futures:
                while queue and len(futures) < 2 * max(workers, 1):
                    unit = queue.pop(0)
                    futures[executor.submit(_capture, run_unit, *self._unit_job(unit))] = unit
                done, _ = wait(futures, return_when=FIRST_COMPLETED)
                for future in done:
                    unit = futures.pop(future)
                    try:
                        outcome = future.result()
                    except BrokenProcessPool:
                        raise CvtscError(
                            "a worker process died (killed, or SUMO crashed); finished episodes "
                            "are kept: run the same command again to resume"
                        ) from None
                    self._record_unit(unit, outcome)
                    if bar is not None:
                        bar.update(len(unit))
        except BaseException:
            for f in futures:
                f.cancel()
            raise
        finally:
            executor.shutdown(wait=True, cancel_futures=True)

    def _run_ray(self, todo: list[Task], address: str, workers: int, bar: Any) -> None:
        started_here = connect_ray(address, workers)
        import ray

        try:
            remote = ray.remote(num_cpus=1)(_ray_job)
            pending = {remote.remote(*self._unit_job(u)): u for u in self.units(todo)}
            while pending:
                done, _ = ray.wait(list(pending), num_returns=1)
                for ref in done:
                    unit = pending.pop(ref)
                    try:
                        outcome = ray.get(ref)
                    except Exception as exc:  # a worker died or the cluster lost it
                        raise CvtscError(
                            f"a Ray task failed ({type(exc).__name__}); finished episodes are "
                            "kept: run the same command again to resume"
                        ) from None
                    self._record_unit(unit, outcome)
                    if bar is not None:
                        bar.update(len(unit))
        finally:
            if started_here:
                ray.shutdown()

    def _unit_job(self, unit: list[Task]) -> tuple[EpisodeJob, tuple[float, ...]]:
        """(job, rates) of a unit for :func:`run_unit`: simulated at its first task's rate."""
        return self.job(unit[0]), tuple(t.setting.cav_rate for t in unit)

    def _record_unit(
        self, unit: list[Task], outcome: list[dict[str, Any]] | dict[str, Any]
    ) -> None:
        """Record a unit's outcomes (one per task), or the one failure of all of them."""
        outcomes = [outcome] * len(unit) if isinstance(outcome, dict) else outcome
        for task, result in zip(unit, outcomes, strict=True):
            self._record(task, result)

    def _record(self, task: Task, outcome: dict[str, Any]) -> None:
        path = self.path_of(task)
        path.parent.mkdir(parents=True, exist_ok=True)
        error_path = path.with_name(f"{task.index:03d}.error.json")
        if "error" in outcome:
            _write_json(error_path, {"task": asdict(task), "error": outcome["error"]})
            return
        error_path.unlink(missing_ok=True)
        _write_json(path, outcome)

    def evidence(self) -> dict[str, list[dict[str, Any]]]:
        """Finished episodes' evidence per setting key."""
        out: dict[str, list[dict[str, Any]]] = {}
        for task in self.suite.tasks():
            if self.finished(task):
                data = json.loads(self.path_of(task).read_text())
                out.setdefault(task.setting.key, []).append(data["evidence"])
        return out

    def complete(self) -> bool:
        return not self.pending()

    def summary(self) -> dict[str, Any]:
        evidence = self.evidence()
        return {
            setting.key: {"setting": asdict(setting), **pool(evidence[setting.key])}
            for setting in self.suite.settings()
            if setting.key in evidence
        }


def _capture(
    fn: Callable[..., list[dict[str, Any]]], job: EpisodeJob, rates: tuple[float, ...]
) -> list[dict[str, Any]] | dict[str, Any]:
    """Run a unit; a failure becomes one report instead of an exception."""
    try:
        return fn(job, rates)
    except CvtscError as exc:
        return {"error": f"episode {job.demand} cav {job.cav_rate:g} #{job.index}: {exc}"}


def _ray_job(job: EpisodeJob, rates: tuple[float, ...]) -> list[dict[str, Any]] | dict[str, Any]:
    """The body of one Ray task (a top-level function, so workers can import it)."""
    return _capture(run_unit, job, rates)


def _write_json(path: Path, data: Any) -> None:
    tmp = path.with_name(path.name + f".{os.getpid()}.part")
    tmp.write_text(json.dumps(data, indent=1, sort_keys=True) + "\n")
    tmp.replace(path)


def format_tables(suite: Suite, label: str, summary: dict[str, Any]) -> str:
    """Tables shaped like the paper's Table II (throughput) and IV (mean travel time):
    rows are demands, columns CAV rates."""
    rates = suite.cav_rates
    lines = [f"{suite.id}  controller={label}"]
    for title, key, fmt in (
        ("Average travel time over all vehicles [s]", "travel_time_mean", "{:.1f}"),
        ("Std of travel time over all vehicles [s]", "travel_time_std", "{:.1f}"),
        ("Throughput [%]", "throughput", "{:.1%}"),
    ):
        lines.append("")
        lines.append(title)
        lines.append(f"{'demand':>12}" + "".join(f"{f'CAV {r:.0%}':>10}" for r in rates))
        for demand in suite.demands:
            cells = []
            for r in rates:
                cell = summary.get(f"cav{round(100 * r):02d}-{demand}")
                cells.append(fmt.format(cell[key]).rstrip("%") if cell else "-")
            lines.append(f"{demand:>12}" + "".join(f"{c:>10}" for c in cells))
    return "\n".join(lines)
