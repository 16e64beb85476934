"""cvtsc-bench: courteous virtual traffic signals for CAVs at unsignalized intersections.

Each controllable intersection of a SUMO net is an agent of a PettingZoo ``ParallelEnv``::

    import cvtsc_bench
    env = cvtsc_bench.parallel_env("t3", cav_rate=0.5, demand="1000-2000", seed=0)
"""

from pathlib import Path as _Path


def _map_source_data_packages() -> None:
    """In a clone, let ``cvtsc_bench.scenarios`` and ``cvtsc_bench.baselines`` resolve.

    The wheel installs ``scenarios/`` and ``baselines/`` inside this package; in a source
    checkout they sit beside this folder. Python started in the clone's root (``python``,
    spawned and Ray workers) imports this folder, not the installed package, so the clone's
    root joins the package's search path. Only then: an installed package has them inside.
    """
    here = _Path(__file__).resolve().parent
    root = here.parent
    if not (here / "scenarios").is_dir() and (root / "scenarios" / "__init__.py").is_file():
        __path__.append(str(root))


_map_source_data_packages()

from cvtsc_bench.sumo_home import ensure_sumo_home  # noqa: E402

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
