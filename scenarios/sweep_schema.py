"""The ``sweep:`` section of a run scenario and the cases it asks for.

::

    sweep:
      parameters: table_1            # the 20 parameters of Table 1 of seed 002, or a list of
                                     # dotted paths: tyre.compound.E_prime, vehicle.mass.mass
      factors: [0.75, 1.25]          # one at a time, on the nominal value (default)
      modes: [redrive, fixed_hubs]   # redrive: the paper's chain (rig, car, brush tyre);
                                     # fixed_hubs: the nominal car's hub histories (default both)
      morris: {trajectories: 10, levels: 4}   # optional global screening over the same +-25 %

Every case's values are checked against the parameters' declared bounds when the scenario is
read, so a factor that leaves them is reported before any case runs.
"""

from __future__ import annotations

import hashlib
import io
import json
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ruamel.yaml import YAML

from parrt.parameters import TABLE1_SYMBOLS
from toolbox.inputs import InputError, as_float, check_keys, closest, key_line, load_yaml
from toolbox.parameter import Parameter

SWEEP_KEYS = ("parameters", "factors", "modes", "morris")
MODES = {"redrive": "the virtual tyre re-characterised on the rig, the car re-driven on its "
                    "table, the brush tyre run on the new hub histories (seed 002, section 6)",
         "fixed_hubs": "the virtual brush tyre run on the nominal car's hub histories"}
MORRIS_KEYS = ("trajectories", "levels")


@dataclass(frozen=True)
class Target:
    """One swept parameter: where it lives, its nominal value and its declaration."""

    path: str  # "tyre.compound.E_prime"
    kind: str  # "tyre" or "vehicle": which file holds it
    section: str
    name: str
    nominal: float
    parameter: Parameter

    @property
    def label(self) -> str:
        """The name tables print: the symbol for a tyre parameter, the path otherwise."""
        return self.name if self.kind == "tyre" else self.path


@dataclass(frozen=True)
class Case:
    """One virtual tyre (or car): the changed values, the mode, and where it came from."""

    case_id: str
    mode: str
    changes: tuple[tuple[str, float], ...]  # (path, value)
    parameter: str  # the swept label, "nominal", or "morris"
    factor: float  # the one-at-a-time factor (1 for nominal and Morris points)


@dataclass(frozen=True)
class Sweep:
    """A validated sweep: its scenario's files and the cases to run."""

    scenario: Path
    texts: Mapping[str, str]  # run, drive, vehicle, track, tyre: the files as written
    targets: tuple[Target, ...]
    factors: tuple[float, ...]
    modes: tuple[str, ...]
    morris: Mapping[str, int] | None
    cases: tuple[Case, ...]
    table: Path | None = None  # the car's ready tyre table (fixed_hubs sweeps only)


def _tyre_parameters() -> dict[str, Parameter]:
    from parrt.parameters import PARAMETERS

    return dict(PARAMETERS)


def _target(path: str, files: Mapping[str, Any], *, file: Path, line: int | None) -> Target:
    """Resolve a dotted path (or a Table 1 symbol) against the scenario's files."""
    from vehicle.parameters import GROUPS as VEHICLE_GROUPS

    tyre_parameters = _tyre_parameters()
    if "." not in path and path in tyre_parameters:
        path = f"tyre.{tyre_parameters[path].group}.{path}"
    parts = path.split(".")
    options = [f"tyre.{p.group}.{n}" for n, p in tyre_parameters.items()]
    options += [f"vehicle.{g}.{p.name}" for g, ps in VEHICLE_GROUPS.items() for p in ps]
    if len(parts) != 3 or path not in options:
        raise InputError(f"unknown parameter path {path!r}", file=file, key="sweep.parameters",
                         line=line, expected="a Table 1 symbol or tyre.<group>.<name> / "
                         "vehicle.<group>.<name> (docs/parameters.md)",
                         suggestions=closest(path, [*tyre_parameters, *options]))
    kind, section, name = parts
    declared = tyre_parameters[name] if kind == "tyre" else next(
        p for p in VEHICLE_GROUPS[section] if p.name == name)
    nominal = float(files[kind][section][name])
    return Target(path, kind, section, name, nominal, declared)


def _read_list(section: Mapping, key: str, *, file: Path) -> list:
    value = section[key]
    if not isinstance(value, list) or not value:
        raise InputError(f"got {value!r}", file=file, key=f"sweep.{key}",
                         line=key_line(section, key), expected="a non-empty list")
    return value


def _files(scenario: Path, data: Mapping, modes: list[str]
           ) -> tuple[dict[str, Path], dict[str, Any], Path | None]:
    """The files of the run (paths) and their parsed contents, checked for the sweep, and the
    car's ready table if it drives on one (fixed_hubs only)."""
    from scenarios.pipeline import load_run_scenario

    run = load_run_scenario(scenario)
    drive = run.drive
    table = drive.table_file
    if table is not None and "redrive" in modes:
        raise InputError("the car drives on a given table, which a virtual tyre cannot "
                         "change", file=drive.file, key="tyre_table",
                         expected="tyre: TYRE.yaml, so each virtual tyre is characterised "
                         "(or sweep.modes: [fixed_hubs])")
    brush = run.brush.tyre_file
    if table is None and Path(brush).resolve() != Path(drive.tyre_file).resolve():
        raise InputError(f"the brush tyre {brush} is not the car's tyre {drive.tyre_file}",
                         file=scenario, key="tyre", line=key_line(data, "tyre"),
                         expected="one tyre for the car and the brush model: the sweep "
                         "changes both")
    raw = drive.data
    paths = {"run": scenario, "drive": drive.file, "tyre": Path(brush),
             "vehicle": drive.file.parent / str(raw["vehicle"]),
             "track": drive.file.parent / str(raw["track"])}
    return paths, {kind: load_yaml(path) for kind, path in paths.items()}, table


def load_sweep(scenario: str | Path) -> Sweep:
    """Read a run scenario with a ``sweep:`` section and lay out its cases.

    Raises
    ------
    InputError
        An unknown parameter path (with the closest ones), a factor that drives a parameter
        out of its declared bounds, an empty sweep or a bad key: naming the file, the key and
        its line.
    """
    scenario = Path(scenario)
    data = load_yaml(scenario)
    if "sweep" not in data:
        raise InputError("no sweep section", file=scenario, key="sweep",
                         expected="a `sweep:` section (scenarios/sweep_schema.py)")
    section = data["sweep"]
    line = key_line(data, "sweep")
    if not isinstance(section, Mapping) or not section:
        raise InputError(f"got {section!r}", file=scenario, key="sweep", line=line,
                         expected="a mapping with " + ", ".join(SWEEP_KEYS))
    check_keys(section, SWEEP_KEYS, file=scenario, section="sweep.")
    modes = [str(m) for m in (_read_list(section, "modes", file=scenario)
                              if "modes" in section else list(MODES))]
    for mode in modes:
        if mode not in MODES:
            raise InputError(f"unknown mode {mode!r}", file=scenario, key="sweep.modes",
                             line=key_line(section, "modes"),
                             expected="redrive and/or fixed_hubs",
                             suggestions=closest(mode, MODES))
    paths, files, table = _files(scenario, data, modes)
    names = section.get("parameters", "table_1")
    if names == "table_1":
        names = list(TABLE1_SYMBOLS)
    elif isinstance(names, str):
        names = [names]
    else:
        names = _read_list(section, "parameters", file=scenario)
    parameters_line = key_line(section, "parameters") or line
    targets = []
    for name in names:
        target = _target(str(name), files, file=scenario, line=parameters_line)
        if any(t.path == target.path for t in targets):
            raise InputError(f"{target.path} given twice", file=scenario,
                             key="sweep.parameters", line=parameters_line,
                             expected="each parameter once")
        targets.append(target)
    factors = [as_float(f, file=scenario, key="sweep.factors",
                        line=key_line(section, "factors"))
               for f in (_read_list(section, "factors", file=scenario)
                         if "factors" in section else [0.75, 1.25])]
    if "fixed_hubs" in modes and any(t.kind == "vehicle" for t in targets):
        raise InputError("a vehicle parameter in fixed_hubs mode, where the car is not driven "
                         "anew", file=scenario, key="sweep.modes",
                         line=key_line(section, "modes"), expected="modes: [redrive]")
    for target in targets:
        for factor in factors:
            value = target.nominal * factor
            if not factor > 0.0 or not target.parameter.lower <= value <= target.parameter.upper:
                raise InputError(
                    f"{target.path} = {target.nominal:g} x {factor:g} = {value:g} "
                    f"{target.parameter.unit} leaves its bounds", file=scenario,
                    key="sweep.factors", line=key_line(section, "factors") or line,
                    expected=f"factors > 0 keeping {target.parameter.lower:g} <= "
                    f"{target.name} <= {target.parameter.upper:g}")
    morris = _load_morris(section, scenario)
    texts = {kind: path.read_text(encoding="utf-8") for kind, path in paths.items()}
    footprint = files["tyre"].get("footprint", {})
    if "file" in footprint and not Path(str(footprint["file"])).is_absolute():
        # an external pressure map is named relative to the tyre file, which the cases move
        footprint["file"] = str((paths["tyre"].parent / str(footprint["file"])).resolve())
        stream = io.StringIO()
        YAML(typ="rt").dump(files["tyre"], stream)
        texts["tyre"] = stream.getvalue()
    cases = oat_cases(targets, factors, modes)
    if morris is not None:
        cases += morris_cases(targets, morris)
    return Sweep(scenario, texts, tuple(targets), tuple(factors), tuple(modes), morris,
                 tuple(cases), table)


def _load_morris(section: Mapping, file: Path) -> dict[str, int] | None:
    if "morris" not in section:
        return None
    value = section["morris"]
    line = key_line(section, "morris")
    if not isinstance(value, Mapping):
        raise InputError(f"got {value!r}", file=file, key="sweep.morris", line=line,
                         expected="a mapping with trajectories and levels")
    check_keys(value, MORRIS_KEYS, file=file, section="sweep.morris.", required=MORRIS_KEYS)
    out = {}
    for key, low, high in (("trajectories", 2, 1000), ("levels", 2, 20)):
        number = as_float(value[key], file=file, key=f"sweep.morris.{key}",
                          line=key_line(value, key))
        if number != int(number) or not low <= number <= high:
            raise InputError(f"got {number:g}", file=file, key=f"sweep.morris.{key}",
                             line=key_line(value, key),
                             expected=f"a whole number from {low} to {high}")
        out[key] = int(number)
    if out["levels"] % 2:
        raise InputError(f"got {out['levels']}", file=file, key="sweep.morris.levels",
                         line=key_line(value, "levels"),
                         expected="an even number of levels (Morris's design)")
    return out


def oat_cases(targets: list[Target], factors: list[float], modes: list[str]) -> list[Case]:
    """The nominal case and each parameter at each factor, one at a time, per mode."""
    cases = []
    for mode in modes:
        cases.append(Case(f"nominal.{mode}", mode, (), "nominal", 1.0))
        for target in targets:
            if mode == "fixed_hubs" and target.kind != "tyre":
                continue
            for factor in factors:
                cases.append(Case(f"{target.label}.x{factor:g}.{mode}", mode,
                                  ((target.path, target.nominal * factor),), target.label,
                                  factor))
    return cases


def morris_problem(targets: list[Target] | tuple[Target, ...]) -> dict[str, Any]:
    """SALib's problem: every target over +-25 % of its nominal value."""
    return {"num_vars": len(targets), "names": [t.label for t in targets],
            "bounds": [[0.75 * t.nominal, 1.25 * t.nominal] for t in targets]}


def morris_cases(targets: list[Target], settings: Mapping[str, int]) -> list[Case]:
    """Morris's elementary-effect trajectories (SALib), each point a re-driven case."""
    from SALib.sample import morris as morris_sample

    points = morris_sample.sample(morris_problem(targets), N=settings["trajectories"],
                                  num_levels=settings["levels"], seed=0)
    return [Case(f"morris.{index:04d}", "redrive",
                 tuple((t.path, float(v)) for t, v in zip(targets, point, strict=True)),
                 "morris", 1.0) for index, point in enumerate(points)]


def case_files(sweep: Sweep, case: Case) -> dict[str, str]:
    """The YAML texts of a case's run, side by side in one folder: ``run.yaml`` (the brush
    tyre ``brush_tyre.yaml``), ``drive.yaml`` (its car's tyre ``tyre.yaml``), ``vehicle.yaml``,
    ``track.yaml``."""
    yaml = YAML(typ="rt")
    parsed = {kind: yaml.load(text) for kind, text in sweep.texts.items()}
    virtual = {"tyre": parsed["tyre"], "vehicle": parsed["vehicle"]}
    nominal_tyre = yaml.load(sweep.texts["tyre"])
    for path, value in case.changes:
        kind, section, name = path.split(".")
        virtual[kind][section][name] = float(value)
    run, drive = parsed["run"], parsed["drive"]
    for key in ("sweep", "mileage", "name"):
        run.pop(key, None)
    run["name"] = f"sweep case {case.case_id}"
    run["drive"] = "drive.yaml"
    run["tyre"] = "brush_tyre.yaml"
    drive["vehicle"], drive["track"] = "vehicle.yaml", "track.yaml"
    if sweep.table is not None:
        drive["tyre_table"] = str(sweep.table.resolve())
    else:
        drive["tyre"] = "tyre.yaml"
    car_tyre = virtual["tyre"] if case.mode == "redrive" else nominal_tyre

    def text(node: Any) -> str:
        stream = io.StringIO()
        yaml.dump(node, stream)
        return stream.getvalue()

    return {"run.yaml": text(run), "drive.yaml": text(drive), "tyre.yaml": text(car_tyre),
            "brush_tyre.yaml": text(virtual["tyre"]), "vehicle.yaml": text(virtual["vehicle"]),
            "track.yaml": sweep.texts["track"]}


def case_digest(files: Mapping[str, str]) -> str:
    """Hash of a case's files: a finished case is reused only for the same inputs."""
    return hashlib.sha256(json.dumps(dict(files), sort_keys=True).encode()).hexdigest()[:16]
