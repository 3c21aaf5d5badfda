"""What the tool knows, for people: every registry slot and every declared parameter.

``parrt list`` prints the registries; ``docs/parameters.md`` is :func:`parameter_reference`'s
output (``python -m scenarios.catalogue > docs/parameters.md``), and a test keeps it current.
"""

from __future__ import annotations

from collections.abc import Iterable

from parrt.parameters import PARAMETERS as TYRE_PARAMETERS
from parrt.parameters import TABLE1_SYMBOLS
from toolbox.parameter import Parameter


def registries() -> dict[str, object]:
    """Every registry slot of physics and of the orchestration, by the YAML key that picks it."""
    from diagnose.wear_hypotheses import WEAR_HYPOTHESES
    from parrt.footprint import FOOTPRINT_MODELS
    from parrt.friction import FRICTION_LAWS
    from parrt.wear import WEAR_LAWS
    from scenarios.contacts import CONTACT
    from scenarios.run_modes import COUPLING
    from tracks.sections import SECTION_KINDS
    from vehicle.effects import EFFECTS
    from wearmaps.mileage import PROFILE_FEEDBACK

    return {
        "tyre file, friction.model": FRICTION_LAWS,
        "tyre file, wear.model": WEAR_LAWS,
        "tyre file, footprint.model": FOOTPRINT_MODELS,
        "run scenario, coupling": COUPLING,
        "run scenario, contact": CONTACT,
        "run scenario, mileage.profile_feedback": PROFILE_FEEDBACK,
        "track file, sections[].kind": SECTION_KINDS,
        "parrt diagnose --effects (effects beyond the nominal car)": EFFECTS,
        "parrt diagnose --effects, wear measurements (wear hypotheses)": WEAR_HYPOTHESES,
    }


def first_sentence(text: str | None) -> str:
    """The first sentence of a docstring, on one line."""
    words = " ".join((text or "").split())
    end = words.find(". ")
    return words if end < 0 else words[:end + 1]


def entry_parameters(entry: object) -> tuple[Parameter, ...]:
    """The parameters an entry declares (laws and footprint models), else none."""
    return tuple(getattr(entry, "parameters", ()) or ())


def _bounds(parameter: Parameter) -> str:
    return f"{parameter.lower:g} … {parameter.upper:g}"


def _table(parameters: Iterable[Parameter], *, table1: bool = False) -> list[str]:
    lines = ["| symbol | unit | bounds | description | source |", "|---|---|---|---|---|"]
    for parameter in parameters:
        mark = " (Table 1)" if table1 and parameter.name in TABLE1_SYMBOLS else ""
        text = parameter.description.replace("|", "/")
        lines.append(f"| `{parameter.name}`{mark} | `{parameter.unit}` | {_bounds(parameter)} "
                     f"| {text} | {parameter.source.replace('|', '/')} |")
    return lines


def parameter_reference() -> str:
    """Markdown page of every declared parameter, built from the declarations."""
    from parrt.parameters import GROUPS as TYRE_GROUPS
    from vehicle.driver import DRIVER_PARAMETERS, SIMULATION_PARAMETERS
    from vehicle.parameters import GROUPS as VEHICLE_GROUPS

    out = ["# Parameter reference", "",
           "Generated from the parameter declarations by `python -m scenarios.catalogue > "
           "docs/parameters.md`; `tests/integration/test_catalogue.py` fails when it is out "
           "of date. Every parameter below must be given in its file (no silent defaults) "
           "and lie within its bounds; units are UDUNITS strings of SI units.", "",
           "## Tyre file (`scenarios/tyres/*.yaml`)", "",
           "The 20 parameters of Table 1 of seed 002 are marked; sweeps name them by these "
           "symbols.", ""]
    for group in TYRE_GROUPS:
        out += [f"### `{group}:`", ""]
        out += _table((p for p in TYRE_PARAMETERS.values() if p.group == group), table1=True)
        out.append("")
    for slot, registry in registries().items():
        if not slot.startswith("tyre file"):
            continue
        section = slot.split(", ")[1].split(".")[0]
        out += [f"### `{section}:` models", ""]
        for name, entry in registry.items():
            out += [f"**`{name}`**: {first_sentence(entry.__doc__)}", ""]
            parameters = entry_parameters(entry)
            if parameters:
                out += [*_table(parameters), ""]
    out += ["## Vehicle file (`scenarios/vehicles/*.yaml`)", ""]
    for group, parameters in VEHICLE_GROUPS.items():
        out += [f"### `{group}:`", "", *_table(parameters), ""]
    out += ["## Drive scenario, `driver:` and `simulation:`", "",
            "### `driver:`", "", *_table(DRIVER_PARAMETERS), "",
            "### `simulation:`", "", *_table(SIMULATION_PARAMETERS), ""]
    from diagnose.calibration import CALIBRATED
    from vehicle.effects import EFFECTS

    out += ["## Diagnosis (`parrt diagnose`, docs/diagnose.md)", "",
            "### Calibration factors (on the nominal vehicle file and tyre table)", "",
            *_table(CALIBRATED), "", "### Effects beyond the nominal car", ""]
    for name, effect in EFFECTS.items():
        out += [f"**`{name}`**: {effect.physics} Source: {effect.source}.", ""]
        if effect.parameters:
            out += [*_table(effect.parameters), ""]
    from diagnose.wear import RELATIVE_NOISE, WEIGHING_RESOLUTION
    from diagnose.wear_hypotheses import WEAR_HYPOTHESES

    out += ["### Wear measurements: noise", "", *_table((RELATIVE_NOISE, WEIGHING_RESOLUTION)),
            "", "### Wear measurements: hypotheses", "",
            "Each is fitted jointly with the abrasion factor, a factor on the wear law's "
            "coefficient (0.01 … 100).", ""]
    for name, hypothesis in WEAR_HYPOTHESES.items():
        out += [f"**`{name}`**: {hypothesis.physics} Source: {hypothesis.source}.", ""]
        if hypothesis.parameters:
            out += [*_table(hypothesis.parameters), ""]
    return "\n".join(out)


def registry_rows() -> list[tuple[str, str, str, str]]:
    """``(slot, name, physics, parameters)`` for every registry entry, for ``parrt list``."""
    rows = []
    for slot, registry in registries().items():
        for name, entry in registry.items():
            names = ", ".join(p.name for p in entry_parameters(entry))
            rows.append((slot, name, first_sentence(entry.__doc__), names))
    return rows


if __name__ == "__main__":
    print(parameter_reference(), end="")
