"""The report's statement of which tyre wears most against the dominant curve direction."""

import numpy as np
import pytest

from wearmaps.maps import left_curve_share
from wearmaps.report import wheel_order_note


def test_left_curve_share_weights_lateral_acceleration_by_distance():
    # 300 m at +2 m/s2 (left), 100 m straight, 200 m at -1 m/s2 (right), sampled every metre:
    # int |ay| ds is 600 to the left and 200 to the right
    distance = np.arange(0.0, 601.0)
    ay = np.where(distance < 300.0, 2.0, np.where(distance < 400.0, 0.0, -1.0))
    assert left_curve_share(ay, distance) == pytest.approx(0.75, abs=0.01)
    assert left_curve_share(-ay, distance) == pytest.approx(0.25, abs=0.01)
    # the sampling does not matter, only the distance
    coarse = distance[::3]
    assert left_curve_share(np.interp(coarse, distance, ay), coarse) == pytest.approx(
        0.75, abs=0.02)


def test_left_curve_share_of_a_straight_run_is_even():
    assert left_curve_share(np.zeros(10), np.arange(10.0)) == 0.5


def test_wheel_order_note_names_the_outer_front_and_the_axles():
    wheels = ["LF", "RF", "LR", "RR"]
    note = wheel_order_note(wheels, np.array([1.0, 0.96, 0.26, 0.45]), 1.0)
    assert note.startswith("left-hand curves carry 100 %")
    assert "LF wears most" in note
    assert "outer front of those curves, RF, is at 0.96" in note
    assert "every front wears more than every rear" in note
    mirrored = wheel_order_note(wheels, np.array([0.73, 1.0, 0.28, 0.97]), 0.3)
    assert mirrored.startswith("right-hand curves carry 70 %")
    assert "outer front of those curves, LF, is at 0.73" in mirrored
    assert "a rear wears at least as much as a front" in mirrored
    assert "most worn rear 0.97" in mirrored
    # fronts only: no axle comparison
    assert "rear" not in wheel_order_note(["LF", "RF"], np.array([0.5, 1.0]), 0.9)
