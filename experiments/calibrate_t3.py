"""Why road signs on t3-v0 are more congested than the paper's (issue 16): each candidate
cause measured on the same seeds against Table II's and Fig. 4's road-signs figures.

Every candidate is t3-v0 with one thing changed (its geometry rebuilt with netconvert, a SUMO
option, a vehicle-type attribute, or how arrivals are drawn); a combination is marked ``+``.
Road signs (no controller acts) run one-hour episodes at each of the paper's five density
levels, 50 % CAVs (road signs do not see them), seeds from 500 000 (the leaderboard's test
seeds and the training seeds are elsewhere). The table gives throughput and mean travel time
over all vehicles per level, beside the paper's, and whether the candidate meets the issue's
bar at every level (throughput within 3 points, mean travel time within 25 %).

    python experiments/calibrate_t3.py                      # every candidate, 4 seeds
    python experiments/calibrate_t3.py --only v0,even-arrivals --episodes 2
    # the same under the SUMO of the paper's time, in a venv of its own:
    python -m venv /tmp/sumo114 && /tmp/sumo114/bin/pip install eclipse-sumo==1.14.1 \
        libsumo==1.14.1 sumolib==1.14.1 traci==1.14.1 numpy gymnasium pettingzoo tqdm
    PYTHONPATH=. /tmp/sumo114/bin/python experiments/calibrate_t3.py --only v0,rebuilt

Results go to ``experiments/calibrate-t3.json`` (``--out``), merged by candidate, with the
SUMO version and the settings; ``--table`` prints the table of what the file holds.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import re
import subprocess
import tempfile
from pathlib import Path

from paper_comparison import PAPER_THROUGHPUT, PAPER_TRAVEL
from readme_block import update_block

from cvtsc_bench.runner import RunConfig, run
from cvtsc_bench.scenario import Scenario, get_scenario
from cvtsc_bench.sumo_home import sumo_binary, sumo_version

HERE = Path(__file__).resolve().parent
CALIBRATION_PAGE = HERE.parent / "docs" / "calibration.md"
"""Where the table lives (the README links to it)."""
LEVELS = ("0-1000", "500-1500", "1000-2000", "1500-2500", "2000-3000")
SEED = 500_000
BEGIN = "<!-- calibration:begin (python experiments/calibrate_t3.py --readme) -->"
END = "<!-- calibration:end -->"
PINNED_SUMO = "1.28.0"
"""The package's SUMO: results under another (an older eclipse-sumo in its own venv, with
this clone on PYTHONPATH) are stored under the candidate's name plus that version."""
THROUGHPUT_POINTS, TRAVEL_SHARE = 3.0, 0.25
"""The issue's bar: within 3 points of throughput and 25 % of mean travel time."""


@dataclasses.dataclass(frozen=True)
class Change:
    """One candidate cause, as what it changes in t3-v0; ``+`` combines them."""

    what: str
    pockets: tuple[str, ...] = ()
    """approach edges that get a second lane for their last 60 m"""
    netconvert: tuple[str, ...] = ()
    sumo: tuple[str, ...] = ()
    vehicles: tuple[tuple[str, str], ...] = ()
    arrivals: str = ""
    depart_speed: str = ""
    approach: float = 0.0
    """approach length (m) instead of t3's 250 (the outer nodes moved out)"""
    rebuild: bool = False
    """rebuild the net from its plain sources even with nothing else changed there"""

    def __add__(self, other: Change) -> Change:
        return Change(
            f"{self.what}; {other.what}", self.pockets + other.pockets,
            self.netconvert + other.netconvert, self.sumo + other.sumo,
            self.vehicles + other.vehicles, other.arrivals or self.arrivals,
            other.depart_speed or self.depart_speed, other.approach or self.approach,
            self.rebuild or other.rebuild,
        )  # fmt: skip

    def scenario(self, base: Scenario, folder: Path) -> Scenario:
        out = dataclasses.replace(
            base, sumo_options=(*base.sumo_options, *self.sumo),
            vehicle_attributes=self.vehicles, arrivals=self.arrivals or base.arrivals,
            depart_speed=self.depart_speed or base.depart_speed,
        )  # fmt: skip
        if self.pockets or self.netconvert or self.approach or self.rebuild:
            out = dataclasses.replace(out, net_file=self._build(base, folder))
        return out

    def _build(self, base: Scenario, folder: Path) -> Path:
        """t3 rebuilt by netconvert from its plain sources, with the pockets and options."""
        assert base.build is not None and base.directory is not None
        out = Path(tempfile.mkdtemp(dir=folder))
        edges = (base.directory / base.build.edges).read_text()
        for edge in self.pockets:
            start = edges.index(f'<edge id="{edge}"')
            end = edges.index("/>", start)
            edges = f'{edges[:end]}><split pos="-60" lanes="0 1"/></edge>{edges[end + 2 :]}'
        (out / "t3.edg.xml").write_text(edges)
        nodes = (base.directory / base.build.nodes).read_text()
        if self.approach:
            scale = self.approach / 250.0
            nodes = re.sub(r'"(-?250\.0)"', lambda m: f'"{float(m.group(1)) * scale:.1f}"', nodes)
        (out / "t3.nod.xml").write_text(nodes)
        cmd = [sumo_binary("netconvert"), "--node-files", "t3.nod.xml", "--edge-files",
               "t3.edg.xml", *base.build.options, *self.netconvert, "-o", "t3.net.xml"]  # fmt: skip
        subprocess.run(cmd, cwd=out, check=True, capture_output=True)
        return out / "t3.net.xml"


CHANGES = {
    "v0": Change("t3-v0 as shipped"),
    "rebuilt": Change("t3 rebuilt from its plain sources by the running SUMO's netconvert (the "
                      "same net under the pinned SUMO; an older SUMO's own geometry otherwise)",
                      rebuild=True),
    "even-arrivals": Change("each route's vehicles evenly spaced under its flow (as SUMO's "
                            "`<flow vehsPerHour>`), not a Poisson process", arrivals="even"),
    "no-impatience": Change("--time-to-impatience 0: waiting drivers never grow impatient "
                            "(SUMO's default: impatience 0 -> 1 over 300 s of waiting)",
                            sumo=("--time-to-impatience", "0")),
    "impatience-1": Change("vType impatience 1: minor-road drivers impede priority traffic "
                           "from the start", vehicles=(("impatience", "1"),)),
    "timegap-0.5": Change("vType jmTimegapMinor 0.5 s (default 1 s): shorter accepted gaps",
                          vehicles=(("jmTimegapMinor", "0.5"),)),
    "sigma-0": Change("vType sigma 0 (shipped 0.5): no dawdling", vehicles=(("sigma", "0"),)),
    "minor-sigma-0": Change("vType jmSigmaMinor 0: no dawdling while passing a minor link",
                            vehicles=(("jmSigmaMinor", "0"),)),
    "speeddev-0": Change("--default.speeddev 0: every driver wants the speed limit exactly",
                         sumo=("--default.speeddev", "0")),
    "no-internal-links": Change("netconvert --no-internal-links: vehicles jump the junction "
                                "(no waiting inside it)",
                                netconvert=("--no-internal-links", "true")),
    "depart-speed-0": Change("vehicles inserted standing (departSpeed 0) instead of at the "
                             "fastest safe speed", depart_speed="0"),
    "approach-500": Change("500 m approaches instead of 250 (longer queues fit before the "
                           "zone's end; insertion backs up later)", approach=500.0),
    "ignore-foe": Change("vType jmIgnoreFoeProb 0.1 with jmIgnoreFoeSpeed 5 m/s: now and "
                         "then a driver ignores a slow foe",
                         vehicles=(("jmIgnoreFoeProb", "0.1"), ("jmIgnoreFoeSpeed", "5"))),
    "pocket-E": Change("a 60 m left-turn pocket on the east approach (E-S turners wait beside "
                       "E-W traffic)", pockets=("E2C",)),
    "pocket-S": Change("a second side-road lane for 60 m (S-E right turners pass S-W left "
                       "turners)", pockets=("S2C",)),
}  # fmt: skip
COMBINATIONS = (
    "pocket-E+pocket-S", "no-internal-links+pocket-E", "no-internal-links+sigma-0",
    "no-internal-links+timegap-0.5", "no-internal-links+no-impatience",
)  # fmt: skip


def change(name: str) -> Change:
    """A candidate by name; ``A+B`` combines two (or more)."""
    parts = [CHANGES[part] for part in name.split("+")]
    total = parts[0]
    for part in parts[1:]:
        total = total + part
    return total


def _fits(paper: tuple[float, float], ours: tuple[float, float]) -> bool:
    (p_tp, p_tt), (o_tp, o_tt) = paper, ours
    return abs(o_tp - p_tp) <= THROUGHPUT_POINTS and abs(o_tt - p_tt) <= TRAVEL_SHARE * p_tt


def measure(scenario: Scenario, episodes: int, workers: int) -> dict[str, dict[str, float]]:
    out = {}
    for k, level in enumerate(LEVELS):
        config = RunConfig(scenario, "rs", cav_rate=0.5, demand=level, episodes=episodes,
                           duration=3600.0, seed=SEED + 1000 * k, workers=workers)  # fmt: skip
        s = run(config, progress=False).summary
        out[level] = {
            "throughput": 100.0 * s["throughput"], "travel_time_mean": s["travel_time_mean"],
            "collisions": s["collisions"], "vehicles": s["vehicles"],
        }  # fmt: skip
    return out


def table(results: dict) -> str:
    paper_tp, (paper_tt, _) = PAPER_THROUGHPUT["RS"], PAPER_TRAVEL["RS"]
    head = ("| candidate (episodes per level) | " + " | ".join(LEVELS)
            + " | collisions | meets the bar |")  # fmt: skip
    lines = [head, "|---" * (len(LEVELS) + 3) + "|"]
    lines.append(
        "| paper, Table II / Fig. 4 | "
        + " | ".join(f"{tp:.1f} % / {tt:.0f} s" for tp, tt in zip(paper_tp, paper_tt, strict=True))
        + " | | |"
    )
    known = [*CHANGES, *COMBINATIONS]
    ordered = sorted(
        results["candidates"].items(),
        key=lambda kv: (known.index(kv[0]) if kv[0] in known else len(known), kv[0]),
    )
    for name, entry in ordered:
        cells, fits = [], True
        for k, level in enumerate(LEVELS):
            got = entry["levels"][level]
            cells.append(f"{got['throughput']:.1f} % / {got['travel_time_mean']:.0f} s")
            fits &= _fits((paper_tp[k], paper_tt[k]), (got["throughput"], got["travel_time_mean"]))
        label = f"{name} ({entry['episodes']})"
        crashes = sum(level["collisions"] for level in entry["levels"].values())
        lines.append(f"| {label} | " + " | ".join(cells)
                     + f" | {crashes} | {'yes' if fits else 'no'} |")  # fmt: skip
    lines.append("")
    lines += [f"- `{name}`: {entry['what']}" for name, entry in ordered]
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", help="comma-separated candidates (default: all)")
    parser.add_argument("--episodes", type=int, default=4, help="episodes per level")
    parser.add_argument("--workers", type=int, default=1)
    parser.add_argument("--out", type=Path, default=HERE / "calibrate-t3.json")
    parser.add_argument("--table", action="store_true", help="print the stored table only")
    parser.add_argument("--readme", action="store_true",
                        help="write the table into docs/calibration.md")  # fmt: skip
    parser.add_argument("--check", action="store_true", help="exit 1 if that table is stale")
    args = parser.parse_args()
    results = json.loads(args.out.read_text()) if args.out.is_file() else {"candidates": {}}
    if args.readme or args.check:
        content = f"{BEGIN}\n\n{table(results)}\n\n{END}"
        raise SystemExit(
            update_block(
                BEGIN,
                END,
                content,
                args.check,
                "calibrate_t3",
                "python experiments/calibrate_t3.py --readme",
                CALIBRATION_PAGE,
            )
        )
    if not args.table:
        with tempfile.TemporaryDirectory(prefix="cvtsc-calibrate-") as tmp:
            names = args.only.split(",") if args.only else [*CHANGES, *COMBINATIONS]
            unknown = [p for n in names for p in n.split("+") if p not in CHANGES]
            if unknown:
                parser.error(f"unknown candidate(s) {', '.join(unknown)}; "
                             f"known: {', '.join(CHANGES)} (A+B combines)")  # fmt: skip
            version, base = sumo_version(), get_scenario("t3-v0")
            for name in names:
                what = change(name).what
                levels = measure(change(name).scenario(base, Path(tmp)), args.episodes,
                                 args.workers)  # fmt: skip
                key = name if version == PINNED_SUMO else f"{name} (SUMO {version})"
                results["candidates"][key] = {"what": what, "levels": levels,
                                              "episodes": args.episodes,
                                              "sumo_version": version}  # fmt: skip
                results.update(seed=SEED, duration=3600.0)
                args.out.write_text(json.dumps(results, indent=1, sort_keys=True) + "\n")
                print(name, {lv: (round(v["throughput"], 1), round(v["travel_time_mean"], 1))
                             for lv, v in levels.items()}, flush=True)  # fmt: skip
    print(table(results))


if __name__ == "__main__":
    main()
