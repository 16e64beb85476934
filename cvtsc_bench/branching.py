"""Copies of a running episode, for planning by simulation (``baselines/lookahead.py``).

A *branch point* is SUMO's saved state (``simulation.saveState``) plus the env's own state
(zones, clocks, halts, the vehicle log), pickled without what another process has its own
copy of: the scenario, its network and intersections, the SUMO session and API, modules.
Another process holding an env of the same scenario resumes it by starting SUMO with
``--load-state`` (not ``simulation.loadState``, which leaves the random number generators
where they were, so two branches of one point would not see the same draws) and taking the
env's state over. Every branch of one point then sees the same draws, so branches differ
only by what their actions do. With :data:`EXACT_OPTIONS` in the saving simulation a branch
replays the saving one exactly (``tests/test_lookahead.py``); without them positions are
saved to the centimetre and the random generators start afresh in each branch, which keeps
branches comparable with each other.
"""

from __future__ import annotations

import importlib
import io
import pickle
import types
from pathlib import Path
from typing import Any

EXACT_OPTIONS = ("--save-state.rng", "true", "--save-state.precision", "12")
"""SUMO options with which a saved state resumes exactly as the saving run goes on."""
OUTPUT_OPTIONS = ("--statistic-output", "--collision-output")
"""Output files a branch must write elsewhere than the episode it copies."""
REBUILT = ("_zone_reader",)
"""Env attributes a branch makes afresh for its own SUMO (the reader's lane subscriptions)."""


def _shared_objects(env: Any) -> dict[int, tuple[str, int]]:
    """id -> persistent key of the objects each process has its own copy of."""
    shared = {id(env.scenario): ("scenario", 0), id(env.network): ("network", 0),
              id(env._session): ("session", 0)}  # fmt: skip
    if env._session.api is not None:
        shared[id(env._session.api)] = ("api", 0)
    for k, inter in enumerate(env.network.intersections):
        shared[id(inter)] = ("intersection", k)
    shared[id(env._episode._cleanup)] = ("inert", 0)  # a copy must never remove the folder
    return shared


def save_point(env: Any, state_file: Path) -> bytes:
    """Save the running episode's SUMO state to ``state_file``; return the env's state."""
    env.sumo.simulation.saveState(str(state_file))
    shared = _shared_objects(env)

    class Pickler(pickle.Pickler):
        def persistent_id(self, obj: Any) -> Any:
            if isinstance(obj, types.ModuleType):
                return ("module", obj.__name__)
            return shared.get(id(obj))

    state = {k: v for k, v in vars(env).items() if k not in REBUILT}
    buffer = io.BytesIO()
    Pickler(buffer, protocol=pickle.HIGHEST_PROTOCOL).dump(state)
    return buffer.getvalue()


def branch_arguments(sumo_arguments: list[str], state_file: Path, outputs: Path) -> list[str]:
    """The copied episode's SUMO arguments, resuming from ``state_file`` and writing its
    outputs into the folder ``outputs``."""
    args = list(sumo_arguments)
    for option in OUTPUT_OPTIONS:
        if option in args:
            k = args.index(option)
            args[k + 1] = str(outputs / Path(args[k + 1]).name)
    return [*args, "--load-state", str(state_file)]


def resume_point(env: Any, state_file: Path, saved: bytes, sumo_arguments: list[str]) -> None:
    """Make ``env`` (of the saving env's scenario and control, in another process) the
    saved episode: SUMO from the saved state, then the env's saved state over its own."""
    env._session.start(sumo_arguments)
    api = env._session.api
    own = {"scenario": lambda k: env.scenario, "network": lambda k: env.network,
           "session": lambda k: env._session, "api": lambda k: api,
           "intersection": lambda k: env.network.intersections[k],
           "inert": lambda k: lambda: None,
           "module": importlib.import_module}  # fmt: skip

    class Unpickler(pickle.Unpickler):
        def persistent_load(self, pid: Any) -> Any:
            kind, key = pid
            return own[kind](key)

    vars(env).update(Unpickler(io.BytesIO(saved)).load())
    env._connect_zone_reader()


def insert_vehicle(
    env: Any,
    vid: str,
    edges: tuple[str, ...],
    lane: int,
    position: float,
    vtype: str,
    is_cav: bool,
) -> None:
    """Give a copy a vehicle its episode never had: on lane ``lane`` of ``edges[0]`` at
    ``position`` (m), driving ``edges``, at the fastest safe speed, known to the env as a CAV
    or not (so that a halt may hold it). It waits to be inserted while its place is taken."""
    api = env.sumo
    route = f"{vid}.route"
    api.route.add(route, list(edges))
    api.vehicle.add(vid, route, typeID=vtype, depart="now", departLane=str(lane),
                    departPos=f"{position:.2f}", departSpeed="max")  # fmt: skip
    env._episode.log.add(vid, env.time, is_cav, tuple(edges))
