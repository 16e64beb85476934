"""Where the minimal reproduction of the impatience collision starts from.

Road signs on corridor-v0 (50 % CAVs, 1500-2500 v/h, seed 302007) collide at J3 at t = 1350.
This prints, at t = 1340, the four vehicles near J3 that the reproduction in
``tests/test_safety.py`` (``test_minimal_reproduction_...``) places on t3's one junction:
lane, position, speed, SUMO's impatience and the rest of the route. The rest of J3's
vehicles were dropped one by one while the collision stayed (t3's C has J3's layout).

    python experiments/impatience_state.py
"""

from __future__ import annotations

from cvtsc_bench.env import CvtscParallelEnv

SEED, AT = 302007, 1340.0
VEHICLES = {
    "v00386": "side (waiting at the line on S3)",
    "v00801": "ahead1 (inside J3, to J2)",
    "v00802": "ahead2 (inside J3, to J2)",
    "v00817": "turner (main-road left turn E -> S3)",
}


def main() -> None:
    env = CvtscParallelEnv("corridor-v0", cav_rate=0.5, demand="1500-2500", seed=SEED)
    try:
        env.reset(seed=SEED)
        while env.time < AT:
            env.step(dict.fromkeys(env.agents, 0))
        api = env.sumo
        print(f"corridor-v0, road signs, seed {SEED}, t = {env.time:g} s")
        print("| vehicle | role | lane | position m | speed m/s | impatience | route on |")
        print("|---|---|---|---|---|---|---|")
        for vid, role in VEHICLES.items():
            route = api.vehicle.getRoute(vid)[api.vehicle.getRouteIndex(vid) :]
            print(f"| {vid} | {role} | {api.vehicle.getLaneID(vid)} "
                  f"| {api.vehicle.getLanePosition(vid):.2f} | {api.vehicle.getSpeed(vid):.2f} "
                  f"| {api.vehicle.getImpatience(vid):.2f} | {' '.join(route)} |")  # fmt: skip
    finally:
        env.close()


if __name__ == "__main__":
    main()
