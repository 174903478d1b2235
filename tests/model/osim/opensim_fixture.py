"""The OpenSim 4.6 reference fixture of Hamner's model (tools/opensim_reference/make_hamner_fixture.py
writes it): its path, and all of its arrays for a test module."""

from pathlib import Path

import numpy as np
import pytest

FIXTURE = Path(__file__).parent / "fixtures" / "hamner_opensim.npz"


def load_reference() -> dict:
    """Every array of the fixture; skips the calling test when the fixture is absent."""
    if not FIXTURE.exists():
        pytest.skip(f"OpenSim reference fixture {FIXTURE} is absent "
                    "(tools/opensim_reference/make_hamner_fixture.py writes it)")
    with np.load(FIXTURE, allow_pickle=False) as data:
        return {k: data[k] for k in data.files}
