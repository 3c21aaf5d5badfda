"""Shared fixtures: the ideal track of Table 2 (seed 002) and small tracks built in code."""

from __future__ import annotations

from pathlib import Path

import pytest

from tracks import Section, Track, load_track

ROOT = Path(__file__).resolve().parents[2]
IDEAL_TRACK_FILE = ROOT / "scenarios" / "tracks" / "ideal_track.yaml"
# The project's shared/ sits beside the repository root (DESIGN.md); CI checkouts may lack it.
REFERENCE_CSV = ROOT.parent / "shared" / "reference" / "ideal_track_sections.csv"

# Table 2 of seed 002 (also ../shared/reference/ideal_track_sections.csv): label, length [m],
# initial and final speed [km/h], radius [m] (None: straight or lane change), longitudinal
# acceleration [m/s^2], lateral acceleration min and max [m/s^2] (None: not given).
TABLE2 = [
    ("S1", 100, 0, 50, None, 0.96, 0.0, 0.0),
    ("S2", 300, 50, 90, 385, 0.72, 0.5, 1.6),
    ("S3", 166, 90, 90, 208, 0.00, 3.0, 3.0),
    ("S4", 300, 90, 110, 139, 0.51, 4.5, 6.7),
    ("S5", 50, 110, 130, None, 3.70, 0.0, 0.0),
    ("S6", 150, 130, 130, None, 0.00, None, None),
    ("S7", 100, 130, 90, None, -3.40, 0.0, 0.0),
    ("S8", 130, 90, 90, 100, 0.00, 6.2, 6.2),
    ("S9", 90, 90, 80, None, -0.73, 0.0, 0.0),
    ("S10", 80, 80, 40, 80, -2.31, 1.5, 6.2),
    ("S11", 20, 40, 0, None, -3.09, 0.0, 0.0),
]


@pytest.fixture(scope="session")
def ideal() -> Track:
    return load_track(IDEAL_TRACK_FILE)


@pytest.fixture(scope="session")
def ideal_path(ideal):
    return ideal.path(0.5)


@pytest.fixture(scope="session")
def table2():
    return TABLE2


@pytest.fixture(scope="session")
def reference_csv():
    return REFERENCE_CSV


@pytest.fixture(scope="session")
def arc_track():
    return _arc_track


@pytest.fixture(scope="session")
def lane_change_track():
    return _lane_change_track


def _arc_track(radius: float = 200.0, length: float = 200.0, direction: int = 1,
               transition: float = 40.0) -> Track:
    """Straight 100 m, one curve, straight 100 m, at a constant 20 m/s."""
    return Track("arc", [
        Section("A", "straight", 100.0, 20.0, 20.0),
        Section("B", "curve", length, 20.0, 20.0, radius=radius, direction=direction),
        Section("C", "straight", 100.0, 20.0, 20.0),
    ], transition_length=transition)


def _lane_change_track(shift: float, length: float = 120.0) -> Track:
    """Straight 50 m, a lane change, straight 50 m, at a constant 30 m/s."""
    return Track("lane change", [
        Section("A", "straight", 50.0, 30.0, 30.0),
        Section("B", "double_lane_change", length, 30.0, 30.0, direction=1 if shift > 0 else -1,
                lateral_shift=shift),
        Section("C", "straight", 50.0, 30.0, 30.0),
    ])
