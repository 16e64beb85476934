"""What a scenario is: a net plus one small declaration, versioned (``t3-v0``).

Shipped scenarios live in ``scenarios/NAME/`` (installed as ``cvtsc_bench.scenarios``) as plain
SUMO sources, the built ``.net.xml`` and a declaration per version (``scenario.toml``, and
``scenario-vN.toml`` for later versions over the same net). A user's own net becomes a
scenario through :func:`custom_scenario`. The env never branches on a scenario's name.
"""

from __future__ import annotations

import tomllib
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from functools import cache
from pathlib import Path

from cvtsc_bench import grids, shipped
from cvtsc_bench.demand import (
    ARRIVALS,
    VEHICLE_SPACING,
    CountTable,
    DemandSpec,
    load_counts,
    parse_demand,
)
from cvtsc_bench.errors import CvtscError
from cvtsc_bench.generator import (
    FAMILY,
    HELD_OUT_SEEDS,
    INTERNAL_JUNCTION_WIDTH,
    draw_layout,
    generated_net,
    parse_instance,
)
from cvtsc_bench.generator import VERSION as GENERATOR_VERSION
from cvtsc_bench.network import Network, load_network
from cvtsc_bench.versioning import pick

PINNED_SUMO_OPTIONS: tuple[str, ...] = (
    "--time-to-teleport",
    "-1",
    "--collision.check-junctions",
    "true",
    "--collision.action",
    "remove",
    "--step-length",
    "1",
)
"""Options every scenario runs with (a scenario may add more); ``--seed`` is set per episode."""


@dataclass(frozen=True)
class BuildSpec:
    """How the committed ``.net.xml`` is rebuilt from its plain sources with netconvert."""

    nodes: str
    edges: str
    connections: str = ""
    options: tuple[str, ...] = ()


@dataclass(frozen=True)
class Scenario:
    """A scenario: everything needed to simulate and score it, as data."""

    name: str
    version: int
    title: str
    net_file: Path
    directory: Path | None = None
    build: BuildSpec | None = None
    zone_range: float = 150.0
    vehicle_spacing: float = VEHICLE_SPACING
    flow_range: tuple[float, float] = (0.0, 3000.0)
    default_demand: str = "1000-2000"
    counts_file: Path | None = None
    train_duration: float = 1200.0
    test_duration: float = 3600.0
    sumo_options: tuple[str, ...] = PINNED_SUMO_OPTIONS
    arrivals: str = "poisson"
    """How generated demand spaces a route's vehicles: ``poisson`` or ``even``
    (``demand.ARRIVALS``; the declaration's ``[demand] arrivals``)."""
    depart_speed: str = "max"
    """SUMO's ``departSpeed`` for generated vehicles (the declaration's ``[demand]
    depart_speed``)."""
    vehicle_attributes: tuple[tuple[str, str], ...] = ()
    """SUMO vType attributes replacing or adding to the shipped vehicle types' (the
    declaration's ``[vehicles]`` table, e.g. ``jmTimegapMinor``); generated demand only."""
    route_file: Path | None = None
    cav_types: tuple[str, ...] = ("cav",)
    agents: tuple[str, ...] | None = None
    courtesy_clearance: bool = False
    """A CAV halted on a movement that itself yields resumes only once no vehicle that yields
    to it is inside or entering the junction (``actuators.CourtesyStops``). On for users'
    nets and ``random-junction-v1``; the v0 scenarios and ``random-junction-v0`` keep their
    published behaviour (off; the declaration's ``[control] clearance``)."""
    light_clearance: bool = False
    """A light's all-red lasts while a vehicle whose link is red is still inside the junction
    (``actuators.JunctionClearance``), for the env's phases and for programs that run by
    themselves. On for users' nets; off in the v0 scenarios (the declaration's
    ``[control] light_clearance``)."""
    merge_guard: bool = False
    """An experiment (off everywhere): with ``light_clearance``, the env's phases also stop a
    green link (amber, then red) while a vehicle is on an internal lane that its own lane
    after the waiting point merges with unwatched (``junction_model.unwatched_merges``), the
    order SUMO's junction model leaves out there (``actuators.JunctionClearance.merging``)."""
    own_lights: bool = False
    """The net has traffic lights of its own: light controllers drive those (each light of a
    single junction), not lights added at the priority junctions."""
    reprocess: bool = False
    """Run the net as the installed netconvert re-writes it (:func:`reprocessed_net`), so
    that every junction's right-of-way is today's SUMO's. On for users' nets (written by any
    netconvert); the shipped and generated nets are built with the pinned SUMO already."""
    light_phases: str = "derived"
    """The green phases of the lights added at priority junctions (the signalized variant):
    ``derived`` from the road's rules (``Intersection.signal_phases``: no permissive
    main-road turn, one phase per side-road approach), or ``program``: the green states of
    the program netconvert builds for them (opposing approaches together, permissive turns
    included; faster, but SUMO's junction model can let a permissive turner meet oncoming
    traffic in a steady green, which no clearance touches; a turner stuck inside past the
    clearance's bound is guarded by the links crossing it staying red:
    ``tests/test_signals.py``). The declaration's ``[control] light_phases``."""
    min_green: float = 0.0
    """s a green of the env's lights is shown before it may change (the declaration's
    ``[control] min_green``; 0: none, the published behaviour of the shipped scenarios)."""
    internal_junction_width: float | None = None
    """m: the vehicle width for which netconvert places the internal junctions (the waiting
    points inside a junction) when the net is rebuilt at run time: re-processed, or made
    signalized. None: netconvert's default (1.8 m), the published behaviour; users' nets
    (v1 on) and ``random-junction-v3`` have :data:`INTERNAL_JUNCTION_WIDTH`, at which SUMO's
    left turners stop driving into vehicles waiting at those points."""
    notes: dict[str, str] = field(default_factory=dict)
    instance: str = ""
    """Which member of a generated family (its seed); empty for a single scenario."""

    @property
    def id(self) -> str:
        """``t3-v0``; a generated family's member adds its seed: ``random-junction-v1:17``."""
        base = f"{self.name}-v{self.version}"
        return f"{base}:{self.instance}" if self.instance else base

    @property
    def counts(self) -> CountTable | None:
        return load_counts(self.counts_file) if self.counts_file else None

    @property
    def demand_periods(self) -> tuple[str, ...]:
        table = self.counts
        return tuple(table.periods) if table else ()

    def network(self) -> Network:
        """The parsed net for courtesy control (cached per scenario file and zone settings)."""
        return _cached_network(
            str(self.run_net_file()), self.zone_range, self.vehicle_spacing, self.agents
        ).require_agents(name=self.net_file.name)

    def run_net_file(self) -> Path:
        """The net the env runs (for courtesy control; a signalized variant adds lights to
        it): the declared file, or its re-processed copy where :attr:`reprocess` says so."""
        return self._reprocessed() if self.reprocess else self.net_file

    def signals_net_file(self, kind: str = "signals") -> Path:
        """A signalized variant's net: the same net with a traffic light at every agent.

        ``signals``: a static program the env drives phase by phase; ``static``: the same net,
        its programs running by themselves; ``actuated``: SUMO's own actuated program
        (netconvert's defaults), which runs by itself. A net with lights of its own keeps them
        (re-processed where :attr:`reprocess` says so; ``actuated`` rebuilds their programs as
        actuated ones).
        """
        if kind not in TLS_KINDS:
            raise CvtscError(f"unknown signal variant {kind!r}; valid: {', '.join(TLS_KINDS)}")
        width = self.internal_junction_width
        if self.own_lights:
            if kind == "actuated":
                return _built_signals_net(str(self.net_file), None, kind, width)
            return self.run_net_file()
        if kind == "static":
            kind = "signals"
        if self.directory is not None:
            return self.directory / self.net_file.name.replace(".net.xml", f".{kind}.net.xml")
        return _built_signals_net(str(self.net_file), self.agent_ids(), kind, width)

    def _reprocessed(self) -> Path:
        return reprocessed_net(self.net_file, self.internal_junction_width)

    def agent_ids(self) -> tuple[str, ...]:
        return tuple(i.id for i in self.network().intersections)

    def signals_network(self, kind: str = "signals") -> Network:
        """The parsed signalized variant (agents: the same junctions, now traffic lights; or
        the net's own lights)."""
        return _cached_network(
            str(self.signals_net_file(kind)),
            self.zone_range,
            self.vehicle_spacing,
            None if self.own_lights else self.agent_ids(),
            signalized=True,
            program_phases=self.light_phases == "program",
        ).require_agents(signalized=True, name=self.net_file.name)

    def parse_demand(self, text: str | None) -> DemandSpec:
        return parse_demand(text or self.default_demand, self.demand_periods)

    def episode_duration(self, spec: DemandSpec) -> float:
        """Default episode length for a demand: the counts' span, or the test duration."""
        if spec.kind == "counts" and self.counts is not None:
            return self.counts.duration(spec.period)
        if spec.kind == "train":
            return self.train_duration
        return self.test_duration


def net_stem(path: Path) -> str:
    """A net file's name without ``.net.xml`` (or ``.net.xml.gz``, ``.xml``)."""
    name = path.name
    for suffix in (".gz", ".xml", ".net"):
        name = name.removesuffix(suffix)
    return name


@cache
def _cached_network(
    net_file: str,
    zone_range: float,
    spacing: float,
    agents: tuple[str, ...] | None,
    signalized: bool = False,
    program_phases: bool = False,
) -> Network:
    return load_network(
        net_file,
        zone_range,
        spacing,
        list(agents) if agents else None,
        signalized=signalized,
        require_agents=False,
        own_programs=signalized and (agents is None or program_phases),
    )


TLS_KINDS = {"signals": "static", "static": "static", "actuated": "actuated"}
ACTUATED_ALL_RED = 2
"""s of all-red after each amber in SUMO's actuated programs (as the env's ``ALL_RED``)."""
"""Signalized variants: name -> netconvert's --tls.default-type."""


def signals_netconvert_args(
    net_file: Path,
    agents: tuple[str, ...] | None,
    out: Path,
    kind: str = "signals",
    internal_junction_width: float | None = None,
) -> list[str]:
    """netconvert arguments that turn a net into its signalized variant (``agents`` None:
    the net's own lights, their programs rebuilt; ``internal_junction_width``: see
    :attr:`Scenario.internal_junction_width`).

    SUMO's actuated programs get the same all-red clearance after every amber as the env's
    own phases (``ALL_RED`` s): netconvert's defaults have none, and with junction collision
    checks on, vehicles that entered on amber then collided with the next phase's.
    """
    where = ["--tls.rebuild"] if agents is None else ["--tls.set", ",".join(agents)]
    clearance = ["--tls.allred.time", str(ACTUATED_ALL_RED)] if kind == "actuated" else []
    return [
        "--sumo-net-file",
        str(net_file),
        *where,
        "--tls.default-type",
        TLS_KINDS[kind],
        *clearance,
        *width_options(internal_junction_width),
        "-o",
        str(out),
    ]


def width_options(internal_junction_width: float | None) -> list[str]:
    """netconvert's option for :attr:`Scenario.internal_junction_width` (none for None)."""
    if internal_junction_width is None:
        return []
    return ["--internal-junctions.vehicle-width", f"{internal_junction_width:g}"]


def reprocessed_net(
    net_file: Path, internal_junction_width: float | None = INTERNAL_JUNCTION_WIDTH
) -> Path:
    """``net_file`` as the installed netconvert writes it (``netconvert -s NET -o COPY``, once
    per process, in a temp folder): the same roads, connections and light programs, each
    junction's right-of-way derived anew, and the internal junctions placed for a vehicle of
    ``internal_junction_width`` m (users' nets: :data:`INTERNAL_JUNCTION_WIDTH`; None:
    netconvert's 1.8 m, as before users' nets v1; at 1.8 m road signs collided on SUMO's
    ``game/fkk_in`` Ingolstadt net, ``experiments/internal_junction_width.py --real-nets``).
    A net written by an older netconvert may carry rows today's would not: in sumolib's
    RiLSA_example4 ``net.net.xml`` a through link yields to none of the left turns green
    beside it, and SUMO's vehicles collide under the net's own program
    (``tests/test_real_nets.py``); on SUMO's own ``game/DRT`` OpenStreetMap import 222 of
    4206 rows differ, and a 30-minute road-signs episode there collided twice as
    published, never re-processed; on ``game/bs3d`` it jammed
    (``experiments/right_of_way_drift.py --run``)."""
    return _reprocessed_net(Path(net_file), internal_junction_width)


@cache
def _reprocessed_net(net_file: Path, internal_junction_width: float | None) -> Path:
    """:func:`reprocessed_net`, cached on both arguments however they are passed."""

    def arguments(out: Path) -> list[str]:
        return ["--sumo-net-file", str(net_file), *width_options(internal_junction_width),
                "-o", str(out)]  # fmt: skip

    return _netconvert_copy(str(net_file), "reprocessed", arguments, "re-process")


@cache
def _built_signals_net(
    net_file: str, agents: tuple[str, ...] | None, kind: str, width: float | None
) -> Path:
    """Build (once per process) the signalized variant of a user's net in a temp folder."""

    def arguments(out: Path) -> list[str]:
        return signals_netconvert_args(Path(net_file), agents, out, kind, width)

    return _netconvert_copy(net_file, kind, arguments, f"build the {kind} variant of")


def _netconvert_copy(
    net_file: str, label: str, arguments: Callable[[Path], list[str]], what: str
) -> Path:
    """Run netconvert on ``net_file`` into ``STEM.LABEL.net.xml`` in a new temp folder
    (``arguments(out)``), removed when the process exits (each process makes its own); its
    failure is one line saying it could not ``what`` the net."""
    import atexit
    import shutil
    import subprocess
    import tempfile

    from cvtsc_bench.sumo_home import sumo_binary

    folder = Path(tempfile.mkdtemp(prefix="cvtsc-net-"))
    atexit.register(shutil.rmtree, folder, True)
    out = folder / (net_stem(Path(net_file)) + f".{label}.net.xml")
    done = subprocess.run([sumo_binary("netconvert"), *arguments(out)], capture_output=True,
                          text=True)  # fmt: skip
    if done.returncode != 0:
        raise CvtscError(f"netconvert could not {what} {net_file}: {done.stderr[:300]}")
    return out


def _from_declaration(directory: Path, file_name: str = "scenario.toml") -> Scenario:
    decl_path = directory / file_name
    try:
        decl = tomllib.loads(decl_path.read_text())
    except (OSError, tomllib.TOMLDecodeError) as exc:
        raise CvtscError(f"cannot read scenario declaration {decl_path}: {exc}") from None
    build = decl.get("build")
    zone = decl.get("zone", {})
    demand = decl.get("demand", {})
    if demand.get("arrivals", "poisson") not in ARRIVALS:
        raise CvtscError(f"{decl_path}: [demand] arrivals must be one of {', '.join(ARRIVALS)}")
    episode = decl.get("episode", {})
    sumo = decl.get("sumo", {})
    control = decl.get("control", {})
    return Scenario(
        name=decl["name"],
        version=int(decl["version"]),
        title=decl.get("title", decl["name"]),
        net_file=directory / decl["net"],
        directory=directory,
        build=BuildSpec(
            nodes=build["nodes"],
            edges=build["edges"],
            connections=build.get("connections", ""),
            options=tuple(build.get("options", ())),
        )
        if build
        else None,
        zone_range=float(zone.get("range", 150.0)),
        vehicle_spacing=float(zone.get("vehicle_spacing", VEHICLE_SPACING)),
        flow_range=tuple(demand.get("flow_range", (0.0, 3000.0))),  # type: ignore[arg-type]
        default_demand=str(demand.get("default", "1000-2000")),
        arrivals=str(demand.get("arrivals", "poisson")),
        depart_speed=str(demand.get("depart_speed", "max")),
        courtesy_clearance=bool(control.get("clearance", False)),
        light_clearance=bool(control.get("light_clearance", False)),
        light_phases=_light_phases(control, decl_path),
        min_green=float(control.get("min_green", 0.0)),
        counts_file=directory / demand["counts"] if demand.get("counts") else None,
        train_duration=float(episode.get("train", 1200)),
        test_duration=float(episode.get("test", 3600)),
        sumo_options=PINNED_SUMO_OPTIONS + tuple(sumo.get("options", ())),
        vehicle_attributes=tuple((str(k), str(v)) for k, v in decl.get("vehicles", {}).items()),
        notes={k: str(v) for k, v in decl.get("notes", {}).items()},
    )


USERS_NET_VERSION = 3
"""How users' nets run (``custom:NAME-v3``): v0 re-processed with netconvert's internal
junctions for a 1.8 m vehicle; v1 for :data:`INTERNAL_JUNCTION_WIDTH`, also in their
signalized variants; v2 as v1, with a light's own green states serving the movements
whose every lane they let go (:func:`cvtsc_bench.network.program_phases`; of the SUMO
package's lit nets only Ingolstadt's and fokr_bs's phases change); v3 (today) as v2, run
with :data:`USERS_NET_SUMO_OPTIONS`."""
JUNCTION_BLOCKER_PATIENCE = 60.0
"""s a vehicle stands inside a junction before SUMO's other vehicles on a user's net stop
yielding to it (SUMO's ``--ignore-junction-blocker``, users' nets v3). Without teleports a
deadlock of SUMO's junction model lasts to the episode's end: at a merge inside a junction
two vehicles each wait for the other, and every queue behind them freezes (Ingolstadt's
``gneJ21``, ``experiments/junction_lock.py``). Drivers would sort that out in seconds; after
this long SUMO's do. It changes who yields, not the room on a lane: a vehicle whose exit is
full still waits for it; collisions count as ever."""
USERS_NET_SUMO_OPTIONS: tuple[str, ...] = (
    *PINNED_SUMO_OPTIONS,
    "--ignore-junction-blocker",
    f"{JUNCTION_BLOCKER_PATIENCE:g}",
)
"""The options users' nets run with (the plain ``sumo`` runs that benchmarks compare them
with take the same)."""
USERS_NET_MIN_GREEN = 5.0
"""s a green of the env's lights shows at least on a user's net (``Scenario.min_green``)."""
LIGHT_PHASES = ("derived", "program")
"""The kinds of green phases of lights added at priority junctions (``light_phases``)."""


def _light_phases(control: dict, where: Path) -> str:
    value = control.get("light_phases", "derived")
    if value not in LIGHT_PHASES:
        choices = ", ".join(LIGHT_PHASES)
        raise CvtscError(f"{where}: [control] light_phases must be one of {choices}")
    return str(value)


@cache
def shipped_scenarios() -> dict[str, Scenario]:
    """All shipped scenarios by id (``t3-v0``)."""
    found: dict[str, Scenario] = {}
    root = shipped.scenarios_folder()
    for directory in sorted(p for p in root.iterdir() if (p / "scenario.toml").is_file()):
        for declaration in sorted(directory.glob("scenario*.toml")):
            scenario = _from_declaration(directory, declaration.name)
            if scenario.id in found:
                raise CvtscError(f"{declaration}: {scenario.id} is declared twice")
            found[scenario.id] = scenario
    return found


def get_scenario(name: str) -> Scenario:
    """A shipped scenario by id (``t3-v0``) or by name (``t3``: its newest version), a
    generated junction (``random-junction:SEED``) or a generated grid (``random-grid:SEED``)."""
    member = parse_instance(name)
    if member is not None:
        version, seed = member
        return generated_scenario(seed, version)
    seed = grids.parse_grid(name)
    if seed is not None:
        return generated_grid_scenario(seed)
    return pick(name, shipped_scenarios(), "scenario")


@cache
def generated_scenario(seed: int, version: int = GENERATOR_VERSION) -> Scenario:
    """Member ``seed`` of ``random-junction-v{version}`` (see :mod:`cvtsc_bench.generator`).
    v1-v3 run as a user's net does (both clearances on, the users' minimum green); v2
    on nets whose turn pockets keep the main road's lanes in line (``roadCenter``: v1's
    made SUMO itself collide under road signs, ``experiments/pocket_collisions.py``); v3 on
    v2's nets with the internal junctions placed for a wider vehicle; v0
    keeps its published behaviour, with neither clearance: a CAV released at the line there
    can drive into a vehicle that yields to it and went while it stood
    (``tests/test_safety.py``)."""
    layout = draw_layout(seed)
    guarded = version >= 1
    legs = "/".join(str(len(legs) + 2) for legs in layout.side_legs)
    return Scenario(
        name=FAMILY,
        version=version,
        title=f"generated junctions, seed {seed}: {layout.junctions} junction(s) with "
        f"{legs} legs, {layout.main_lanes}-lane main road",
        net_file=generated_net(seed, version),
        instance=str(seed),
        courtesy_clearance=guarded,
        light_clearance=guarded,
        min_green=USERS_NET_MIN_GREEN if guarded else 0.0,
        internal_junction_width=INTERNAL_JUNCTION_WIDTH if version >= 3 else None,
        notes={"held_out": str(seed >= HELD_OUT_SEEDS).lower()},
    )


@cache
def generated_grid_scenario(seed: int) -> Scenario:
    """Member ``seed`` of ``random-grid-v0`` (see :mod:`cvtsc_bench.grids`): a new family, so
    it runs as a user's net does (both clearances on, the users' minimum green)."""
    layout = grids.draw_grid(seed)
    return Scenario(
        name=grids.FAMILY,
        version=grids.VERSION,
        title=f"generated grid, seed {seed}: {layout.columns} x {layout.rows} junctions, "
        f"{layout.main_lanes}-lane roads with priority",
        net_file=grids.generated_grid(seed),
        instance=str(seed),
        courtesy_clearance=True,
        light_clearance=True,
        min_green=USERS_NET_MIN_GREEN,
        notes={"held_out": str(seed >= HELD_OUT_SEEDS).lower()},
    )


def custom_scenario(
    net_file: str | Path,
    route_file: str | Path | None = None,
    cav_types: tuple[str, ...] = ("cav",),
    zone_range: float = 150.0,
    internal_junction_width: float | None = INTERNAL_JUNCTION_WIDTH,
) -> Scenario:
    """A scenario for any SUMO net (and optionally its route file).

    Courtesy controllers act on its priority junctions; light controllers on its own traffic
    lights where it has some, else on lights added at the priority junctions (phases derived
    from the road's rules). Both clearances are on, and the env's lights hold each green at
    least :data:`USERS_NET_MIN_GREEN` s. ``internal_junction_width``: see
    :attr:`Scenario.internal_junction_width` (another width than users' nets run at is for
    experiments on the width itself).
    """
    net_path = Path(net_file)
    try:
        runs_on = reprocessed_net(net_path, internal_junction_width)  # what network() parses
    except CvtscError:
        _cached_network(str(net_path), zone_range, VEHICLE_SPACING, None)  # a clear error
        raise
    network = _cached_network(str(runs_on), zone_range, VEHICLE_SPACING, None)
    if not network.intersections and not network.light_junctions:
        network.require_agents(name=net_path.name)  # one line: nothing to control
    scenario = Scenario(
        name=f"custom:{net_stem(net_path)}",
        version=USERS_NET_VERSION,
        title=f"custom net {net_path.name}",
        net_file=net_path,
        zone_range=zone_range,
        route_file=Path(route_file) if route_file else None,
        cav_types=tuple(cav_types),
        own_lights=network.light_junctions > 0,
        reprocess=True,
        sumo_options=USERS_NET_SUMO_OPTIONS,
        courtesy_clearance=True,
        light_clearance=True,
        min_green=USERS_NET_MIN_GREEN,
        internal_junction_width=internal_junction_width,
    )
    if scenario.route_file is not None:
        from cvtsc_bench.demand import read_route_file

        read_route_file(scenario.route_file, network)
    return scenario


def with_overrides(scenario: Scenario, **changes: object) -> Scenario:
    """A copy of ``scenario`` with some fields changed (e.g. ``agents``)."""
    return replace(scenario, **changes)  # type: ignore[arg-type]


def build_net(scenario: Scenario, out: Path) -> Path:
    """Rebuild a shipped scenario's net from its plain sources into ``out`` (netconvert)."""
    import subprocess

    from cvtsc_bench.sumo_home import sumo_binary

    if scenario.build is None or scenario.directory is None:
        raise CvtscError(f"{scenario.id} has no plain sources to build from")
    b = scenario.build
    cmd = [sumo_binary("netconvert"), "--node-files", b.nodes, "--edge-files", b.edges]
    if b.connections:
        cmd += ["--connection-files", b.connections]
    cmd += [*b.options, "-o", str(Path(out).resolve())]
    done = subprocess.run(cmd, cwd=scenario.directory, capture_output=True, text=True)
    if done.returncode != 0:
        raise CvtscError(f"netconvert failed for {scenario.id}: {done.stderr.strip()[:300]}")
    return Path(out)


def build_signals_net(scenario: Scenario, out: Path, kind: str = "signals") -> Path:
    """Build a scenario's signalized variant from its committed net into ``out``."""
    import subprocess

    from cvtsc_bench.sumo_home import sumo_binary

    args = signals_netconvert_args(
        scenario.net_file, scenario.agent_ids(), Path(out).resolve(), kind
    )
    done = subprocess.run([sumo_binary("netconvert"), *args], capture_output=True, text=True)
    if done.returncode != 0:
        raise CvtscError(f"netconvert failed for {scenario.id}: {done.stderr.strip()[:300]}")
    return Path(out)
