"""Shared fixtures: small aircraft built in code."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

import morphwing as mw

REPO = Path(__file__).resolve().parents[1]


def rectangular_wing(
    span: float,
    chord: float = 1.0,
    *,
    chordwise: int = 1,
    spanwise: int = 8,
    spacing: str = "uniform",
    chordwise_spacing: str = "uniform",
    camber: str | None = None,
    twist_deg: float = 0.0,
) -> mw.Aircraft:
    """A flat (or cambered) rectangular wing of the given span, mirrored."""
    secs = (
        mw.Section((0.0, 0.0, 0.0), chord, twist_deg, camber),
        mw.Section((0.0, span / 2, 0.0), chord, twist_deg, camber),
    )
    surf = mw.Surface(
        "wing",
        secs,
        chordwise=chordwise,
        spanwise=spanwise,
        spacing=spacing,
        chordwise_spacing=chordwise_spacing,
        mirror=True,
    )
    return mw.Aircraft("rectangular", mw.Reference(span * chord, span, chord), (surf,))


def lift_slope(model: mw.AeroModel, speed: float = 30.0) -> float:
    """dCL/dalpha per radian by a central difference of +-1 deg (exact for
    the linear vortex lattice up to the small-angle terms of the onset)."""
    up = model.analyze(mw.OperatingPoint(speed, 1.0)).CL
    down = model.analyze(mw.OperatingPoint(speed, -1.0)).CL
    return (up - down) / math.radians(2.0)


@pytest.fixture
def simple_wing() -> mw.Aircraft:
    return mw.load_aircraft(REPO / "examples" / "simple_wing.toml")
