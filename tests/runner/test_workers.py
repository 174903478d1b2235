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
