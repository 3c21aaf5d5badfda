"""Speeds written with units in track files, parsed at the edge into SI [m/s].

A speed is either a plain number, read as m/s, or a string ``"<number> <unit>"`` with one of the
units of :data:`SPEED_UNITS` (``"90 km/h"``, ``"25 m/s"``). Everything past this module is SI.
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Any

from toolbox.inputs import InputError, closest

#: Accepted speed units and their factor to m/s (UDUNITS spellings too, as in output attributes).
SPEED_UNITS: dict[str, float] = {
    "m/s": 1.0,
    "m s-1": 1.0,
    "km/h": 1.0 / 3.6,
    "km h-1": 1.0 / 3.6,
}

_SPEED = re.compile(r"^\s*([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)\s*(.*?)\s*$")
_EXPECTED = "a number [m/s] or a string with a unit such as '90 km/h' or '25 m/s'"


def parse_speed(value: Any, *, file: str | Path | None = None, key: str | None = None,
                line: int | None = None) -> float:
    """Convert a speed from a track file to m/s.

    Parameters
    ----------
    value
        A number [m/s] or a string such as ``"90 km/h"``.
    file, key, line
        Where the value was read, for the error message.

    Returns
    -------
    float
        The speed [m/s]. Its sign is kept: range checks belong to the caller.

    Raises
    ------
    InputError
        When ``value`` is neither a finite number nor a string with a known unit.
    """
    if isinstance(value, bool):
        raise InputError(f"got {value!r}", file=file, key=key, line=line, expected=_EXPECTED)
    if isinstance(value, int | float):
        try:
            speed = float(value)
        except OverflowError:  # an integer beyond any float
            speed = math.inf
    elif isinstance(value, str):
        match = _SPEED.match(value)
        if match is None:
            raise InputError(f"cannot read speed {value!r}", file=file, key=key, line=line,
                             expected=_EXPECTED)
        number, unit = match.groups()
        if not unit:
            # A quoted bare number is ambiguous (km/h was perhaps meant): ask for the unit.
            raise InputError(f"speed {value!r} has no unit", file=file, key=key, line=line,
                             expected=_EXPECTED,
                             suggestions=[f"{number} km/h", f"{number} m/s"])
        if unit not in SPEED_UNITS:
            raise InputError(f"unknown speed unit {unit!r}", file=file, key=key, line=line,
                             expected="one of " + ", ".join(SPEED_UNITS),
                             suggestions=closest(unit, SPEED_UNITS))
        speed = float(number) * SPEED_UNITS[unit]
    else:
        raise InputError(f"got {type(value).__name__} {value!r}", file=file, key=key, line=line,
                         expected=_EXPECTED)
    if not math.isfinite(speed):
        raise InputError(f"got {value!r}", file=file, key=key, line=line,
                         expected="a finite speed")
    return speed


def format_speed(speed: float) -> str:
    """A speed [m/s] as ``"25 m/s (90 km/h)"`` for messages."""
    return f"{speed:.6g} m/s ({speed * 3.6:.6g} km/h)"
