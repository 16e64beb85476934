"""Copy a finished training run into ``baselines/agents/SCENARIO/`` as a shipped agent.

    python -m cvtsc_bench.learn.ship RUN_DIR NAME [--which best|final] [--no-nearest]

Writes NAME.pt (policy weights, float16), NAME.json (config, seed, steps, wall time, SUMO
version, evaluations), NAME.toml (the config that reproduces it; a layout-free agent's recipe,
which ``train --controller NAME`` reads, stays, and the run's config goes to NAME.run.toml),
NAME.png (training curves), NAME.progress.csv (the run's log, one row per iteration) and
registers it in index.toml (layout-free agents are found by name instead).
"""

from __future__ import annotations

import argparse
import json
import shutil
from pathlib import Path

from cvtsc_bench import shipped
from cvtsc_bench.controllers import load_controller
from cvtsc_bench.learn.curves import plot_curves
from cvtsc_bench.learn.policy import AgentFile

AGENTS = shipped.agents_folder()


def ship(run: Path, name: str, which: str = "best", nearest: bool = True) -> Path:
    agent = AgentFile.load(run / f"{which}.pt")
    config = agent.meta["config"]
    layout_free = config.get("observation") == "tokens"
    folder = AGENTS / ("universal" if layout_free else config["scenario"])
    folder.mkdir(parents=True, exist_ok=True)
    shutil.copy(run / f"{which}.pt", folder / f"{name}.pt")
    meta = {"name": name, "selected": which, **agent.meta}
    (folder / f"{name}.json").write_text(json.dumps(meta, indent=2, sort_keys=True) + "\n")
    recipe = folder / f"{name}.toml"
    if layout_free and recipe.exists():  # its recipe, which `train --controller NAME` reads,
        shutil.copy(run / "config.toml", folder / f"{name}.run.toml")  # stays as it is
    else:
        shutil.copy(run / "config.toml", recipe)
    plot_curves(run, folder / f"{name}.png", f"{config['scenario']} {name}")
    shutil.copy(run / "progress.csv", folder / f"{name}.progress.csv")
    if layout_free:  # cvtsc-universal finds its file by name; no per-scenario index
        return folder / f"{name}.pt"
    index_path = folder / "index.toml"
    entries = {}
    if index_path.exists():
        import tomllib

        entries = tomllib.loads(index_path.read_text())
    entries[name] = {
        "file": f"{name}.pt",
        "cav_rate": float(config["cav_rate"]),
        "controls": str(load_controller(config["controller"]).controls),
        "nearest": bool(nearest and config["controller"] == "cvtsc"),
    }
    lines = ["# Shipped agents of this scenario (written by cvtsc_bench.learn.ship)"]
    for key in sorted(entries):
        e = entries[key]
        lines += [
            "",
            f"[{key}]",
            f'file = "{e["file"]}"',
            f"cav_rate = {float(e['cav_rate'])}",
            f'controls = "{e["controls"]}"',
            f"nearest = {'true' if e['nearest'] else 'false'}",
        ]
    index_path.write_text("\n".join(lines) + "\n")
    return folder / f"{name}.pt"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run", type=Path)
    parser.add_argument("name")
    parser.add_argument("--which", choices=["best", "final"], default="best")
    parser.add_argument("--no-nearest", action="store_true", help="never picked by `cvtsc`")
    args = parser.parse_args()
    print(ship(args.run, args.name, args.which, nearest=not args.no_nearest))


if __name__ == "__main__":
    main()
