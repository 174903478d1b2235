"""The label of a lab trial's type (figures 29-30 group trials by it), casadi-free for the report."""

from __future__ import annotations

from typing import Optional


def trial_type(label: Optional[str], speed_m_per_s: float, incline_pct: float = 0.0) -> str:
    """``label`` if given, else '<speed> m/s <incline> %'."""
    return label or f"{speed_m_per_s:g} m/s {incline_pct:g} %"
