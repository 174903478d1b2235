"""Where jobs run: in this process, in N local worker processes (joblib's loky), or on a dask cluster.

All three offer ``submit(fn, *args) -> future``, ``wait_one(futures) -> a finished future`` and
``close(cancel)``; futures have ``result()``.  Local workers are reused across jobs, so a worker keeps
its built NLPs (one per problem structure, gaitstudy.ocp.built_cache) for every later job of the same
structure.  loky would restart a worker whose memory grew by 300 MB after its first job, taking the
kept builds for a leak; local workers turn that check off, and the build cache bounds what they keep.

Signals (gaitstudy.interrupt): local workers handle SIGINT and SIGTERM like the main process (a Ctrl-C
reaches the whole process group and aborts their solves); ``close(cancel=True)`` kills them and waits
until they are gone.  A submit is not cut short by a signal: loky may start a worker there, and a
worker whose start-up data was half written dies with a traceback (the signal is raised after it).
Workers (and loky's manager thread, which restarts them) are started with both signals blocked, so a
Ctrl-C during a worker's start-up (its imports, before its handler exists) is held until the worker
handles it, instead of printing a KeyboardInterrupt traceback from the worker (seen in 5 of 12 runs
of ``--jobs 2`` interrupted within 0.6 s of their start); a worker waiting for its next job only
records a signal (raising there printed the same traceback from loky's worker loop) and raises it when
a job starts.
Dask workers solve in threads, which signals cannot reach: cancelling releases the run's futures, and
a solve already running on the cluster finishes there unseen.
"""

from __future__ import annotations

import concurrent.futures as cf
import threading
from typing import Optional

from .. import interrupt


class SerialBackend:
    """Runs each job in this process when it is waited for (deterministic order: first submitted)."""

    workers = 1

    def submit(self, fn, *args):
        future = cf.Future()
        future.call = (fn, args)
        return future

    def wait_one(self, futures):
        future = next(iter(futures))
        fn, args = future.call
        try:
            future.set_result(fn(*args))
        except BaseException as exc:  # surfaced by result(), as a pool would
            future.set_exception(exc)
        return future

    def close(self, cancel: bool = False) -> None:
        return None


def _start_worker() -> None:
    """A local worker's start: handle signals (gaitstudy.interrupt) and keep the worker alive as its
    built NLPs grow (loky's memory check runs only where psutil imports; this turns it off)."""
    from joblib.externals.loky import process_executor

    interrupt.start_worker()
    process_executor._USE_PSUTIL = False


def _in_worker(fn, *args):
    """``fn(*args)`` in a local worker, where signals raise only during a job (interrupt.raising)."""
    with interrupt.raising():
        return fn(*args)


def _starting_workers():
    """interrupt.blocked() for a block that may start loky workers.  Python 3.11's multiprocessing
    resource tracker unblocks both signals once it has started (its ensure_running ends with
    SIG_UNBLOCK rather than restoring the mask), so it is started first, outside the block."""
    from multiprocessing import resource_tracker

    resource_tracker.ensure_running()
    return interrupt.blocked()


class LocalBackend:
    """``workers`` processes from joblib's loky executor (BLAS/OpenMP pinned to one thread each)."""

    def __init__(self, workers: int):
        self.workers = workers
        # Not cut short by a signal either: the first call imports joblib (asyncio, ssl), and a signal
        # raised inside that import surfaced as a TypeError instead of Interrupted (seen with SIGTERM).
        with interrupt.deferred(), _starting_workers():
            self.executor = self._executor()

    def _executor(self):
        """loky's reusable executor; after a worker died it hands out a fresh one."""
        from joblib.externals.loky import get_reusable_executor

        env = {v: "1" for v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")}
        return get_reusable_executor(max_workers=self.workers, timeout=300, env=env,
                                     initializer=_start_worker)

    def submit(self, fn, *args):
        with interrupt.deferred(), _starting_workers():
            self.executor = self._executor()
            return self.executor.submit(_in_worker, fn, *args)

    def wait_one(self, futures):
        done, _ = cf.wait(list(futures), return_when=cf.FIRST_COMPLETED)
        return next(iter(done))

    def close(self, cancel: bool = False) -> None:
        if cancel:
            previous = threading.excepthook
            threading.excepthook = _quiet_manager_key_error(previous)
            try:
                self.executor.shutdown(wait=True, kill_workers=True)
            finally:
                threading.excepthook = previous


def _quiet_manager_key_error(previous):
    """A threading.excepthook for ``shutdown(kill_workers=True)``: loky's manager thread drops every
    pending work item, then may still look one up by an id left in its queue and die with a KeyError
    (seen once in about 30 interrupted --jobs 2 runs of the parallel suite, 'Exception in thread
    ExecutorManagerThread'); the pool is being killed, so that one error is not shown, any other is."""
    def hook(args):
        if not (args.exc_type is KeyError and args.thread is not None
                and args.thread.name == "ExecutorManagerThread"):
            previous(args)
    return hook


class DaskBackend:
    """Jobs on a dask.distributed scheduler at ``address`` (e.g. tcp://host:8786); workers there should
    run one thread each (``dask worker ADDRESS --nthreads 1``) and have gaitstudy installed."""

    def __init__(self, address: str, client=None):
        from distributed import Client

        self.client = client or Client(address)
        self._own_client = client is None
        self.workers = max(1, sum(self.client.nthreads().values()))
        self.submitted: set = set()

    def submit(self, fn, *args):
        future = self.client.submit(fn, *args, pure=False)
        self.submitted.add(future)
        return future

    def wait_one(self, futures):
        from distributed import wait

        done, _ = wait(list(futures), return_when="FIRST_COMPLETED")
        future = next(iter(done))
        self.submitted.discard(future)
        return future

    def close(self, cancel: bool = False) -> None:
        if cancel:
            self.client.cancel(list(self.submitted))
        self.submitted.clear()
        if self._own_client:
            self.client.close()


def backend(jobs: int = 1, scheduler: Optional[str] = None):
    """The backend for ``--jobs`` / ``--scheduler``."""
    if scheduler:
        return DaskBackend(scheduler)
    if jobs > 1:
        return LocalBackend(jobs)
    return SerialBackend()
