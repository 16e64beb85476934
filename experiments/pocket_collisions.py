"""SUMO's own collisions on generated nets under road signs: random-junction-v1's nets
(netconvert's default lane spread, ``right``) against v2's (``roadCenter``), and v2's
without driver impatience, on the same route files.

For each seed, ``cvtsc-bench run --controller rs`` writes one one-hour episode's route file
on v1 (50 % CAVs, 1000-2000 v/h, seed 760000 + the net's, as ``survey_training_nets.py``);
the plain ``sumo`` binary then replays it on each version's net, with that scenario's SUMO
options (the env's). A turn pocket widens the approach outwards under ``right``, so the
main straight's path inside the junction moves a lane sideways into the opposite left
turner's waiting place.

    python experiments/pocket_collisions.py 57 69 85 133 160 3 5
"""

from __future__ import annotations

import argparse
import subprocess
import tempfile
from pathlib import Path

from cvtsc_bench.generator import draw_layout
from cvtsc_bench.scenario import get_scenario
from cvtsc_bench.sumo_home import sumo_binary

FAMILY = "random-junction-v1"
"""The version whose episode writes the route file."""
VARIANTS = {
    "right": ("random-junction-v1", ()),
    "roadCenter": ("random-junction-v2", ()),
    "roadCenter, no impatience": ("random-junction-v2", ("--time-to-impatience", "0")),
}
"""Each replay's version (its net and SUMO options) and the options it adds: the last also
keeps waiting drivers from growing impatient, as corridor-v1 does."""
REPLAY_OPTIONS = ("--seed", "0", "--end", "3600", "--no-step-log", "true", "--no-warnings", "true")
"""Beside the scenario's own options: episode 0's SUMO seed, the hour, a quiet run."""


def route_file(seed: int, folder: Path) -> Path:
    """The env's route file of the net's survey episode."""
    subprocess.run(["cvtsc-bench", "run", "--scenario", f"{FAMILY}:{seed}", "--controller",
                    "rs", "--cav-rate", "0.5", "--demand", "1000-2000", "--duration", "3600",
                    "--seed", str(760_000 + seed), "--episodes", "1", "--out", str(folder),
                    "--no-progress"], check=True, capture_output=True)  # fmt: skip
    return next((folder / "routes").glob("*.rou.xml"))


def collisions(net: Path, routes: Path, options: tuple[str, ...], out: Path) -> int:
    """Collisions of the plain ``sumo`` binary replaying ``routes`` on ``net``."""
    subprocess.run([sumo_binary("sumo"), "-n", str(net), "-r", str(routes), *options,
                    *REPLAY_OPTIONS, "--collision-output", str(out)],
                   check=True, capture_output=True)  # fmt: skip
    return out.read_text().count("<collision ")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("seeds", nargs="+", type=int, help="random-junction training seeds")
    args = parser.parse_args()
    print(f"| net | turn pockets | {' | '.join(VARIANTS)} |\n|---|---|{'---|' * len(VARIANTS)}")
    totals = dict.fromkeys(VARIANTS, 0)
    for seed in args.seeds:
        layout = draw_layout(seed)
        with tempfile.TemporaryDirectory(prefix="cvtsc-pockets-") as tmp:
            folder = Path(tmp)
            routes = route_file(seed, folder / "run")
            counts = []
            for k, (name, (family, extra)) in enumerate(VARIANTS.items()):
                scenario = get_scenario(f"{family}:{seed}")  # its cached net, the env's options
                found = collisions(scenario.net_file, routes, (*scenario.sumo_options, *extra),
                                   folder / f"{k}-collisions.xml")  # fmt: skip
                counts.append(found)
                totals[name] += found
        pockets = f"{layout.turn_pockets:.0f} m" if layout.turn_pockets else "none"
        print(f"| {seed} | {pockets} | {' | '.join(map(str, counts))} |", flush=True)
    print(f"| all | | {' | '.join(map(str, totals.values()))} |")


if __name__ == "__main__":
    main()
