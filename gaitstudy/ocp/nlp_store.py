"""Built NLPs shared per process and across the processes of a machine (on disk).

  file: <cache>/nlp/<structure digest>-gaitstudy<version>-casadi<version>.casadi
        (<cache> = $GAITSTUDY_CACHE or ~/.cache/gaitstudy, ``model.codegen.cache_root``)
  content (CasADi serialisation): the structure's canonical JSON, the IPOPT nlpsol, the terms and
        signals Functions
A file is written to a temporary name and renamed into place (atomic), while holding an advisory
lock (``<file>.lock``), so two workers needing the same structure at once build it once: the second
waits and loads.  A file that cannot be read is rebuilt; a cache that cannot be written is skipped.
A stored NLP with compiled point blocks (``solver.compile``) refers to their C libraries in the
``codegen`` cache; without them it cannot be loaded and is rebuilt (which compiles them again).

Opt-in: only with ``GAITSTUDY_NLP_STORE=1`` in the environment; otherwise every process builds its
own.  Since the derivatives are assembled from per-point blocks (``point_blocks``), a build is cheap
and the store saves little.  Measured (60 points, exact Hessian, casadi 3.8.2, this 2-core machine):
build 0.4-0.6 s once the blocks' C libraries are cached (3.5-4 s when the whole NLP was expanded and
differentiated), load 0.2 s, file 21-24 MB (245 MB before).
"""

from __future__ import annotations

import fcntl
import os
import tempfile
import time
from contextlib import contextmanager
from pathlib import Path

import casadi as ca

from .. import __version__
from ..model.codegen import cache_directory
from ..model.gait2d import Gait2D
from .built_cache import BuiltCache
from .nlp import BuiltNLP, build
from .problem import GaitProblem
from .structure import NLPStructure, structure_of

_BUILT: BuiltCache[BuiltNLP] = BuiltCache()  # per process, by structure digest
STORE_VARIABLE = "GAITSTUDY_NLP_STORE"


def store_enabled() -> bool:
    """Whether built NLPs are shared on disk (module docstring): GAITSTUDY_NLP_STORE=1."""
    return os.environ.get(STORE_VARIABLE, "") == "1"


def built_nlp(model: Gait2D, problem: GaitProblem) -> BuiltNLP:
    """The built NLP of the structure of (model, problem): from this process, the disk (when the
    store is enabled), or built."""
    structure = structure_of(model, problem)
    stored = store_enabled()
    return _BUILT.get(structure.digest,
                      lambda: load_or_build(structure, model) if stored else build(structure, model))


def store_path(structure: NLPStructure) -> Path:
    return cache_directory("nlp") / f"{structure.digest}-gaitstudy{__version__}-casadi{ca.__version__}.casadi"


@contextmanager
def _locked(path: Path):
    with open(path.with_name(path.name + ".lock"), "a") as fh:
        fcntl.flock(fh, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(fh, fcntl.LOCK_UN)


def load_or_build(structure: NLPStructure, model: Gait2D) -> BuiltNLP:
    """Load the stored build of ``structure``, or build it (``model`` lends its Functions) and store it."""
    try:
        path = store_path(structure)
        with _locked(path):
            if path.exists():
                try:
                    return load(path, structure)
                except (RuntimeError, ValueError, OSError):
                    pass  # a damaged or foreign file: rebuilt below and replaced
            built = build(structure, model)
            save(built, path)
            return built
    except OSError:  # no writable cache: build in memory
        return build(structure, model)


def save(built: BuiltNLP, path: Path) -> None:
    """Write ``built`` to ``path`` atomically (temporary file in the same folder, then rename)."""
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".tmp")
    os.close(fd)
    try:
        out = ca.FileSerializer(tmp)
        out.pack(built.structure.to_json())
        for function in (built.solver, built.term_function, built.signal_function):
            out.pack(function)
        del out  # flushes and closes the file
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def load(path: Path, structure: NLPStructure) -> BuiltNLP:
    """The BuiltNLP stored at ``path``; ValueError if it holds another structure."""
    start = time.perf_counter()
    data = ca.FileDeserializer(str(path))
    if data.unpack() != structure.to_json():
        raise ValueError(f"{path}: holds another structure")
    solver, terms, signals = data.unpack(), data.unpack(), data.unpack()
    return BuiltNLP(structure, solver, terms, signals, time.perf_counter() - start, loaded=True)
