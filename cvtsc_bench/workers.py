"""Worker processes: one SUMO each (libsumo is one simulation per process); or Ray tasks.

Each worker runs single-threaded maths: with several workers on a few cores, BLAS and OpenMP
threads inside each would only compete for the cores the other workers use.
"""

from __future__ import annotations

import multiprocessing
import os
from concurrent.futures import Executor, Future, ProcessPoolExecutor
from typing import Any

from cvtsc_bench.errors import CvtscError

THREAD_VARIABLES = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")
"""Read by numpy's and torch's thread pools when a process starts."""


def _ready() -> None:
    """A task that does nothing: submitting one per worker starts them all."""


def process_pool(workers: int) -> ProcessPoolExecutor:
    """A pool of ``workers`` spawned processes, started now, each with one maths thread."""
    pool = ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"))
    saved = {name: os.environ.get(name) for name in THREAD_VARIABLES}
    os.environ.update(dict.fromkeys(THREAD_VARIABLES, "1"))
    try:  # processes start on demand: make them start while the variables are set
        for started in [pool.submit(_ready) for _ in range(workers)]:
            started.result()
    finally:
        for name, value in saved.items():
            if value is None:
                os.environ.pop(name, None)
            else:
                os.environ[name] = value
    return pool


def connect_ray(address: str, workers: int) -> bool:
    """Join the Ray cluster at ``address`` (``"local"``: start one with ``workers`` CPUs) unless
    this process already is in one; True when this call started the connection."""
    try:
        import ray
    except ImportError:
        raise CvtscError("--ray needs Ray: pip install 'cvtsc-bench[ray]'") from None
    if ray.is_initialized():
        return False
    try:
        if address == "local":
            ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False)
        else:
            ray.init(address=address, log_to_driver=False)
    except Exception as exc:
        raise CvtscError(f"cannot reach the Ray cluster at {address}: {exc}") from None
    return True


class _RayFuture(Future):
    """A Ray task's result, fetched when asked for."""

    def __init__(self, ref: Any) -> None:
        super().__init__()
        self._ref = ref

    def result(self, timeout: float | None = None) -> Any:
        import ray

        try:
            return ray.get(self._ref, timeout=timeout)
        except Exception as exc:  # a worker died, or the cluster lost it
            raise CvtscError(f"a Ray task failed: {type(exc).__name__}: {exc}") from None


class RayExecutor(Executor):
    """Tasks on a Ray cluster (``address``, or ``"local"``: start one with ``workers`` CPUs),
    one CPU each. Large arguments (a policy) go to the object store once per object."""

    def __init__(self, address: str, workers: int) -> None:
        self.started_here = connect_ray(address, workers)
        import ray

        self._ray = ray
        self._stored: dict[int, tuple[Any, Any]] = {}
        self._remote: dict[Any, Any] = {}

    def submit(self, fn, /, *args, **kwargs):  # type: ignore[no-untyped-def, override]
        remote = self._remote.get(fn)
        if remote is None:
            remote = self._remote[fn] = self._ray.remote(num_cpus=1)(fn)
        return _RayFuture(remote.remote(*(self._store(a) for a in args), **kwargs))

    def _store(self, arg: Any) -> Any:
        if not isinstance(arg, dict):
            return arg
        key = id(arg)
        if key not in self._stored or self._stored[key][0] is not arg:
            if len(self._stored) > 8:
                self._stored.clear()
            self._stored[key] = (arg, self._ray.put(arg))
        return self._stored[key][1]

    def shutdown(self, wait: bool = True, *, cancel_futures: bool = False) -> None:
        self._stored.clear()
        if self.started_here and self._ray.is_initialized():
            self._ray.shutdown()
