"""Reading grouped parameter mappings (vehicle, driver, simulation) against declarations.

Unknown keys are errors with the nearest valid name; every declared parameter must be given
(no silent defaults); each value must be a number within its declared bounds.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from toolbox.inputs import as_float, check_keys, key_line, require_mapping
from toolbox.parameter import Parameter


def read_group(data: Mapping[str, Any], declared: Sequence[Parameter], *,
               file: str | Path | None, section: str) -> dict[str, float]:
    """Validate one flat mapping of ``name: value`` against ``declared``.

    Parameters
    ----------
    data
        The mapping as read from YAML (ruamel keeps line numbers).
    declared
        The parameters this mapping must hold, all of them.
    file
        File name for error messages.
    section
        Dotted prefix of the keys in messages (``"suspension."``).

    Returns
    -------
    dict
        Values [SI] by parameter name.
    """
    names = [p.name for p in declared]
    require_mapping(data, file=file, key=section.rstrip(".") or "(top level)", line=None)
    check_keys(data, names, file=file, section=section, required=names)
    values = {}
    for parameter in declared:
        line = key_line(data, parameter.name)
        key = section + parameter.name
        value = as_float(data[parameter.name], file=file, key=key, line=line)
        values[parameter.name] = parameter.check(value, file=file, key=key, line=line)
    return values


def read_groups(data: Mapping[str, Any], groups: Mapping[str, Sequence[Parameter]], *,
                file: str | Path | None, extra: Sequence[str] = (), prefix: str = ""
                ) -> dict[str, float]:
    """Validate a mapping of groups (``{group: {name: value}}``) plus text keys ``extra``."""
    require_mapping(data, file=file, key=prefix.rstrip(".") or "(top level)", line=None)
    check_keys(data, (*groups, *extra), file=file, section=prefix, required=tuple(groups))
    values: dict[str, float] = {}
    for group, declared in groups.items():
        section = require_mapping(data[group], file=file, key=prefix + group,
                                  line=key_line(data, group))
        values.update(read_group(section, declared, file=file, section=f"{prefix}{group}."))
    return values
