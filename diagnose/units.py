"""Units accepted in recordings, one small explicit table per quantity, converted at the edge to SI.

A value ``v`` in unit ``u`` is ``v * factor + offset`` in the quantity's SI unit. Only the units
listed are accepted: an unknown unit is an :class:`toolbox.inputs.InputError` that lists the
accepted ones, never a guess.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from toolbox.inputs import InputError, closest

G0 = 9.80665  # standard gravity [m/s2] (CGPM 1901), the "g" of accelerometers
_MPH = 0.44704  # 1 mile per hour [m/s] (international mile, exact)
_MILE = 1609.344  # [m]
_PSI = 6894.757293168  # 1 lbf/in2 [Pa]

#: Per quantity: its SI unit, then every accepted unit with ``(factor, offset)`` to SI.
UNITS: dict[str, dict[str, tuple[float, float]]] = {
    "time": {"s": (1.0, 0.0), "ms": (1e-3, 0.0), "us": (1e-6, 0.0), "min": (60.0, 0.0),
             "h": (3600.0, 0.0)},
    "length": {"m": (1.0, 0.0), "mm": (1e-3, 0.0), "cm": (1e-2, 0.0), "km": (1e3, 0.0),
               "mi": (_MILE, 0.0)},
    "speed": {"m/s": (1.0, 0.0), "m s-1": (1.0, 0.0), "km/h": (1 / 3.6, 0.0),
              "km h-1": (1 / 3.6, 0.0), "mph": (_MPH, 0.0)},
    "acceleration": {"m/s2": (1.0, 0.0), "m/s^2": (1.0, 0.0), "m s-2": (1.0, 0.0),
                     "m/s²": (1.0, 0.0), "g": (G0, 0.0)},
    "angle": {"rad": (1.0, 0.0), "deg": (np.pi / 180, 0.0), "degree": (np.pi / 180, 0.0),
              "degrees": (np.pi / 180, 0.0), "°": (np.pi / 180, 0.0)},
    "angular_velocity": {"rad/s": (1.0, 0.0), "rad s-1": (1.0, 0.0),
                         "deg/s": (np.pi / 180, 0.0), "°/s": (np.pi / 180, 0.0),
                         "degree s-1": (np.pi / 180, 0.0),
                         "rpm": (2 * np.pi / 60, 0.0)},
    "latitude": {"degrees_north": (1.0, 0.0), "deg": (1.0, 0.0)},
    "longitude": {"degrees_east": (1.0, 0.0), "deg": (1.0, 0.0)},
    "force": {"N": (1.0, 0.0), "kN": (1e3, 0.0), "daN": (10.0, 0.0)},
    "moment": {"N m": (1.0, 0.0), "N*m": (1.0, 0.0), "Nm": (1.0, 0.0), "kN m": (1e3, 0.0)},
    "pressure": {"Pa": (1.0, 0.0), "kPa": (1e3, 0.0), "MPa": (1e6, 0.0), "bar": (1e5, 0.0),
                 "mbar": (1e2, 0.0), "psi": (_PSI, 0.0)},
    "temperature": {"K": (1.0, 0.0), "degC": (1.0, 273.15), "°C": (1.0, 273.15),
                    "degF": (5 / 9, 273.15 - 32 * 5 / 9)},
    "fraction": {"1": (1.0, 0.0), "%": (1e-2, 0.0)},
    "mass": {"kg": (1.0, 0.0), "g": (1e-3, 0.0), "mg": (1e-6, 0.0)},
    "mass_per_length": {"kg/m": (1.0, 0.0), "kg m-1": (1.0, 0.0), "g/km": (1e-6, 0.0),
                        "mg/km": (1e-9, 0.0)},
}

#: The SI unit each quantity is held in (the first of its table).
SI_UNIT: dict[str, str] = {quantity: next(iter(table)) for quantity, table in UNITS.items()}

# "seconds since 2024-05-01 10:00:00" (CF time with a reference) counts seconds like "s"
_SINCE = re.compile(r"^\s*(seconds?|s|milliseconds?|ms|minutes?|min|hours?|h)\s+since\s+.+$")
_SINCE_UNIT = {"second": "s", "seconds": "s", "s": "s", "millisecond": "ms",
               "milliseconds": "ms", "ms": "ms", "minute": "min", "minutes": "min",
               "min": "min", "hour": "h", "hours": "h", "h": "h"}


def to_si(values: np.ndarray, unit: object, quantity: str, *, file: str | Path | None,
          channel: str, column: str | None = None, key: str | None = None,
          line: int | None = None) -> np.ndarray:
    """Convert ``values`` given in ``unit`` to the SI unit of ``quantity``.

    Parameters
    ----------
    values
        Numbers in ``unit``.
    unit
        The unit as written in the file or the column map; a missing unit is an error.
    quantity
        Key of :data:`UNITS` (``"speed"``, ``"force"``, ...).
    file, channel, column, key, line
        Where the unit was read, for the error message.

    Returns
    -------
    numpy.ndarray
        The values in :data:`SI_UNIT` of ``quantity`` (float64).

    Raises
    ------
    InputError
        When the unit is missing or not accepted for the quantity.
    """
    table = UNITS[quantity]
    where = f"channel '{channel}'" + (f" (column '{column}')" if column else "")
    expected = f"a {quantity.replace('_', ' ')} unit, one of " + ", ".join(table)
    if unit is None or (isinstance(unit, str) and not unit.strip()):
        raise InputError(f"{where} has no unit", file=file, key=key, line=line,
                         expected=expected)
    text = str(unit).strip()
    if quantity == "time" and (match := _SINCE.match(text)):
        text = _SINCE_UNIT[match.group(1)]
    if text not in table:
        raise InputError(f"{where}: unit '{text}' is not accepted", file=file, key=key,
                         line=line, expected=expected, suggestions=closest(text, table))
    factor, offset = table[text]
    return np.asarray(values, dtype=float) * factor + offset
