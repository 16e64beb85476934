"""One simulated episode: its demand and route file, the SUMO session, the vehicle log, and
the record it leaves. The env drives it step by step and knows nothing of route files or
SUMO's output files.
"""

from __future__ import annotations

import shutil
import tempfile
import weakref
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from cvtsc_bench.demand import (
    DemandEpisode,
    DemandSpec,
    episode_demand,
    is_cav_in_route_file,
    write_route_file,
)
from cvtsc_bench.network import Intersection, Network
from cvtsc_bench.records import EpisodeRecord
from cvtsc_bench.scenario import Scenario
from cvtsc_bench.sim import SumoSession, collision_action, read_collisions, read_statistics
from cvtsc_bench.vehicle_log import VehicleLog


class SumoEpisode:
    """The simulation side of an env's episodes (one at a time, in a private work folder)."""

    def __init__(
        self,
        scenario: Scenario,
        network: Network,
        demand: DemandSpec,
        cav_rate: float | None,
        duration: float,
        fixed_routes: dict[str, tuple[float, str, tuple[str, ...]]] | None,
        extra_options: tuple[str, ...],
        session: SumoSession,
    ) -> None:
        self.scenario, self.network, self.demand = scenario, network, demand
        self.cav_rate, self.duration = cav_rate, duration
        self.fixed_routes = fixed_routes
        """A user route file's vehicles; None: demand is generated per episode."""
        self.extra_options = extra_options
        self.session = session
        self.workdir = Path(tempfile.mkdtemp(prefix="cvtsc-"))
        self._cleanup = weakref.finalize(self, shutil.rmtree, self.workdir, ignore_errors=True)
        self.seed: int | None = None
        self.route_file: Path | None = None
        self.demand_episode: DemandEpisode | None = None
        self.log = VehicleLog()

    @property
    def api(self) -> Any:
        return self.session.api

    def start(self, seed: int) -> None:
        """Draw the episode's demand (or take the route file's), write it, start SUMO."""
        self.seed, self.log = seed, VehicleLog()
        if self.fixed_routes is not None:
            self.route_file = self.scenario.route_file
            self.demand_episode = None
            for vid, (depart, vtype, edges) in self.fixed_routes.items():
                if depart <= self.duration:
                    self.log.add(vid, depart, self.is_cav(vid, vtype), edges)
        else:
            self.demand_episode = episode_demand(
                self.network.routes, self.demand, self.scenario.counts, self.duration, seed,
                self.scenario.arrivals,
            )  # fmt: skip
            routes = {r.name: r.edges for r in self.network.routes}
            self.route_file = self.workdir / f"episode-{seed}.rou.xml"
            rate = self.cav_rate if self.cav_rate is not None else 0.0
            scenario = self.scenario
            write_route_file(self.route_file, self.demand_episode, self.network.routes, rate,
                             scenario.vehicle_attributes, scenario.depart_speed)  # fmt: skip
            for v in self.demand_episode.vehicles:
                self.log.add(v.id, v.depart, v.is_cav(rate), routes[v.route])
        for output in ("statistics.xml", "collisions.xml"):
            (self.workdir / output).unlink(missing_ok=True)
        self.session.start(self.sumo_arguments())

    def sumo_arguments(self) -> list[str]:
        """The SUMO command-line arguments of the current episode (without the binary)."""
        assert self.route_file is not None and self.seed is not None
        outputs = ["--statistic-output", str(self.workdir / "statistics.xml"),
                   "--collision-output", str(self.workdir / "collisions.xml")]  # fmt: skip
        return [
            "-n", str(self.network.path), "-r", str(self.route_file),
            *self.scenario.sumo_options, *self.extra_options,
            "--seed", str(self.seed % 2**31), "--end", str(self.duration), *outputs,
            "--no-step-log", "true", "--no-warnings", "true",
        ]  # fmt: skip

    @property
    def sumo_options(self) -> tuple[str, ...]:
        """The SUMO options of the current episode (recorded with results)."""
        return (*self.scenario.sumo_options, *self.extra_options, "--seed", str(self.seed))

    def is_cav(self, vid: str, vtype: str) -> bool:
        """Whether a vehicle of a user route file is a CAV (see ``is_cav_in_route_file``)."""
        return is_cav_in_route_file(
            vid, vtype, int(self.seed or 0), self.cav_rate, self.scenario.cav_types
        )

    def track(self, now: float) -> None:
        """After a step: register vehicles SUMO inserted that we did not know (a user's
        ``<flow>``) and the arrivals."""
        api = self.api
        for vid in api.simulation.getDepartedIDList():
            if vid not in self.log:
                scheduled = api.vehicle.getDeparture(vid) - api.vehicle.getDepartDelay(vid)
                vtype = api.vehicle.getTypeID(vid)
                self.log.add(vid, scheduled, self.is_cav(vid, vtype), api.vehicle.getRoute(vid))
        for vid in api.simulation.getArrivedIDList():
            self.log.arrived(vid, now)

    def finish(self, now: float, intersections: Iterable[Intersection]) -> EpisodeRecord:
        """Close SUMO (flushing its statistics) and assemble the episode's record."""
        api = self.api
        for vid in api.simulation.getPendingVehicles():
            if vid not in self.log:
                scheduled = now - api.vehicle.getDepartDelay(vid)
                vtype = api.vehicle.getTypeID(vid)
                self.log.add(vid, scheduled, self.is_cav(vid, vtype),
                             tuple(api.vehicle.getRoute(vid)))  # fmt: skip
        self.session.close()
        safety = read_statistics(self.workdir / "statistics.xml")
        collisions = read_collisions(self.workdir / "collisions.xml", self.network.junction_of_lane)
        if collision_action(self.sumo_options) == "remove":
            self.log.mark_collided(collisions)
        inters = list(intersections)
        return EpisodeRecord(
            scenario=self.scenario.id,
            duration=self.duration,
            seed=int(self.seed or 0),
            cav_rate=self.cav_rate,
            demand=self.demand.label if self.fixed_routes is None else "route-file",
            vehicles=self.log.close(inters),
            movements={i.id: tuple((m.name, m.main_road) for m in i.movements) for i in inters},
            safety=safety,
            sumo_options=self.sumo_options,
            collisions=collisions,
        )

    def close(self) -> None:
        self.session.close()
        self._cleanup()
