"""Compile CasADi Functions to C shared libraries, cached by the hash of the generated source.

The generated C of a Function is hashed; ``<cache>/<name>_<hash>.so`` is built once with the system C
compiler and loaded with ``casadi.external``, so every process of a study (and every later run) reuses
the same library.  Without a compiler the original (virtual-machine) Function is returned.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import casadi as ca

DEFAULT_FLAGS = ("-O1",)


def cache_root() -> Path:
    """``$GAITSTUDY_CACHE`` or ``~/.cache/gaitstudy`` (not created)."""
    return Path(os.environ.get("GAITSTUDY_CACHE") or Path.home() / ".cache" / "gaitstudy")


def cache_directory(kind: str = "codegen") -> Path:
    """``<cache_root>/<kind>`` (created on demand): ``codegen`` for libraries, ``nlp`` for built NLPs."""
    path = cache_root() / kind
    path.mkdir(parents=True, exist_ok=True)
    return path


def _build(source: Path, stem: str, cache: Path, flags) -> Path:
    """Compile ``source`` to ``<cache>/<stem>_<hash>.so`` unless that library exists already."""
    digest = hashlib.sha256(source.read_bytes() + " ".join(flags).encode()).hexdigest()[:16]
    library = cache / f"{stem}_{digest}.so"
    if not library.exists():
        partial = source.with_suffix(".so")
        cc = os.environ.get("CC", "gcc")
        subprocess.run([cc, *flags, "-shared", "-fPIC", "-o", str(partial), str(source), "-lm"],
                       check=True, capture_output=True)
        os.replace(partial, library)  # atomic: concurrent workers never load a half-written file
    return library


def compiler_available() -> bool:
    return shutil.which(os.environ.get("CC", "gcc")) is not None


def compile_function(function: ca.Function, flags=DEFAULT_FLAGS, cache: Path | None = None) -> ca.Function:
    """A compiled equivalent of ``function`` (same name, inputs and outputs), or ``function`` itself
    when no C compiler is available."""
    if not compiler_available():
        return function
    cache = cache or cache_directory()
    name = function.name()
    with tempfile.TemporaryDirectory(dir=cache) as tmp:
        gen = ca.CodeGenerator(f"{name}.c", {"with_header": False})
        gen.add(function)
        gen.generate(tmp + os.sep)
        library = _build(Path(tmp) / f"{name}.c", name, cache, flags)
    return ca.external(name, str(library))
