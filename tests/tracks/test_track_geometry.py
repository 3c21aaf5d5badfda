"""Geometry of the path: lengths, clothoids, arcs, lane changes, continuity, interpolation."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.special import fresnel

from tracks import SECTION_KINDS


def test_ideal_track_length_is_the_sum_of_its_sections(ideal, ideal_path, table2):
    assert ideal.length == pytest.approx(1486.0, abs=1e-12)
    assert sum(row[1] for row in table2) == 1486
    bounds = ideal.section_bounds()
    assert [b[0] for b in bounds] == [row[0] for row in table2]
    assert bounds[0][1] == 0.0 and bounds[-1][2] == pytest.approx(1486.0)
    for (_, _, end), (_, start, _) in zip(bounds[:-1], bounds[1:], strict=True):
        assert start == end
    # The path spans the same length; its step is no larger than asked.
    assert ideal_path.s[-1] == pytest.approx(1486.0) and np.diff(ideal_path.s).max() <= 0.5


def test_curvature_has_no_jumps(ideal, ideal_path):
    """Steps of curvature per ds stay within the steepest clothoid (or lane-change) slope."""
    kappa = np.array([sec.curvature for sec in ideal.sections])
    clothoid_slope = np.abs(np.diff(kappa)).max() / ideal.transition_length
    dlc = ideal.sections[5]
    theta_m = SECTION_KINDS.get(dlc.kind).peak_heading(dlc)
    dlc_slope = 2 * np.pi**2 * abs(theta_m) / dlc.length**2  # d/ds of (pi theta_m/L) sin(2 pi s/L)
    ds = np.diff(ideal_path.s)
    steps = np.abs(np.diff(ideal_path.curvature))
    assert np.all(steps <= max(clothoid_slope, dlc_slope) * ds * (1 + 1e-9) + 1e-15)
    # ...and the sampled path really reaches each curve's nominal curvature.
    for (label, start, end), sec in zip(ideal.section_bounds(), ideal.sections, strict=True):
        if sec.kind == "curve":
            mid = ideal_path.at(0.5 * (start + end)).curvature
            assert mid == pytest.approx(1.0 / sec.radius, rel=1e-12), label


@pytest.mark.parametrize("direction", [1, -1])
def test_curve_turns_by_length_over_radius(arc_track, direction):
    track = arc_track(radius=150.0, length=180.0, direction=direction, transition=30.0)
    half = 15.0
    _, start, end = track.section_bounds()[1]
    turned = track.heading(end + half) - track.heading(start - half)
    assert turned == pytest.approx(direction * 180.0 / 150.0, abs=1e-12)
    # Outside the transitions the straights keep their heading.
    assert track.heading(np.array([0.0, start - half])) == pytest.approx([0.0, 0.0], abs=1e-15)


def test_ideal_track_turns_by_the_sum_of_its_curves(ideal, ideal_path):
    curves = [sec for sec in ideal.sections if sec.kind == "curve"]
    expected = sum(sec.direction * sec.length / sec.radius for sec in curves)
    assert ideal_path.heading[-1] == pytest.approx(expected, abs=1e-12)
    # S2-S4 run into each other: together with their outer transitions they turn by their sum.
    bounds = ideal.section_bounds()
    half = 0.5 * ideal.transition_length
    group = ideal.heading(bounds[3][2] + half) - ideal.heading(bounds[1][1] - half)
    assert group == pytest.approx(sum(s.length / s.radius for s in ideal.sections[1:4]), abs=1e-12)


def test_clothoid_matches_closed_form(arc_track):
    """Along the entry transition: kappa = u/(R Lt), heading = u^2/(2 R Lt), Fresnel x, y."""
    radius, transition = 200.0, 40.0
    track = arc_track(radius=radius, transition=transition)
    path = track.path(0.25)
    s0 = 100.0 - 0.5 * transition
    on = (path.s >= s0) & (path.s <= s0 + transition)
    u = path.s[on] - s0
    assert path.curvature[on] == pytest.approx(u / (radius * transition), abs=1e-14)
    assert path.heading[on] == pytest.approx(u**2 / (2 * radius * transition), abs=1e-13)
    scale = np.sqrt(np.pi * radius * transition)
    fresnel_s, fresnel_c = fresnel(u / scale)
    assert path.x[on] - s0 == pytest.approx(scale * fresnel_c, abs=1e-10)
    assert path.y[on] == pytest.approx(scale * fresnel_s, abs=1e-10)


def test_constant_radius_part_is_a_circle(arc_track):
    radius, transition = 200.0, 40.0
    track = arc_track(radius=radius, transition=transition)
    path = track.path(0.5)
    on = (path.s >= 100.0 + 0.5 * transition) & (path.s <= 300.0 - 0.5 * transition)
    centre_x = path.x[on] - radius * np.sin(path.heading[on])
    centre_y = path.y[on] + radius * np.cos(path.heading[on])
    assert np.ptp(centre_x) < 1e-9 and np.ptp(centre_y) < 1e-9


def _in_entry_frame(path, start, end):
    """Forward and lateral displacement, and heading change, over [start, end] [m]."""
    x, y, heading, _ = path.at(np.array([start, end]))
    dx, dy = x[1] - x[0], y[1] - y[0]
    c, s = np.cos(heading[0]), np.sin(heading[0])
    return c * dx + s * dy, -s * dx + c * dy, heading[1] - heading[0]


def test_ideal_lane_change_shifts_by_five_metres(ideal, ideal_path):
    label, start, end = ideal.section_bounds()[5]
    assert label == "S6"
    forward, lateral, turned = _in_entry_frame(ideal_path, start, end)
    assert lateral == pytest.approx(5.0, abs=1e-9)
    assert turned == pytest.approx(0.0, abs=1e-13)
    assert 145.0 < forward < 150.0  # the arc is 150 m; the S-bend costs a little forward travel
    assert ideal_path.at(np.array([start, end])).curvature == pytest.approx([0, 0], abs=1e-15)


@pytest.mark.parametrize("shift", [3.5, -3.5, 12.0])
def test_lane_change_shift_is_exact_either_way(lane_change_track, shift):
    track = lane_change_track(shift)
    path = track.path(0.5)
    _, start, end = track.section_bounds()[1]
    forward, lateral, turned = _in_entry_frame(path, start, end)
    assert lateral == pytest.approx(shift, abs=1e-9)
    assert turned == pytest.approx(0.0, abs=1e-13)
    # The curvature is one S-bend: one sign for the first half, the other for the second.
    mid = 0.5 * (start + end)
    first, second = track.curvature(mid - 30.0), track.curvature(mid + 30.0)
    assert np.sign(first) == np.sign(shift) == -np.sign(second)


def test_at_interpolates_the_exact_path(ideal, ideal_path):
    rng = np.random.default_rng(1)
    s = rng.uniform(0.0, ideal.length, 400)
    point = ideal_path.at(s)
    assert point.heading == pytest.approx(ideal.heading(s), abs=1e-9)
    assert point.curvature == pytest.approx(ideal.curvature(s), abs=2e-6)
    fine = ideal.path(0.05)
    exact = fine.at(s)
    assert point.x == pytest.approx(exact.x, abs=1e-6)
    assert point.y == pytest.approx(exact.y, abs=1e-6)
    # Coarse and fine samplings agree where they share points: positions are step-independent.
    assert fine.x[-1] == pytest.approx(ideal_path.x[-1], abs=1e-9)
    assert fine.y[-1] == pytest.approx(ideal_path.y[-1], abs=1e-9)


def test_path_continues_along_its_end_tangents(ideal, ideal_path):
    before = ideal_path.at(-10.0)
    assert (before.x, before.y, before.heading, before.curvature) == pytest.approx(
        (-10.0, 0.0, 0.0, 0.0), abs=1e-12)
    after = ideal_path.at(ideal.length + 10.0)
    end = ideal_path.at(ideal.length)
    assert after.x - end.x == pytest.approx(10.0 * np.cos(end.heading), abs=1e-9)
    assert after.y - end.y == pytest.approx(10.0 * np.sin(end.heading), abs=1e-9)


def test_section_index_and_labels(ideal, ideal_path):
    assert ideal_path.section_label(0.0) == "S1"
    assert ideal_path.section_label(100.0) == "S2"  # a boundary belongs to the next section
    assert list(ideal_path.section_label(np.array([99.9, 1485.0, 1486.0]))) == ["S1", "S11",
                                                                                  "S11"]
    counts = np.bincount(ideal_path.section, minlength=11)
    lengths = np.array([sec.length for sec in ideal.sections])
    assert counts[:-1] == pytest.approx(lengths[:-1] / 0.5)
    assert not ideal_path.x.flags.writeable


def test_section_kinds_are_documented():
    assert set(SECTION_KINDS.names()) == {"straight", "curve", "double_lane_change"}
    for name in SECTION_KINDS:
        doc = SECTION_KINDS.get(name).__doc__.strip()
        assert doc.count(". ") == 0 and doc.endswith("."), name
