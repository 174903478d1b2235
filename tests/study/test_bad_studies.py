"""The bad-study corpus, run through the real command line.

Every ``tests/study/bad/*.yaml`` carries its expectation in header comment lines:

  # expect-line: N              the line the message must name (``FILE:N:``)
  # expect-field: dotted.path   a substring of the message (the field path)
  # expect-text: words          optional, another substring of the message

Files that cannot carry a comment (not UTF-8, binary, too large) are generated into tmp_path by
GENERATED below, with the same three expectations.  Each file is run as ``python -m gaitstudy
validate FILE --out TMP`` in a child process, which must exit 2 with ``FILE:N: field`` on stderr, no
traceback, nothing in TMP, at most 5 s CPU and within 500 MiB of address space (RLIMIT_AS: a child
that needs more fails with MemoryError; the child's ru_maxrss cannot serve, as Linux carries the
forking pytest's peak RSS into it across exec; RLIMIT_CPU and a wall timeout guard against hangs).
Then ``run FILE --out TMP`` (which reads the file through the same loader and schema) must do the
same, in this process (typer's CliRunner, its CPU time measured), which halves the suite's cost
here; tests/study/test_numeric_boundaries.py runs ``run`` on a bad file as a child process too.
"""

from __future__ import annotations

import os
import resource
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from gaitstudy.cli import app

BAD = Path(__file__).parent / "bad"
FILES = sorted(BAD.glob("*.yaml"))
MAX_CPU_S = 5.0
MAX_ADDRESS_SPACE = 500 << 20
ROOT = Path(__file__).resolve().parents[2]

GOOD = b"name: p\ndescription: d\ntask: pendulum_swingup\noptions: {nodes: 20}\n"
GENERATED = {
    # name: (bytes, line, field, text)
    "not_utf8": (GOOD + b"# caf\xe9 in latin-1\n", 5, "(file)", "not UTF-8"),
    "binary": (b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR", 3, "(file)", "NUL byte"),
    "nul_byte": (GOOD.replace(b"options", b"opt\x00ions"), 4, "(file)", "NUL byte"),
    "control_char": (GOOD.replace(b"description: d", b"description: d\x07"), 2, "(file)", "control character"),
    "oversized": (GOOD + b"# " + b"x" * (1 << 20) + b"\n", 1, "(file)", "over the limit of 1048576 bytes"),
    "utf16": ("name: p\n".encode("utf-16"), 1, "(file)", "NUL byte"),
}


def expectations(path: Path) -> dict:
    """The ``# expect-KEY: value`` header lines of a corpus file."""
    found = {}
    for line in path.read_text().splitlines():
        if not line.startswith("#"):
            break
        key, sep, value = line[1:].strip().partition(":")
        if sep and key.startswith("expect-"):
            found[key[len("expect-"):]] = value.strip()
    return found


def _limits():
    resource.setrlimit(resource.RLIMIT_CPU, (int(2 * MAX_CPU_S), int(2 * MAX_CPU_S) + 1))
    resource.setrlimit(resource.RLIMIT_AS, (MAX_ADDRESS_SPACE, MAX_ADDRESS_SPACE))


def run_cli(*args: str) -> tuple[int, str, float]:
    """(exit code, stderr, CPU seconds) of ``python -m gaitstudy ARGS``."""
    with tempfile.TemporaryFile() as err:
        proc = subprocess.Popen([sys.executable, "-m", "gaitstudy", *args], stdin=subprocess.DEVNULL,
                                stdout=subprocess.DEVNULL, stderr=err, preexec_fn=_limits, cwd=ROOT)
        timer = threading.Timer(60, proc.kill)
        timer.start()
        _, status, usage = os.wait4(proc.pid, 0)
        timer.cancel()
        proc.returncode = os.waitstatus_to_exitcode(status)  # reaped here, not by Popen
        err.seek(0)
        return proc.returncode, err.read().decode("utf-8", "replace"), usage.ru_utime + usage.ru_stime


def run_in_process(*args: str) -> tuple[int, str, float]:
    """(exit code, stderr, CPU seconds) of ``gaitstudy ARGS`` in this process."""
    start = time.process_time()
    result = CliRunner().invoke(app, list(args))
    return result.exit_code, result.stderr, time.process_time() - start


def check(path: Path, line, field: str, text: str | None, out: Path) -> None:
    """validate (a child process under limits), then run (in this process), each refuse the file as
    expected."""
    results = [run_cli("validate", str(path), "--out", str(out))]
    results.append(run_in_process("run", str(path), "--out", str(out)))
    for command, (code, stderr, cpu) in zip(("validate", "run"), results):
        where = f"{command} {path.name}: {stderr[-600:]}"
        assert code == 2, where
        assert f"{path}:{line}:" in stderr, where
        assert field in stderr, where
        assert text is None or text in stderr, where
        assert "Traceback" not in stderr, where
        assert not any(out.iterdir()), where
        assert cpu <= MAX_CPU_S, f"{where} ({cpu:.1f} s CPU)"


def test_the_corpus_is_large_enough():
    assert len([p for p in FILES if p.name.startswith("study_")]) + len(GENERATED) >= 35
    for path in FILES:
        assert {"line", "field"} <= set(expectations(path)), path.name


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.stem)
def test_bad_file_exits_2_naming_file_field_and_line(path, tmp_path):
    expect = expectations(path)
    check(path, expect["line"], expect["field"], expect.get("text"), tmp_path)


@pytest.mark.parametrize("name", GENERATED)
def test_generated_bad_file(name, tmp_path):
    data, line, field, text = GENERATED[name]
    path = tmp_path / f"{name}.yaml"
    path.write_bytes(data)
    out = tmp_path / "out"
    out.mkdir()
    check(path, line, field, text, out)
