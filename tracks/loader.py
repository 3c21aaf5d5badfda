"""Track files (YAML) to :class:`~tracks.track.Track`, with errors naming file, key and line.

Format (see ``docs/tracks.md``)::

    name: ideal track
    transition_length: 20.0        # m, optional (default 20 m)
    sections:
      - {label: S1, kind: straight, length: 100, initial_speed: "0 km/h", final_speed: "50 km/h"}
      - {label: S2, kind: curve, length: 300, radius: 385, direction: left, ...}
      - {label: S6, kind: double_lane_change, length: 150, lateral_shift: 5.0, ...}

Lengths, radii and shifts are numbers in metres; speeds are numbers in m/s or strings with a unit.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from toolbox.inputs import (
    InputError,
    check_keys,
    closest,
    key_line,
    load_yaml,
    mapping_line,
    require_mapping,
)
from tracks.sections import SECTION_KINDS, Section
from tracks.track import DEFAULT_TRANSITION_LENGTH, Track, track_problems
from tracks.units import parse_speed

TRACK_KEYS = ("name", "transition_length", "sections")
COMMON_KEYS = ("label", "kind", "length", "initial_speed", "final_speed")
DIRECTIONS = {"left": 1, "right": -1}


def _number(value: Any, *, file: str | Path | None, key: str, line: int | None,
            expected: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise InputError(f"got {value!r}", file=file, key=key, line=line, expected=expected)
    return float(value)


def _value(kind: str, value: Any, *, file: str | Path | None, key: str, line: int | None,
           expected: str) -> float:
    """Parse an extra key of a section kind by its declared type."""
    if kind == "direction":
        if not isinstance(value, str) or value not in DIRECTIONS:
            raise InputError(f"got {value!r}", file=file, key=key, line=line, expected=expected,
                             suggestions=closest(str(value), DIRECTIONS))
        return DIRECTIONS[value]
    number = _number(value, file=file, key=key, line=line, expected=expected)
    if kind == "length" and number <= 0.0:
        raise InputError(f"got {value!r}", file=file, key=key, line=line, expected=expected)
    return number


def _section(raw: Any, index: int, *, file: str | Path | None, line: int | None) -> Section:
    prefix = f"sections[{index}]."
    raw = require_mapping(raw, file=file, key=f"sections[{index}]", line=line)
    if "kind" not in raw:
        raise InputError("missing", file=file, key=prefix + "kind", line=mapping_line(raw),
                         expected="one of " + ", ".join(SECTION_KINDS.names()))
    kind_name = raw["kind"]
    kind = SECTION_KINDS.get(str(kind_name), file=file, key=prefix + "kind",
                             line=key_line(raw, "kind"))
    allowed = (*COMMON_KEYS, *kind.keys)
    for key in raw:
        # A key of another kind (a radius on a straight) is a mix-up, not a typo: say so.
        owners = [name for name in SECTION_KINDS if key in SECTION_KINDS.get(name).keys]
        if key not in allowed and owners:
            raise InputError(f"a {kind_name} has no {key} (only a {' or '.join(owners)} has)",
                             file=file, key=prefix + str(key), line=key_line(raw, key),
                             expected="one of " + ", ".join(allowed))
    check_keys(raw, allowed, file=file, section=prefix)
    for key, expected in (("label", "a label such as 'S1'"), ("length", "a length [m] > 0"),
                          ("initial_speed", "a speed such as '50 km/h'"),
                          ("final_speed", "a speed such as '50 km/h'"),
                          *((k, spec.expected) for k, spec in kind.keys.items())):
        if key not in raw:
            raise InputError(f"missing (a {kind_name} needs it)", file=file, key=prefix + key,
                             line=mapping_line(raw), expected=expected)
    label = raw["label"]
    if not isinstance(label, str) or not label.strip():
        raise InputError(f"got {label!r}", file=file, key=prefix + "label",
                         line=key_line(raw, "label"), expected="a label such as 'S1'")
    length = _number(raw["length"], file=file, key=prefix + "length",
                     line=key_line(raw, "length"), expected="a length [m] > 0")
    speeds = [parse_speed(raw[key], file=file, key=prefix + key, line=key_line(raw, key))
              for key in ("initial_speed", "final_speed")]
    extras = {key: _value(spec.type, raw[key], file=file, key=prefix + key,
                          line=key_line(raw, key), expected=spec.expected)
              for key, spec in kind.keys.items()}
    return Section(label=label, kind=str(kind_name), length=length, initial_speed=speeds[0],
                   final_speed=speeds[1], **kind.build(extras))


def track_from_dict(data: Any, *, file: str | Path | None = None) -> Track:
    """Build and validate a :class:`Track` from a mapping (a loaded track file or ``to_dict``).

    Parameters
    ----------
    data
        Mapping with ``name``, optional ``transition_length`` [m] and ``sections``.
    file
        Where ``data`` was read, for error messages.

    Raises
    ------
    InputError
        Naming the file, the key (``sections[3].radius``), its line and what was expected.
    """
    data = require_mapping(data, file=file, key="track", line=mapping_line(data))
    check_keys(data, TRACK_KEYS, file=file, section="", required=("name", "sections"))
    name = data["name"]
    if not isinstance(name, str) or not name.strip():
        raise InputError(f"got {name!r}", file=file, key="name", line=key_line(data, "name"),
                         expected="a track name")
    transition = _number(data.get("transition_length", DEFAULT_TRANSITION_LENGTH), file=file,
                         key="transition_length", line=key_line(data, "transition_length"),
                         expected="a clothoid length [m] > 0")
    raw_sections = data["sections"]
    if not isinstance(raw_sections, Sequence) or isinstance(raw_sections, str | bytes) \
            or not raw_sections:
        raise InputError(f"got {raw_sections!r}", file=file, key="sections",
                         line=key_line(data, "sections"), expected="a non-empty list of sections")
    lc = getattr(raw_sections, "lc", None)
    sections = tuple(
        _section(raw, i, file=file, line=lc.item(i)[0] + 1 if lc is not None else None)
        for i, raw in enumerate(raw_sections))
    for index, problem in track_problems(sections, transition):
        if index is None:
            raise InputError(problem.message, file=file, key=problem.key,
                             line=key_line(data, problem.key), expected=problem.expected)
        raw = raw_sections[index]
        line = key_line(raw, problem.key) if problem.key in raw else mapping_line(raw)
        raise InputError(problem.message, file=file, key=f"sections[{index}].{problem.key}",
                         line=line, expected=problem.expected)
    return Track(name=name, sections=sections, transition_length=transition)


def load_track(path: str | Path) -> Track:
    """Read a track file (YAML).

    Parameters
    ----------
    path
        Track file, e.g. ``scenarios/tracks/ideal_track.yaml``.

    Returns
    -------
    Track
        The validated track, in SI units.

    Raises
    ------
    InputError
        When the file is missing, not YAML, or a value cannot be used.
    """
    return track_from_dict(load_yaml(path), file=path)

