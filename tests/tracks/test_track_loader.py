"""Track files: the ideal track, units, round trip, and one clear error per kind of bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest

from toolbox.inputs import InputError
from tracks import Section, Track, load_track, parse_speed, track_from_dict

GOOD = """\
name: test track
transition_length: 20.0
sections:
  - {label: S1, kind: straight, length: 100, initial_speed: "0 km/h", final_speed: "50 km/h"}
  - {label: S2, kind: curve, length: 300, radius: 385, direction: left, initial_speed: "50 km/h", final_speed: 25}
  - {label: S3, kind: double_lane_change, length: 150, lateral_shift: 5, initial_speed: "25 m/s", final_speed: "90 km/h"}
  - {label: S4, kind: straight, length: 100, initial_speed: "90 km/h", final_speed: "0 km/h"}
"""  # noqa: E501  (one section per line keeps the line numbers of the cases below obvious)


def write(tmp_path, text, line=None, old=None, new=None):
    if line is not None:
        lines = text.splitlines(keepends=True)
        assert old in lines[line - 1], (old, lines[line - 1])
        lines[line - 1] = lines[line - 1].replace(old, new, 1)
        text = "".join(lines)
    path = tmp_path / "track.yaml"
    path.write_text(text)
    return path


def test_ideal_track_file(ideal):
    assert ideal.name.startswith("ideal track")
    assert [sec.label for sec in ideal.sections] == [f"S{i}" for i in range(1, 12)]
    assert ideal.transition_length == 20.0
    curves = [sec for sec in ideal.sections if sec.kind == "curve"]
    assert [sec.radius for sec in curves] == [385, 208, 139, 100, 80]
    assert all(sec.direction == 1 for sec in curves)  # all left: see the file's header
    dlc = ideal.sections[5]
    assert (dlc.kind, dlc.lateral_shift, dlc.radius, dlc.direction) == (
        "double_lane_change", 5.0, math.inf, 1)
    assert ideal.sections[0].radius == math.inf and ideal.sections[0].direction == 0
    assert ideal.sections[4].final_speed == pytest.approx(130 / 3.6, rel=1e-15)


def test_good_file_mixes_units(tmp_path):
    track = load_track(write(tmp_path, GOOD))
    assert [sec.final_speed for sec in track.sections[:3]] == pytest.approx(
        [50 / 3.6, 25.0, 25.0])
    assert track.length == 650.0


def test_to_dict_round_trips(ideal):
    again = track_from_dict(ideal.to_dict())
    assert again == ideal
    assert again.path(1.0).y[-1] == pytest.approx(ideal.path(1.0).y[-1], abs=1e-12)


@pytest.mark.parametrize(("text", "expected"), [
    (25, 25.0), (12.5, 12.5), ("90 km/h", 25.0), ("25 m/s", 25.0), ("90km/h", 25.0),
    ("36 km h-1", 10.0), ("1.5e1 m s-1", 15.0), ("0 km/h", 0.0),
])
def test_parse_speed(text, expected):
    assert parse_speed(text) == pytest.approx(expected, rel=1e-15)


# (line, old, new, key, expected fragments of the message[, line of the error if not ``line``])
BAD = {
    "unknown kind": (5, "kind: curve", "kind: curv", "sections[1].kind",
                     ["unknown section kind 'curv'", "did you mean 'curve'",
                      "straight", "double_lane_change"]),
    "negative length": (4, "length: 100", "length: -100", "sections[0].length",
                        ["1 m <= length"]),
    # plausibility: shorter than a car, or longer than a route of sections should be
    "vanishing length": (4, "length: 100", "length: 1e-300", "sections[0].length",
                         ["1 m <= length", "shorter than a car"]),
    "astronomic length": (4, "length: 100", "length: 1e12", "sections[0].length",
                          ["length <= 100000 m"]),
    "vanishing radius": (5, "radius: 385", "radius: 1e-300", "sections[1].radius",
                         ["5 m <= radius", "no tighter than about 5 m"]),
    "speed of a rocket": (4, 'final_speed: "50 km/h"', 'final_speed: "3000 km/h"',
                          "sections[0].final_speed", ["the top speed"]),
    "negative radius": (5, "radius: 385", "radius: -385", "sections[1].radius",
                        ["radius [m]", "> 0"]),
    "zero radius": (5, "radius: 385", "radius: 0", "sections[1].radius", ["> 0"]),
    "curve without radius": (5, "radius: 385, ", "", "sections[1].radius",
                             ["missing", "curve radius [m]"]),
    "curve without direction": (5, "direction: left, ", "", "sections[1].direction",
                                ["missing", "'left' or 'right'"]),
    "misspelt direction": (5, "direction: left", "direction: lft", "sections[1].direction",
                           ["did you mean 'left'"]),
    "lane change without shift": (6, "lateral_shift: 5, ", "", "sections[2].lateral_shift",
                                  ["missing", "lateral shift [m]"]),
    "zero lane change shift": (6, "lateral_shift: 5", "lateral_shift: 0",
                               "sections[2].lateral_shift", ["not 0"]),
    "lane change shift too large": (6, "lateral_shift: 5", "lateral_shift: 80",
                                    "sections[2].lateral_shift", ["too large", "<= 55"]),
    "negative speed": (7, 'final_speed: "0 km/h"', 'final_speed: "-10 km/h"',
                       "sections[3].final_speed", ["a speed from 0 to"]),
    "speed mismatch": (6, 'initial_speed: "25 m/s"', 'initial_speed: "80 km/h"',
                       "sections[2].initial_speed",
                       ["final speed of S2", "previous section's final speed, 25 m/s"]),
    "unknown speed unit": (4, '"50 km/h"', '"50 kmh"', "sections[0].final_speed",
                           ["unknown speed unit 'kmh'", "did you mean 'km/h'"]),
    "speed without unit": (4, '"50 km/h"', '"50"', "sections[0].final_speed",
                           ["no unit", "did you mean '50 km/h'"]),
    "speed not a number": (4, '"50 km/h"', "fast", "sections[0].final_speed",
                           ["cannot read speed", "'90 km/h'"]),
    "misspelt key": (5, "radius: 385", "radious: 385", "sections[1].radious",
                     ["unknown key", "did you mean 'radius'"]),
    "radius on a straight": (4, "length: 100, ", "length: 100, radius: 50, ",
                             "sections[0].radius", ["a straight has no radius", "only a curve"]),
    "duplicate label": (7, "label: S4", "label: S1", "sections[3].label",
                        ["already used by sections[0]"]),
    "never covered": (4, 'final_speed: "50 km/h"', 'final_speed: "0 km/h"',
                      "sections[0].final_speed", ["starts and ends at rest"]),
    "negative transition": (2, "20.0", "-1", "transition_length", ["clothoid length [m]"]),
    # S1 holds what it can of the clothoid into S2 (100 m), S2 the rest and all of the one
    # towards the lane change, which takes none: 300 + 400 m in 300 m
    "transition too long": (2, "20.0", "400", "sections[1].length",
                            ["shorter than the clothoid transitions laid into it (700 m)",
                             "transition_length <= 200"], 5),
    "length as text": (4, "length: 100", "length: 100 m", "sections[0].length",
                       ["got '100 m'", "a length [m] > 0"]),
}


@pytest.mark.parametrize("case", list(BAD))
def test_bad_input_names_file_key_line_and_expectation(tmp_path, case):
    line, old, new, key, fragments, *at = BAD[case]
    path = write(tmp_path, GOOD, line, old, new)
    with pytest.raises(InputError) as info:
        load_track(path)
    err, message = info.value, str(info.value)
    line = at[0] if at else line
    assert (err.file, err.key, err.line) == (str(path), key, line)
    assert message.startswith(f"{path}:{line}: key '{key}': ")
    assert err.expected
    for fragment in fragments:
        assert fragment in message, (fragment, message)


@pytest.mark.parametrize(("old", "new", "key", "line", "fragment"), [
    ("name: test track\n", "", "name", 1, "missing"),
    ("name: test track", "name: 12", "name", 1, "a track name"),
    ("  - {label: S1", "  - [S1", None, 4, "not valid YAML"),
])
def test_bad_track_level_input(tmp_path, old, new, key, line, fragment):
    path = write(tmp_path, GOOD.replace(old, new, 1))
    with pytest.raises(InputError) as info:
        load_track(path)
    assert (info.value.key, info.value.line) == (key, line)
    assert str(path) in str(info.value) and fragment in str(info.value)


def test_empty_section_list(tmp_path):
    path = write(tmp_path, "name: empty\nsections: []\n")
    with pytest.raises(InputError, match=r"track.yaml:2: key 'sections'.*non-empty list"):
        load_track(path)


def test_missing_file(tmp_path):
    with pytest.raises(InputError, match="file not found"):
        load_track(tmp_path / "nowhere.yaml")


def test_tracks_built_in_code_are_checked_too():
    with pytest.raises(InputError, match=r"key 'sections\[0\].radius'.*5 m <= radius"):
        Track("t", [Section("A", "curve", 100.0, 10.0, 10.0, radius=-5.0, direction=1)])
    with pytest.raises(InputError, match=r"key 'sections\[1\].initial_speed'"):
        Track("t", [Section("A", "straight", 100.0, 10.0, 12.0),
                    Section("B", "straight", 100.0, 10.0, 10.0)])
    with pytest.raises(InputError, match=r"key 'transition_length'"):
        Track("t", [Section("A", "straight", 100.0, 10.0, 12.0)], transition_length=np.nan)
