"""The declaration of one physical parameter: symbol, unit, bounds, description and source.

Tyre, law, vehicle, driver and simulation parameters are all declared with :class:`Parameter`
and checked by it against their bounds.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from toolbox.inputs import InputError


@dataclass(frozen=True)
class Parameter:
    """Declaration of one physical parameter.

    Parameters
    ----------
    name
        Symbol used in YAML, sweeps and tables.
    unit
        UDUNITS string (``"N m-1"``, ``"kg m-3"``, ``"1"`` for dimensionless).
    lower, upper
        Inclusive validity bounds.
    description
        What the parameter is, in one line.
    source
        Where the symbol and its meaning come from.
    group
        Section of the tyre file the parameter belongs to.
    """

    name: str
    unit: str
    lower: float
    upper: float
    description: str
    source: str
    group: str = ""

    def check(self, value: float, *, file: str | Path | None = None, key: str | None = None,
              line: int | None = None) -> float:
        """Return ``value`` or raise naming the parameter and its bounds.

        Parameters
        ----------
        value : float
            The value, in the parameter's unit.
        file : str or pathlib.Path or None
            The file the value was read from, for the message.
        key : str or None
            The key it was read under, for the message; default the parameter's name.
        line : int or None
            The key's line in the file (1-based), for the message.
        """
        if not (self.lower <= value <= self.upper):
            unit = "" if self.unit == "1" else f" {self.unit}"
            raise InputError(
                f"{self.name} = {value:g}{unit} is outside its bounds",
                file=file, key=key or self.name, line=line,
                expected=f"{self.lower:g} <= {self.name} <= {self.upper:g}{unit}")
        return value
