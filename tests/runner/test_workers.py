"""Local workers live across jobs: a worker whose memory grows (the built NLPs it keeps) is not
restarted, so what it built stays built for the later jobs."""

import os
import time

import numpy as np

from gaitstudy.runner.backends import LocalBackend

_KEPT = []


def grow_and_report(megabytes: int) -> int:
    """Keep ``megabytes`` of touched memory in this process, wait past loky's memory-check interval
    (1 s), and return the process id."""
    _KEPT.append(np.ones(megabytes * 2**20 // 8))
    time.sleep(1.5)
    return os.getpid()


def test_a_worker_that_keeps_400_mb_is_not_restarted():
    backend = LocalBackend(1)
    try:
        first = backend.submit(os.getpid).result()
        grown = backend.submit(grow_and_report, 400).result()
        time.sleep(0.5)
        after = backend.submit(os.getpid).result()
        assert first == grown == after
    finally:
        backend.close(cancel=True)


def test_a_signal_while_the_local_backend_starts_is_raised_after_it(monkeypatch):
    """The executor's creation (joblib's first import) finishes; the signal is raised at its end."""
    import signal

    from gaitstudy import interrupt

    made = []

    def executor(self):
        os.kill(os.getpid(), signal.SIGTERM)
        made.append(self.workers)
        return "executor"

    monkeypatch.setattr(LocalBackend, "_executor", executor)
    with interrupt.handling():
        try:
            LocalBackend(2)
        except interrupt.Interrupted as exc:
            assert exc.signum == signal.SIGTERM
        else:
            raise AssertionError("the signal was not raised")
    assert made == [2]


def test_only_the_manager_threads_key_error_is_quiet_while_the_pool_is_killed():
    """loky's manager thread may die with a KeyError in shutdown(kill_workers=True) (a race in loky);
    that one is not shown, every other thread exception still is."""
    import threading

    from gaitstudy.runner.backends import _quiet_manager_key_error

    shown = []
    hook = _quiet_manager_key_error(lambda args: shown.append((args.thread.name, args.exc_type)))

    def fail(exc):
        raise exc

    previous = threading.excepthook
    threading.excepthook = hook
    try:
        for name, exc in [("ExecutorManagerThread", KeyError(3)), ("ExecutorManagerThread", ValueError()),
                          ("QueueFeederThread", KeyError(1))]:
            thread = threading.Thread(target=fail, args=(exc,), name=name)
            thread.start()
            thread.join()
    finally:
        threading.excepthook = previous
    assert shown == [("ExecutorManagerThread", ValueError), ("QueueFeederThread", KeyError)]
