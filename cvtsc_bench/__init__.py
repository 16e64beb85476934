"""cvtsc-bench: courteous virtual traffic signals for CAVs at unsignalized intersections.

Each controllable intersection of a SUMO net is an agent of a PettingZoo ``ParallelEnv``::

    import cvtsc_bench
    env = cvtsc_bench.parallel_env("t3", cav_rate=0.5, demand="1000-2000", seed=0)
"""

from cvtsc_bench.sumo_home import ensure_sumo_home

ensure_sumo_home()

from cvtsc_bench.env import CvtscParallelEnv, RewardConfig, parallel_env  # noqa: E402
from cvtsc_bench.errors import CvtscError  # noqa: E402
from cvtsc_bench.registry import make, register, registered_ids  # noqa: E402
from cvtsc_bench.scenario import custom_scenario, get_scenario  # noqa: E402

__version__ = "0.1.0"


def gym_env(scenario, **kwargs):  # type: ignore[no-untyped-def]
    """A Gymnasium single-agent view of a one-intersection scenario (see cvtsc_bench.gym_view)."""
    from cvtsc_bench.gym_view import CvtscGymEnv

    return CvtscGymEnv(scenario, **kwargs)


__all__ = [
    "CvtscError",
    "CvtscParallelEnv",
    "RewardConfig",
    "__version__",
    "custom_scenario",
    "get_scenario",
    "gym_env",
    "make",
    "parallel_env",
    "register",
    "registered_ids",
]
