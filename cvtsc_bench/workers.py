"""Worker processes: one SUMO each (libsumo is one simulation per process).

Each worker runs single-threaded maths: with several workers on a few cores, BLAS and OpenMP
threads inside each would only compete for the cores the other workers use.
"""

from __future__ import annotations

import multiprocessing
import os
from concurrent.futures import ProcessPoolExecutor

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
