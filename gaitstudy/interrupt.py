"""The first SIGINT or SIGTERM stops a run, with nothing half-done stored.

casadi 3.8 calls ``PyErr_CheckSignals`` from IPOPT's intermediate callback, so a Python signal handler
runs within one iteration of a running solve.  An exception raised by the handler aborts the solve,
but casadi swallows it: the solve returns normally with status ``NonIpopt_Exception_Thrown`` (and a
handler that does not raise lets the solve run to its end).  Hence the protocol:

  - the handler records the first signal and raises :class:`Interrupted` (later signals are only
    ignored, so the clean-up after the first one cannot itself be interrupted);
  - code that calls a solver calls :func:`check` before and after it, which raises Interrupted again
    when a signal was recorded, so an aborted solve never becomes a result;
  - inside :func:`deferred` the handler only records; the block's end raises.
"""

from __future__ import annotations

import signal
import threading
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Optional

SIGNALS = (signal.SIGINT, signal.SIGTERM)


class Interrupted(KeyboardInterrupt):
    """A run stopped by signal ``signum``; the process should exit with ``exit_code``."""

    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = signum

    @property
    def exit_code(self) -> int:
        return 128 + self.signum

    def __str__(self) -> str:
        return f"interrupted by {signal.Signals(self.signum).name}"


@dataclass
class _State:
    received: Optional[int] = None  # the first signal of this process (or of this run, in-process)
    deferring: int = 0              # depth of deferred() blocks


_state = _State()


def _handler(signum, frame) -> None:
    if _state.received is not None:
        return
    _state.received = signum
    if not _state.deferring:
        raise Interrupted(signum)


def install() -> None:
    """Handle SIGINT and SIGTERM in this process from now on (worker processes); a signal the process
    was started ignoring (e.g. SIGINT of a shell script's background job) stays ignored."""
    for signum in SIGNALS:
        if signal.getsignal(signum) is not signal.SIG_IGN:
            signal.signal(signum, _handler)


@contextmanager
def blocked():
    """SIGINT and SIGTERM held pending in this thread during the block, which starts processes: a
    process (or thread) started here inherits the mask, so a Ctrl-C to the process group cannot cut
    its start-up short (a Python interpreter's imports), and it calls :func:`unblock` once it handles
    them.  A signal this process received meanwhile is delivered at the block's end."""
    previous = signal.pthread_sigmask(signal.SIG_BLOCK, SIGNALS)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, previous)


def start_worker() -> None:
    """A worker process started within :func:`blocked`: handle SIGINT and SIGTERM (:func:`install`),
    outside :func:`raising` only recording them (a Ctrl-C while the worker waits for a job must not
    raise inside its executor's loop), then unblock them; a signal that arrived during the start is
    recorded, and the next job raises it."""
    install()
    _state.deferring += 1
    signal.pthread_sigmask(signal.SIG_UNBLOCK, SIGNALS)  # runs the handler of a pending signal


@contextmanager
def raising():
    """A worker's job: a signal raises Interrupted at once (aborting a solve), one recorded while the
    worker waited raises at the block's start."""
    saved, _state.deferring = _state.deferring, 0
    try:
        check()
        yield
    finally:
        _state.deferring = saved


@contextmanager
def handling():
    """Handle SIGINT and SIGTERM during the block, then restore the previous handlers and forget the
    signal.  Outside the main thread (where Python cannot handle signals) it does nothing."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {signum: signal.getsignal(signum) for signum in SIGNALS}
    _state.received = None
    install()
    try:
        yield
    finally:
        for signum, handler in previous.items():
            signal.signal(signum, handler)
        _state.received = None


def received() -> Optional[int]:
    """The signal recorded so far, or None."""
    return _state.received


def check() -> None:
    """Raise Interrupted when a signal was recorded."""
    if _state.received is not None:
        raise Interrupted(_state.received)


@contextmanager
def deferred():
    """A block a signal does not cut short (e.g. storing a finished job); it raises at its end."""
    _state.deferring += 1
    try:
        yield
    finally:
        _state.deferring -= 1
    check()
