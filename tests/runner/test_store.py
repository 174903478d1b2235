"""The result store: a job folder is complete or absent, trusted only when its checksums and spec
match; leftovers of a killed run are removed."""

import pytest

from gaitstudy.checksums import CHECKSUMS, manifest
from gaitstudy.runner.store import PARTIAL_PREFIX, ResultStore, write_atomic

SPEC = {"task": "gait"}
SUMMARY = {"success": True, "status": "y", "iterations": 1, "wall_time_s": 0.1, "objective": 1.0,
           "terms": {}, "weights": {}, "outcomes": {}}


def test_write_job_is_complete_verified_and_replaces(tmp_path):
    store = ResultStore(tmp_path / "s")
    store.write_job("abc", SPEC, {**SUMMARY, "success": False, "status": "x"}, b"first")
    assert store.verify("abc", SPEC)[0]["status"] == "x"
    assert store.trajectory_bytes("abc") == b"first"
    first = store.identity("abc")
    store.write_job("abc", SPEC, SUMMARY, None)
    assert store.verify("abc", SPEC) == (SUMMARY, None) and store.identity("abc") != first
    assert sorted(p.name for p in store.job_dir("abc").iterdir()) == [CHECKSUMS, "spec.json", "summary.json"]
    assert [p.name for p in store.jobs.iterdir()] == ["abc"]
    assert store.verify("other", SPEC) == (None, None)


def test_damaged_folders_are_not_trusted(tmp_path):
    store = ResultStore(tmp_path / "s")
    folder = store.write_job("abc", SPEC, SUMMARY, b"0123456789")
    (folder / "trajectory.npz").write_bytes(b"01234")
    assert store.verify("abc", SPEC) == (None, "trajectory.npz: content differs from its checksum "
                                                "(truncated or modified)")
    (folder / "trajectory.npz").unlink()
    assert store.verify("abc", SPEC)[1] == "trajectory.npz: missing"
    store.write_job("abc", SPEC, SUMMARY, None)
    assert store.verify("abc", {"task": "reaching"}) == (None, "spec.json: does not match the job's spec")
    (folder / "summary.json").write_text("garbage")
    (folder / CHECKSUMS).write_text(manifest({p.name: p.read_bytes() for p in folder.iterdir()
                                              if p.name != CHECKSUMS}))
    assert store.verify("abc", SPEC)[1].startswith("spec.json or summary.json unreadable")
    (folder / CHECKSUMS).unlink()
    assert "checksums.json: missing" in store.verify("abc", SPEC)[1]


def test_partial_folders_and_files_are_removed(tmp_path):
    store = ResultStore(tmp_path / "s")
    half = store.jobs / f"{PARTIAL_PREFIX}abc-1234"
    half.mkdir(parents=True)
    (half / "spec.json").write_text("{}")
    (half / "x.partial").write_text("{}")
    (store.root / "summary.csv.1a2b3c4d.partial").write_text("job_id\n")
    (store.root / "report" / "figures").mkdir(parents=True)
    (store.root / "report" / "figures" / "a.png.partial").write_text("")
    assert store.verify("abc", SPEC) == (None, None)
    assert len(store.remove_partials()) == 3
    assert list(store.jobs.iterdir()) == [] and not list(store.root.rglob("*.partial"))


def test_write_atomic_leaves_no_temporary_files(tmp_path):
    target = tmp_path / "a" / "summary.csv"
    write_atomic(target, "x,y\n1,2\n")
    write_atomic(target, b"x\n3\n")
    assert target.read_text() == "x\n3\n"
    assert [p.name for p in target.parent.iterdir()] == ["summary.csv"]


def test_an_interrupted_write_leaves_the_old_file_and_no_temporary_file(tmp_path, monkeypatch):
    """Ctrl-C / SIGTERM (KeyboardInterrupt from the handler) arriving inside write_atomic."""
    target = tmp_path / "study.json"
    write_atomic(target, "old\n")

    def interrupted(*args):
        raise KeyboardInterrupt
    monkeypatch.setattr("gaitstudy.runner.store.os.fsync", interrupted)
    with pytest.raises(KeyboardInterrupt):
        write_atomic(target, "new\n")
    assert target.read_text() == "old\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["study.json"]
