"""Where the pairs run: this process, local worker processes (joblib/loky) or Ray tasks.

Every backend yields each task's :class:`~demo.sweep.worker.PairResult` (or
:class:`~demo.sweep.worker.PairFailure`) as soon as it is done, in whatever order they finish;
the rows do not depend on the backend, since each pair carries its own seeds.

- ``loky`` with ``jobs == 1``: in this process, one pair after the other;
- ``loky`` with ``jobs > 1``: ``jobs`` joblib worker processes;
- ``ray``: one Ray task per pair (1 CPU each). ``address`` None starts a local Ray with ``jobs``
  CPUs for the run and stops it after; ``"auto"`` or ``"HOST:PORT"`` joins a running cluster,
  whose nodes must have this project installed (``pip install -e '.[cluster]'``).
"""
from __future__ import annotations

import os
from typing import Iterable, Iterator

from demo.sweep.worker import PairTask, run_pair_safe


def run_local(tasks: list[PairTask], jobs: int) -> Iterator:
    if jobs == 1 or len(tasks) <= 1:
        for task in tasks:
            yield run_pair_safe(task)
        return
    from joblib import Parallel, delayed

    parallel = Parallel(n_jobs=min(jobs, len(tasks)), backend="loky", return_as="generator_unordered")
    from demo.runs.pool import call_watched

    main = os.getpid()
    yield from parallel(delayed(call_watched)(main, run_pair_safe, task) for task in tasks)


def run_ray(tasks: list[PairTask], jobs: int, address: str | None = None) -> Iterator:
    import ray

    started = False
    if not ray.is_initialized():
        if address is None:
            ray.init(num_cpus=jobs, include_dashboard=False, log_to_driver=False, configure_logging=False)
        else:
            ray.init(address=address, log_to_driver=False, configure_logging=False)
        started = True
    remote = ray.remote(num_cpus=1, max_retries=0)(run_pair_safe)
    pending = {}
    try:
        pending = {remote.remote(task): task for task in tasks}
        while pending:
            done, _ = ray.wait(list(pending), num_returns=1)
            for ref in done:
                pending.pop(ref)
                yield ray.get(ref)
    finally:
        for ref in pending:
            ray.cancel(ref, force=True)
        if started:
            ray.shutdown()


def run_tasks(tasks: Iterable[PairTask], backend: str, jobs: int, address: str | None = None) -> Iterator:
    tasks = list(tasks)
    if not tasks:
        return iter(())
    if backend == "ray":
        return run_ray(tasks, jobs, address)
    return run_local(tasks, jobs)
