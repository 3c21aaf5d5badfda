"""The default car over the ideal track of seed 002 (acceptance item 1): about 15 s."""

from __future__ import annotations

import numpy as np
import pytest

from vehicle.datasets import to_dataset
from vehicle.metrics import section_metrics

# Table 2 of seed 002 (../shared/reference/ideal_track_sections.csv): longitudinal
# acceleration and the largest lateral acceleration where the table gives one (curves).
TABLE2_AX = {"S1": 0.96, "S2": 0.72, "S3": 0.00, "S4": 0.51, "S5": 3.70, "S6": 0.00,
             "S7": -3.40, "S8": 0.00, "S9": -0.73, "S10": -2.31, "S11": -3.09}
TABLE2_AY_MAX = {"S2": 1.6, "S3": 3.0, "S4": 6.7, "S8": 6.2, "S10": 6.2}


@pytest.fixture(scope="module")
def metrics(ideal_run):
    return {m["section"]: m for m in section_metrics(to_dataset(ideal_run))}


def test_the_power_limited_section_is_reported(ideal_run):
    assert [(f.section, f.kind) for f in ideal_run.findings] == [("S5", "drive")]
    finding = ideal_run.findings[0]
    assert finding.needed == pytest.approx(3.70, abs=0.01)
    assert 115.0 < finding.speed * 3.6 < 125.0  # judged at about 120 km/h
    assert finding.available < 1.5
    assert "power" in finding.message() and "S5" in finding.message()


def test_followable_sections_follow_table2(metrics):
    followable = [k for k, m in metrics.items() if m["followable"]]
    # S5 asks for power the car has not; S6 and S7 start from the slower exit of S5
    assert set(metrics) - set(followable) == {"S5", "S6", "S7"}
    for label in followable:
        m = metrics[label]
        assert m["speed_rms_error_kmh"] < 2.0, label
        assert m["mean_dvdt"] == pytest.approx(TABLE2_AX[label], abs=0.15), label
        if label in TABLE2_AY_MAX:
            # clear of the clothoids at the section ends, where Table 2 describes the section
            assert m["peak_ay_core"] == pytest.approx(m["nominal_ay_core_max"], rel=0.10)
            if label == "S10":
                # Table 2's 6.2 is 80 km/h on 80 m; the path reaches 1/80 m only after half
                # its entry clothoid, at 76 km/h: the track itself asks 5.6 there (-10 %)
                assert m["nominal_ay_core_max"] == pytest.approx(6.2, rel=0.10)
                assert m["peak_ay_core"] == pytest.approx(6.2, rel=0.105), label
            else:
                assert m["peak_ay_core"] == pytest.approx(TABLE2_AY_MAX[label], rel=0.10), label


def test_lane_change_and_path_error(ideal_run, metrics):
    assert metrics["S6"]["lateral_shift"] == pytest.approx(5.0, abs=0.25)
    offset = ideal_run.record[:, 15]
    assert np.sqrt(np.mean(offset**2)) <= 0.3
    assert np.abs(offset).max() <= 0.8


def test_lap_time_beside_table2(ideal_run):
    """Table 2 implies 73.6 s (the paper's text says 55 s); the car loses a little in S5-S7."""
    assert ideal_run.path.nominal_lap_time == pytest.approx(73.6, abs=0.1)
    assert ideal_run.path.nominal_lap_time < ideal_run.lap_time < 76.0
