"""Tyre parameters: each declared once with unit, bounds, description and source.

A tyre parameter set is a YAML file validated against these declarations: unknown keys are
errors with the nearest valid name, every declared parameter must be given (no silent defaults),
and every value must lie within its bounds. The 20 parameters of Table 1 of Braghin et al. (2006)
(seed ``002``) keep the paper's symbols (``K_sy``, ``R_rt``, ``EJ``, ``rho``, ``E_prime``,
``tan_delta``...), so sweeps and tables speak the paper's language.

Swappable physics (friction law, wear law, footprint model) are chosen by name in their own YAML
sections; each registry entry declares its own parameters with the same
:class:`toolbox.parameter.Parameter` type.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from parrt.sources import PAPER_002
from toolbox.inputs import (
    InputError,
    as_float,
    check_keys,
    key_line,
    load_yaml,
    mapping_line,
    read_text,
    require_mapping,
)
from toolbox.parameter import Parameter


def mapping_digest(data: Mapping[str, Any]) -> str:
    """Stable hash of a nested mapping of parameter values (:meth:`TyreParameters.to_dict`).

    Parameters
    ----------
    data : Mapping
        Names to values or to further such mappings.
    """
    text = json.dumps(data, sort_keys=True, default=float)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _p(group: str, name: str, unit: str, lower: float, upper: float, description: str,
       source: str = PAPER_002 + ", Table 1") -> Parameter:
    return Parameter(name, unit, lower, upper, description, source, group)


_TABLE1 = "Table 1 of seed 002"
_RR = "rigid-ring tyre models (Zegelaar 1998; Maurice 2000); extends Table 1 of seed 002"

#: The 20 structural and compound parameters of Table 1 of seed 002, in the paper's order.
TABLE1_SYMBOLS: tuple[str, ...] = (
    "K_sy", "K_sx", "K_sc", "K_st", "K_rz", "K_rx", "K_rc", "K_rt",
    "R_sy", "R_sx", "R_sc", "R_st", "R_rz", "R_rx", "R_rc", "R_rt",
    "EJ", "rho", "E_prime", "tan_delta",
)

_DECLARED: list[Parameter] = [
    # --- structure: hub-belt (sidewall) and belt-plate (residual) elements, Table 1 of 002
    _p("structure", "K_sy", "N m-1", 1e3, 1e8, "hub-belt lateral stiffness"),
    _p("structure", "K_sx", "N m-1", 1e3, 1e8, "hub-belt longitudinal stiffness"),
    _p("structure", "K_sc", "N m rad-1", 1e2, 1e7, "hub-belt camber (roll about x) stiffness"),
    _p("structure", "K_st", "N m rad-1", 1e2, 1e7,
       "hub-belt torsion stiffness (rotation about the spin axis)"),
    _p("structure", "K_rz", "N m-1", 1e3, 1e8,
       "vertical residual stiffness: secant stiffness of the footprint at the reference load"),
    _p("structure", "K_rx", "N m-1", 1e3, 1e9,
       "lateral residual stiffness belt-plate; also used for the longitudinal direction"),
    _p("structure", "K_rc", "N m rad-1", 1e2, 1e8,
       "camber residual stiffness: local belt roll that flattens a tilted footprint"),
    _p("structure", "K_rt", "N m rad-1", 1e1, 1e7, "yaw residual stiffness belt-plate"),
    _p("structure", "R_sy", "N s m-1", 0.0, 1e5, "hub-belt lateral damping"),
    _p("structure", "R_sx", "N s m-1", 0.0, 1e5, "hub-belt longitudinal damping"),
    _p("structure", "R_sc", "N m s rad-1", 0.0, 1e4, "hub-belt camber damping"),
    _p("structure", "R_st", "N m s rad-1", 0.0, 1e4, "hub-belt torsion damping"),
    _p("structure", "R_rz", "N s m-1", 0.0, 1e5, "vertical residual damping"),
    _p("structure", "R_rx", "N s m-1", 0.0, 1e5, "lateral (and longitudinal) residual damping"),
    _p("structure", "R_rc", "N m s rad-1", 0.0, 1e4, "camber residual damping"),
    _p("structure", "R_rt", "N m s rad-1", 0.0, 1e4, "yaw residual damping"),
    _p("structure", "EJ", "N m2", 1e-2, 1e4,
       "equivalent beam bending stiffness of the belt: smooths the longitudinal pressure"),
    # --- structure beyond Table 1: the DOFs a 6-DOF ring needs that the table does not name
    _p("structure", "K_sz", "N m-1", 1e4, 1e9, "hub-belt vertical (sidewall) stiffness", _RR),
    _p("structure", "R_sz", "N s m-1", 0.0, 1e5, "hub-belt vertical damping", _RR),
    _p("structure", "K_sw", "N m rad-1", 1e1, 1e7, "hub-belt yaw stiffness", _RR),
    _p("structure", "R_sw", "N m s rad-1", 0.0, 1e4, "hub-belt yaw damping", _RR),
    _p("structure", "ring_mass", "kg", 0.1, 100.0, "mass of the belt ring", _RR),
    _p("structure", "ring_spin_inertia", "kg m2", 1e-3, 50.0,
       "belt-ring moment of inertia about the spin axis", _RR),
    _p("structure", "ring_tilt_inertia", "kg m2", 1e-3, 50.0,
       "belt-ring moment of inertia about a diameter (camber and yaw)", _RR),
    _p("structure", "plate_mass", "kg", 1e-3, 10.0, "mass of the contact plate", _RR),
    _p("structure", "plate_yaw_inertia", "kg m2", 1e-6, 1.0,
       "contact plate moment of inertia about the road normal", _RR),
    _p("structure", "camber_reduction", "1", 0.0, 0.95,
       "share of the camber spin Omega sin(gamma) kept from the tread by the belt's in-plane "
       "stiffness (camber reduction factor epsilon_gamma)",
       "Pacejka (2012), Tire and Vehicle Dynamics, 3rd ed., section 4.3.3 (spin slip "
       "phi = -(psi_dot - (1 - epsilon_gamma) Omega sin gamma) / V; MF-Tyre PECP1)"),
    _p("structure", "load_exponent", "1", 0.0, 2.0,
       "residual stiffness and damping scale as (Fz/reference_load)**load_exponent",
       "assumption: residual belt stiffness grows with contact length"),
    _p("structure", "pressure_exponent", "1", 0.0, 2.0,
       "hub-belt stiffness and damping scale as (p/reference_pressure)**pressure_exponent",
       "assumption: sidewall stiffness of an inflated membrane grows with pressure"),
    # --- compound (Table 1 of 002)
    _p("compound", "rho", "kg m-3", 500.0, 3000.0, "tread compound density"),
    _p("compound", "E_prime", "Pa", 1e5, 1e9,
       "tread compound storage modulus at the linearisation temperature and frequency"),
    _p("compound", "tan_delta", "1", 0.0, 2.0, "tread compound loss factor"),
    _p("compound", "linearisation_frequency", "Hz", 1.0, 1e4,
       "frequency at which tread damping is linearised (100 Hz in seed 002)",
       PAPER_002 + ", section 2.2"),
    # --- geometry
    _p("geometry", "unloaded_radius", "m", 0.15, 1.0, "unloaded outer radius of the tread",
       "ETRTO 195/65 R15 nominal dimensions"),
    _p("geometry", "tread_width", "m", 0.05, 0.5, "width of the rolling (tread) surface",
       "ETRTO 195/65 R15 nominal dimensions"),
    _p("geometry", "crown_radius", "m", 0.05, 100.0,
       "transverse radius of the tread crown (larger is flatter)", "tyre drawings"),
    _p("geometry", "tread_depth", "m", 1e-3, 0.03, "height of the tread elements when new",
       "EU tyre labelling practice"),
    _p("geometry", "land_ratio", "1", 0.2, 1.0,
       "fraction of the tread surface that is rubber (not groove)", "tread pattern"),
    _p("geometry", "block_length", "m", 2e-3, 0.1,
       "circumferential length of a tread block, for the block bending compliance",
       "tread pattern"),
    _p("geometry", "neighbour_coupling", "1", 0.0, 2.0,
       "stiffness coupling a brush to each neighbour, as a fraction of its own shear stiffness, "
       "on the grid of coupling_pitch and coupling_rows (on another it scales with the square "
       "of the pitch ratio around and of the row-count ratio across: parrt.grid.coupling_ratios)",
       "undertread shear between tread blocks"),
    _p("geometry", "coupling_pitch", "m", 5e-4, 0.05,
       "circumferential pitch of the grid on which neighbour_coupling is given",
       "the grid neighbour_coupling was set on (docs/tyre.md, Brush grid)"),
    _p("geometry", "coupling_rows", "1", 1, 200,
       "lateral rows of the grid on which neighbour_coupling is given",
       "the grid neighbour_coupling was set on (docs/tyre.md, Brush grid)"),
    # --- operating condition that belongs to the tyre file
    _p("operating", "inflation_pressure", "Pa", 5e4, 6e5, "cold inflation pressure",
       "vehicle placard"),
    _p("operating", "reference_pressure", "Pa", 5e4, 6e5,
       "inflation pressure at which the structural parameters were identified", _TABLE1),
    _p("operating", "reference_load", "N", 100.0, 5e4,
       "vertical load at which the structural parameters were identified", _TABLE1),
    # --- grid of the brush contact model
    _p("grid", "circumferential_pitch", "m", 5e-4, 0.05,
       "brush pitch around the circumference (uniform)", PAPER_002 + ", section 2.2"),
    _p("grid", "lateral_rows", "1", 1, 200, "number of brush rows across the tread",
       PAPER_002 + ", section 2.2"),
    _p("grid", "shoulder_refinement", "1", 0.0, 0.95,
       "0 gives uniform rows; towards 1 the rows crowd at the shoulders (cosine spacing)",
       PAPER_002 + ", section 2.2 (non-uniform axial spacing)"),
    _p("grid", "trailing_substeps", "1", 1, 32,
       "sub-steps in which the brushes near the trailing edge are advanced together (1: with "
       "the rest of the patch); 8 converges small-slip wear in the step (not in the grid)",
       "docs/tyre.md, Small slip"),
]

PARAMETERS: dict[str, Parameter] = {p.name: p for p in _DECLARED}
GROUPS: tuple[str, ...] = ("structure", "compound", "geometry", "operating", "grid")
LAW_SECTIONS: tuple[str, ...] = ("friction", "wear", "footprint")
INTEGER_PARAMETERS = frozenset({"lateral_rows", "trailing_substeps", "coupling_rows"})


@dataclass(frozen=True)
class LawChoice:
    """A named registry entry chosen for one slot, with its parameter values [SI]."""

    name: str
    values: Mapping[str, float] = field(default_factory=dict)
    text: Mapping[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class TyreParameters:
    """A validated tyre: core parameters plus the chosen friction, wear and footprint models.

    Build it with :func:`load_tyre` or :meth:`from_dict`; change parameters with :meth:`replace`,
    which validates again.
    """

    name: str
    values: Mapping[str, float]
    friction: LawChoice
    wear: LawChoice
    footprint: LawChoice

    def __getitem__(self, symbol: str) -> float:
        try:
            return self.values[symbol]
        except KeyError:
            from toolbox.inputs import closest

            raise InputError(f"unknown tyre parameter '{symbol}'",
                             suggestions=closest(symbol, self.values)) from None

    def replace(self, **changes: float) -> TyreParameters:
        """Return a copy with core parameters changed; unknown names and bad values raise."""
        for symbol, value in changes.items():
            if symbol not in PARAMETERS:
                from toolbox.inputs import closest

                raise InputError(f"unknown tyre parameter '{symbol}'",
                                 suggestions=closest(symbol, PARAMETERS))
            PARAMETERS[symbol].check(float(value))
        values = dict(self.values)
        values.update({k: float(v) for k, v in changes.items()})
        return TyreParameters(self.name, values, self.friction, self.wear, self.footprint)

    def with_law(self, slot: str, name: str, **values: float) -> TyreParameters:
        """Return a copy with another entry chosen for ``slot`` (friction, wear or footprint)."""
        if slot not in LAW_SECTIONS:
            raise InputError(f"unknown slot '{slot}'", expected=", ".join(LAW_SECTIONS))
        choice = _validate_law(slot, {"model": name, **values}, file=None)
        return TyreParameters(self.name, self.values,
                              *(choice if s == slot else getattr(self, s) for s in LAW_SECTIONS))

    def to_dict(self) -> dict[str, Any]:
        """Plain nested mapping, the inverse of :meth:`from_dict`."""
        out: dict[str, Any] = {"name": self.name}
        for group in GROUPS:
            out[group] = {k: self.values[k] for k, p in PARAMETERS.items() if p.group == group}
        for slot in LAW_SECTIONS:
            choice: LawChoice = getattr(self, slot)
            out[slot] = {"model": choice.name, **dict(choice.values), **dict(choice.text)}
        return out

    def digest(self) -> str:
        """Stable hash of every value: the cache key of tables built from this tyre."""
        return mapping_digest(self.to_dict())

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], *, file: str | Path | None = None
                  ) -> TyreParameters:
        """Validate a nested mapping (as read from YAML) into a tyre."""
        require_mapping(data, file=file, key="(top level)", line=None)
        check_keys(data, ("name", *GROUPS, *LAW_SECTIONS), file=file, section="",
                   required=(*GROUPS, *LAW_SECTIONS))
        values: dict[str, float] = {}
        for group in GROUPS:
            section = require_mapping(data[group], file=file, key=group,
                                      line=key_line(data, group))
            declared = [k for k, p in PARAMETERS.items() if p.group == group]
            check_keys(section, declared, file=file, section=f"{group}.", required=declared)
            for key in declared:
                values[key] = read_parameter(section, key, key, file=file,
                                             name=f"{group}.{key}")
        laws = [_validate_law(slot, require_mapping(data[slot], file=file, key=slot,
                                                    line=key_line(data, slot)), file=file)
                for slot in LAW_SECTIONS]
        name = read_text(data, "name", Path(file).stem if file else "tyre", file=file)
        return cls(name, values, *laws)


def read_parameter(section: Mapping[str, Any], key: str, symbol: str, *,
                   file: str | Path | None, name: str) -> float:
    """``section[key]`` checked as the declared parameter ``symbol``: a number, whole where the
    parameter counts something, within its bounds; errors name ``file``, ``name`` and the line.
    """
    line = key_line(section, key)
    value = as_float(section[key], file=file, key=name, line=line)
    if symbol in INTEGER_PARAMETERS and value != int(value):
        raise InputError(f"got {value:g}", file=file, key=name, line=line,
                         expected="a whole number")
    return PARAMETERS[symbol].check(value, file=file, key=name, line=line)


def law_registry(slot: str):
    """The registry of one slot (imported lazily: the laws import this module)."""
    if slot == "friction":
        from parrt.friction import FRICTION_LAWS

        return FRICTION_LAWS
    if slot == "wear":
        from parrt.wear import WEAR_LAWS

        return WEAR_LAWS
    from parrt.footprint import FOOTPRINT_MODELS

    return FOOTPRINT_MODELS


def _validate_law(slot: str, section: Mapping[str, Any], *, file: str | Path | None
                  ) -> LawChoice:
    registry = law_registry(slot)
    if "model" not in section:
        raise InputError("missing", file=file, key=f"{slot}.model", line=mapping_line(section),
                         expected="one of " + ", ".join(registry.names()))
    entry = registry.get(str(section["model"]), file=str(file) if file else None,
                         key=f"{slot}.model", line=key_line(section, "model"))
    declared = {p.name: p for p in entry.parameters}
    text_keys = tuple(getattr(entry, "text_parameters", ()))
    check_keys(section, ("model", *declared, *text_keys), file=file, section=f"{slot}.",
               required=("model", *declared, *text_keys))
    text = {}
    for key in text_keys:
        value = section[key]
        if not isinstance(value, str):
            raise InputError(f"got {value!r}", file=file, key=f"{slot}.{key}",
                             line=key_line(section, key), expected="a text value")
        if file is not None and key == "file" and not Path(value).is_absolute():
            value = str(Path(file).parent / value)
        text[key] = value
    values = {}
    for key, parameter in declared.items():
        line = key_line(section, key)
        value = as_float(section[key], file=file, key=f"{slot}.{key}", line=line)
        values[key] = parameter.check(value, file=file, key=f"{slot}.{key}", line=line)
    for key, message, expected in entry.relation_problems(values):
        raise InputError(message, file=file, key=f"{slot}.{key}", line=key_line(section, key),
                         expected=expected)
    return LawChoice(str(section["model"]), values, text)


def load_tyre(path: str | Path) -> TyreParameters:
    """Read and validate a tyre parameter file.

    Parameters
    ----------
    path
        YAML file with sections ``structure``, ``compound``, ``geometry``, ``operating``,
        ``grid``, ``friction``, ``wear`` and ``footprint``.

    Raises
    ------
    InputError
        Naming the file, the key, its line and what was expected.
    """
    return TyreParameters.from_dict(load_yaml(path), file=path)
