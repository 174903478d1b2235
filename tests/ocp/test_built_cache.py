"""The per-process cache of built NLPs: least recently used first out, bounded by GAITSTUDY_BUILT_LIMIT."""

import pytest

from gaitstudy.ocp.built_cache import LIMIT_VARIABLE, BuiltCache, limit


def test_a_kept_value_is_returned_without_building(monkeypatch):
    monkeypatch.setenv(LIMIT_VARIABLE, "2")
    cache, built = BuiltCache(), []
    make = lambda key: (lambda: built.append(key) or key.upper())  # noqa: E731
    assert cache.get("a", make("a")) == "A"
    assert cache.get("a", make("a")) == "A"
    assert built == ["a"]


def test_the_least_recently_used_value_leaves_first(monkeypatch):
    monkeypatch.setenv(LIMIT_VARIABLE, "2")
    cache = BuiltCache()
    cache.get("a", lambda: 1)
    cache.get("b", lambda: 2)
    cache.get("a", lambda: 0)  # a used again: b is now the least recent
    cache.get("c", lambda: 3)
    assert cache.keys() == ["a", "c"]
    assert cache.get("b", lambda: 4) == 4  # built again
    assert cache.keys() == ["c", "b"]


def test_the_limit_defaults_to_eight_and_refuses_nonsense(monkeypatch):
    monkeypatch.delenv(LIMIT_VARIABLE, raising=False)
    assert limit() == 8
    cache = BuiltCache()
    for key in "abcdefghij":
        cache.get(key, lambda: key)
    assert cache.keys() == list("cdefghij")
    for text in ("0", "-1", "two", "1.5"):
        monkeypatch.setenv(LIMIT_VARIABLE, text)
        with pytest.raises(ValueError, match=LIMIT_VARIABLE):
            limit()
