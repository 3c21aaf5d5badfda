"""Speed target: constant acceleration per section, Table 2's accelerations and lap time."""

from __future__ import annotations

import csv

import numpy as np
import pytest

KMH = 1 / 3.6


def test_table2_transcription_matches_reference_csv(table2, reference_csv):
    if not reference_csv.is_file():
        pytest.skip("../shared/reference is not beside this checkout")
    with reference_csv.open() as handle:
        rows = list(csv.DictReader(line for line in handle if not line.startswith("#")))
    assert [r["section"] for r in rows] == [t[0] for t in table2]
    for row, ours in zip(rows, table2, strict=True):
        assert float(row["length_m"]) == ours[1]
        assert float(row["longitudinal_acceleration_ms2"]) == ours[5]


def test_speeds_at_section_ends_are_table2s(ideal, table2):
    for (label, start, end), row in zip(ideal.section_bounds(), table2, strict=True):
        v_start, _ = ideal.speed_target(start)
        # The target is continuous: at ``end`` (start of the next section) it is this final speed.
        v_end, _ = ideal.speed_target(end)
        assert v_start == pytest.approx(row[2] * KMH, abs=1e-9), label
        assert v_end == pytest.approx(row[3] * KMH, abs=1e-9), label


def test_longitudinal_accelerations_are_table2s(ideal, table2):
    for (label, start, end), row in zip(ideal.section_bounds(), table2, strict=True):
        s = np.linspace(start, end, 9)[:-1]
        _, acceleration = ideal.speed_target(s)
        assert np.ptp(acceleration) == 0.0, label  # constant within the section
        assert acceleration[0] == pytest.approx(row[5], abs=0.01), label


def test_acceleration_is_dv_dt(ideal):
    """Finite differences of the target speed give v dv/ds = a inside each section."""
    for _, start, end in ideal.section_bounds():
        s = np.linspace(start + 1.0, end - 1.0, 50)
        h = 1e-4
        v, a = ideal.speed_target(s)
        dv_ds = (ideal.speed_target(s + h)[0] - ideal.speed_target(s - h)[0]) / (2 * h)
        assert v * dv_ds == pytest.approx(a, abs=1e-6)


def test_nominal_lap_time_is_73_6_s(ideal, table2):
    # Independent of the implementation's 2L/(v0 + v1): t = (v1 - v0)/a, or L/v when a = 0.
    expected = 0.0
    for _, length, v0, v1, *_ in table2:
        v0, v1 = v0 * KMH, v1 * KMH
        a = (v1**2 - v0**2) / (2 * length)
        expected += (v1 - v0) / a if a else length / v0
    assert ideal.nominal_lap_time() == pytest.approx(expected, rel=1e-12)
    assert ideal.nominal_lap_time() == pytest.approx(73.6, abs=0.05)
    assert ideal.nominal_time(ideal.length) == pytest.approx(ideal.nominal_lap_time())
    times = ideal.nominal_time(np.linspace(0.0, ideal.length, 500))
    assert times[0] == 0.0 and np.all(np.diff(times) > 0)


def test_nominal_time_integrates_one_over_speed(ideal):
    # Section S3 runs at constant 25 m/s; S7 decelerates from 130 to 90 km/h.
    _, start, end = ideal.section_bounds()[2]
    assert ideal.nominal_time(end) - ideal.nominal_time(start) == pytest.approx(166.0 / 25.0)
    _, start, end = ideal.section_bounds()[6]
    s = np.linspace(start, end, 20001)
    v, _ = ideal.speed_target(s)
    numeric = np.sum(0.5 * (1 / v[1:] + 1 / v[:-1]) * np.diff(s))
    assert ideal.nominal_time(end) - ideal.nominal_time(start) == pytest.approx(numeric, rel=1e-8)


def test_lateral_accelerations_are_table2s(ideal, table2):
    rows = ideal.nominal_lateral_acceleration()
    for (label, low, high), row in zip(rows, table2, strict=True):
        if row[6] is None:
            continue  # S6: not given in Table 2
        assert low == pytest.approx(min(row[6], row[7]), abs=0.06), label
        assert high == pytest.approx(max(row[6], row[7]), abs=0.06), label
    # The lane change at 130 km/h: v^2 times the peak of its S-bend curvature.
    assert 1.0 < rows[5][2] < 2.5


def test_lateral_acceleration_along_the_path(ideal):
    _, start, end = ideal.section_bounds()[7]  # S8, 90 km/h on R = 100 m, to the left
    assert ideal.lateral_acceleration(0.5 * (start + end)) == pytest.approx(25.0**2 / 100.0)


def test_target_holds_the_end_speeds_outside_the_track(ideal):
    speed, acceleration = ideal.speed_target(np.array([-5.0, ideal.length + 5.0]))
    assert speed == pytest.approx([0.0, 0.0]) and acceleration == pytest.approx([0.0, 0.0])
