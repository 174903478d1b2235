"""Built NLPs kept in this process, by structure digest, so each structure is built once per worker.

A built NLP holds its compiled expression graphs and IPOPT instance: 0.1-0.3 GB for a gait structure,
several GB for a long noisy multi-cycle series.  A process keeps at most ``limit()`` of them; the least
recently used one is dropped before a new one is built.  ``GAITSTUDY_BUILT_LIMIT`` (a positive
integer, default 8) sets the limit.
"""

from __future__ import annotations

import os
from collections import OrderedDict
from typing import Callable, Generic, TypeVar

LIMIT_VARIABLE = "GAITSTUDY_BUILT_LIMIT"
DEFAULT_LIMIT = 8

T = TypeVar("T")


def limit() -> int:
    """How many built NLPs a process keeps (module docstring)."""
    text = os.environ.get(LIMIT_VARIABLE, "").strip()
    if not text:
        return DEFAULT_LIMIT
    if not text.isdigit() or int(text) < 1:
        raise ValueError(f"{LIMIT_VARIABLE}={text!r}: expected a positive integer")
    return int(text)


class BuiltCache(Generic[T]):
    """At most ``limit()`` values by key, least recently used dropped first."""

    def __init__(self) -> None:
        self._values: OrderedDict[str, T] = OrderedDict()

    def get(self, key: str, make: Callable[[], T]) -> T:
        """The value kept under ``key``, or ``make()`` kept under it (after dropping the least
        recently used values so that at most ``limit()`` are kept with it)."""
        if key in self._values:
            self._values.move_to_end(key)
            return self._values[key]
        while len(self._values) >= limit():
            self._values.popitem(last=False)
        value = make()
        self._values[key] = value
        return value

    def keys(self) -> list[str]:
        """Keys kept, least recently used first."""
        return list(self._values)
