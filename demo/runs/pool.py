"""Worker processes for the cases, and a clean stop.

Fresh interpreters ("spawn": PyBullet and its renderers do not like being forked). On Ctrl-C or
SIGTERM the parent stops its workers at once (they ignore SIGINT themselves, so a terminal's
Ctrl-C does not print a traceback from each), keeps what finished and raises
:class:`Interrupted`; a worker whose parent died (SIGKILL) ends itself within a second, and so
does a dataset's or a sweep's joblib worker (:func:`watch_parent`).
"""
from __future__ import annotations

import multiprocessing
import os
import signal
import sys
import threading
import time
from concurrent.futures import ProcessPoolExecutor
from contextlib import contextmanager


class Interrupted(BaseException):
    """The run was stopped by a signal; ``exit_code`` is 130 (SIGINT) or 143 (SIGTERM). A
    BaseException, as KeyboardInterrupt is: the per-frame fail-safe's ``except Exception`` took a
    Ctrl-C that landed in a frame for that frame's error, and the run went on to its end."""

    def __init__(self, signal_name: str, exit_code: int):
        super().__init__(signal_name)
        self.signal_name, self.exit_code = signal_name, exit_code


def plain_warnings():
    """Show warnings (a reach that falls short, a scenario's metrics that failed) as one line,
    ``warning: ...``, above any progress bar: Python's own format adds the file, the line number
    and the line of source that raised it, which a student takes for a traceback, and glues
    them onto the bar. For the command line (``phri-demo``) and the worker processes of a pool
    (whose warnings no caller's ``catch_warnings`` sees anyway); ``demo.cli.main`` called from
    Python keeps Python's."""
    import warnings

    def show(message, category, filename, lineno, file=None, line=None):
        from tqdm import tqdm

        tqdm.write(f"warning: {message}", file=file or sys.stderr)

    previous, warnings.showwarning = warnings.showwarning, show
    return previous  # to put back (the command line does, when it returns)


def _worker_start(parent_pid: int) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    plain_warnings()
    _watch(parent_pid)


def _watch(parent_pid: int) -> None:
    """End this process once it is reparented: its parent is gone, and nobody will read what it makes."""
    def watch() -> None:
        while os.getppid() == parent_pid:
            time.sleep(0.5)
        os._exit(1)

    threading.Thread(target=watch, daemon=True, name="watch-parent").start()


_watching_parent = False


def watch_parent(main_pid: int) -> None:
    """In a worker process of another pool (joblib's loky, for datasets and sweeps): end this
    process when its parent is gone, as :func:`worker_pool`'s workers do. Call it at the start of
    each task with the pid of the process that made the pool; the first call starts the watch.
    Nothing in that process itself (joblib may run the tasks there): a shell that closes would
    end the run."""
    global _watching_parent
    if _watching_parent or os.getpid() == main_pid:
        return
    _watching_parent = True
    _watch(os.getppid())


def call_watched(main_pid: int, fn, *args):
    """``fn(*args)`` in a joblib worker that ends itself if the process ``main_pid`` (which made
    the pool) is killed: a dataset or a sweep leaves no worker behind."""
    watch_parent(main_pid)
    return fn(*args)


def worker_pool(n: int) -> ProcessPoolExecutor:
    return ProcessPoolExecutor(n, mp_context=multiprocessing.get_context("spawn"),
                               initializer=_worker_start, initargs=(os.getpid(),))


def stop_now(pool: ProcessPoolExecutor) -> None:
    """End the pool's workers without waiting for their tasks."""
    processes = list(getattr(pool, "_processes", {}).values())  # no public handle on them
    pool.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        process.terminate()
    deadline = time.monotonic() + 1.5
    for process in processes:
        process.join(max(0.0, deadline - time.monotonic()))
        if process.is_alive():
            process.kill()


@contextmanager
def interruptible():
    """SIGINT and SIGTERM raise :class:`Interrupted` in the main thread while inside."""
    def handler(signum, frame):
        name = signal.Signals(signum).name
        raise Interrupted(name, 128 + signum)

    previous = {s: signal.signal(s, handler) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for s, h in previous.items():
            signal.signal(s, h)
