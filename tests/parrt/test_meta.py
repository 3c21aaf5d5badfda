"""Tests of the code's own structure: the registries, the docstrings and the law codes.

* Every slot of physics has a ``none`` entry that switches it off, and every registry is
  classified as physics or not, so that a new one cannot slip past.
* Every public function and method of :mod:`parrt` and :mod:`toolbox` documents each of its
  parameters in a numpydoc ``Parameters`` section (the exceptions are listed function by
  function in :data:`UNDOCUMENTED`, and an entry that has been fixed or removed fails the test,
  so the list only shrinks).
* Every law code is declared once and handled everywhere: the codes of the registry's entries,
  of the kernels and of the numpy twins are the same set, each code gives finite values through
  the numba kernels that agree with the twins', and a code that is not declared gives NaN in the
  kernels (the time loop's totals go NaN instead of the physics silently vanishing) and raises
  in the twins.
"""

from __future__ import annotations

import importlib
import inspect
import math
import pkgutil

import numpy as np
import pytest

from parrt import kernels
from parrt.friction import FRICTION_LAWS
from parrt.law_codes import FRICTION_CODES, WEAR_CODES
from parrt.wear import WEAR_LAWS
from tests.reference import friction_numpy, solve_numpy, wear_numpy

PACKAGES = ("parrt", "toolbox", "vehicle", "tracks", "wearmaps", "scenarios", "diagnose")
# packages whose public functions must document every parameter
DOCUMENTED = ("parrt", "toolbox")
# registries by slot: those of physics must offer "none"; the others hold no physics to switch
PHYSICS_SLOTS = {"friction law", "wear law", "footprint model", "profile feedback", "effect",
                 "wear hypothesis"}
OTHER_SLOTS = {
    "section kind": "track geometry (a track is made of sections; there is no track without)",
    "coupling mode": "how the car and its tyres are run together",
    "contact mode": "how often the brush tyre's contact is updated (a numerical choice; the "
                    "transient update is the reference)",
    "channel": "names of recorded quantities",
}
# public functions of parrt and toolbox whose parameters are not all documented yet, by module
# file name (modules restructured around the tyre step; toolbox has none left)
UNDOCUMENTED = {
    "rig": {"RigCondition.spin", "RigRun.column", "patch_pitch_steps", "relaxation_length",
            "steady_state", "step_response", "time_step"},
    "simulate": {"HubHistory.from_vehicle_run", "history_dataset", "slip_stiffness_estimate"},
    "model": {"TyreModel.camber_yaw_rate", "TyreModel.factor_grid", "TyreModel.footprint",
              "TyreModel.footprint_tilt", "TyreModel.patch_compression",
              "TyreModel.rolling_radius", "TyreModel.stepping_matrices", "TyreModel.structure",
              "TyreState.new", "TyreState.worn_depth", "check_worn_depth"},
    "testrig": {"cached_table", "cached_table_path", "characterisation_jobs",
                "characterise_camber", "mirror_symmetric", "relaxation_lengths"},
    "parameters": {"TyreParameters.from_dict", "TyreParameters.replace",
                   "TyreParameters.with_law", "law_registry", "read_parameter"},
}


def all_modules(packages=PACKAGES):
    """Every module of the packages, imported."""
    for name in packages:
        package = importlib.import_module(name)
        yield package
        for info in pkgutil.walk_packages(package.__path__, name + "."):
            yield importlib.import_module(info.name)


# --------------------------------------------------------------------------------------------
# registries


def registries():
    """``{slot: registry}`` of every registry in the packages (found by their class)."""
    found = {}
    for module in all_modules():
        for value in vars(module).values():
            if type(value).__name__ == "Registry" and hasattr(value, "slot"):
                found[value.slot] = value
    return found


def test_every_physics_slot_has_a_none_entry():
    """Each registry is classified, and each physics slot can be switched off by ``none``."""
    found = registries()
    assert set(found) >= PHYSICS_SLOTS, "a physics registry was not found"
    unclassified = set(found) - PHYSICS_SLOTS - set(OTHER_SLOTS)
    assert not unclassified, f"classify the registries {sorted(unclassified)} in test_meta.py"
    missing = sorted(slot for slot in PHYSICS_SLOTS if "none" not in found[slot])
    assert not missing, f"physics slots without a 'none' entry: {missing}"
    # and the classification is not vacuous: the other slots indeed have no 'none'
    assert all("none" not in found[slot] for slot in OTHER_SLOTS if slot in found)


# --------------------------------------------------------------------------------------------
# docstrings


def documented_parameters(doc: str | None) -> set[str]:
    """Names listed in the ``Parameters`` (and ``Other Parameters``) sections of a numpydoc
    docstring; ``a, b : type`` lists both, ``*args`` and ``**kwargs`` count without stars."""
    if not doc:
        return set()
    lines = inspect.cleandoc(doc).splitlines()
    names: set[str] = set()
    inside = False
    for k, line in enumerate(lines):
        header = k + 1 < len(lines) and lines[k + 1].strip() and set(lines[k + 1].strip()) == {"-"}
        if header:
            inside = line.strip() in ("Parameters", "Other Parameters")
            continue
        if inside and line and not line[0].isspace() and set(line.strip()) != {"-"}:
            for name in line.split(" : ")[0].split(","):
                names.add(name.strip().lstrip("*"))
    return names


def public_callables(module):
    """``(qualified name, function)`` of the public functions and methods a module defines
    (numba kernels by their Python function)."""
    for name, value in vars(module).items():
        if name.startswith("_"):
            continue
        function = getattr(value, "py_func", value)
        if inspect.isfunction(function) and function.__module__ == module.__name__:
            yield name, function
        elif inspect.isclass(value) and value.__module__ == module.__name__:
            for attribute, member in vars(value).items():
                if attribute.startswith("_"):
                    continue
                if isinstance(member, classmethod | staticmethod):
                    member = member.__func__
                if inspect.isfunction(member):
                    yield f"{name}.{attribute}", member


def undocumented(module) -> dict[str, list[str]]:
    """``{qualified name: parameters missing from its docstring}`` of a module."""
    out = {}
    for qualified, function in public_callables(module):
        parameters = [p for p in inspect.signature(function).parameters
                      if p not in ("self", "cls")]
        # a method without a docstring of its own is documented where it is declared
        doc = function.__doc__
        if doc is None and "." in qualified:
            owner = getattr(module, qualified.split(".")[0])
            doc = inspect.getdoc(getattr(owner, qualified.split(".")[1]))
        missing = [p for p in parameters if p not in documented_parameters(doc)]
        if missing:
            out[qualified] = missing
    return out


def test_documented_parameters_parser():
    """The docstring reader finds listed names, grouped names and starred names, and only in
    the Parameters sections."""
    doc = """Summary.

    Parameters
    ----------
    a, b : float
        Two.
    c
        Three, a continuation line
        d : not a parameter, indented.
    **extra
        More.

    Returns
    -------
    e : float
        Not a parameter.
    """
    assert documented_parameters(doc) == {"a", "b", "c", "extra"}


def test_public_functions_document_their_parameters():
    """Every public function of parrt and toolbox lists every parameter in its docstring, but
    for the listed exceptions, each of which still fails (fixed ones leave the list)."""
    problems = []
    still_failing = set()
    for module in all_modules(DOCUMENTED):
        # modules are listed by file name, wherever the package puts them
        stem = module.__name__.rsplit(".", 1)[-1] if module.__name__ != "parrt.kernels" else ""
        allowed = UNDOCUMENTED.get(stem, set())
        for name, missing in undocumented(module).items():
            if name in allowed:
                still_failing.add((stem, name))
            else:
                problems.append(f"{module.__name__}.{name}: {missing}")
    stale = sorted(f"{stem}: {name}" for stem, names in UNDOCUMENTED.items() for name in names
                   if (stem, name) not in still_failing)
    assert not problems, "parameters missing from docstrings:\n" + "\n".join(problems)
    assert not stale, "documented now, remove from UNDOCUMENTED:\n" + "\n".join(stale)


# --------------------------------------------------------------------------------------------
# law codes


def registry_codes(registry) -> list[int]:
    """The code of every entry of a law registry."""
    return [law.code for _, law in registry.items()]


def law_of(registry, code: int):
    """The registry entry with ``code``."""
    (law,) = [law for _, law in registry.items() if law.code == code]
    return law


def test_law_codes_are_declared_once_and_match_everywhere():
    """Registry entries, kernels and twins use the same codes, each once."""
    for registry, declared, examples in ((FRICTION_LAWS, FRICTION_CODES, friction_numpy.EXAMPLES),
                                         (WEAR_LAWS, WEAR_CODES, wear_numpy.EXAMPLES)):
        codes = registry_codes(registry)
        assert len(set(codes)) == len(codes), f"{registry.slot}: a code is used twice"
        assert len(set(declared)) == len(declared)
        assert set(codes) == set(declared), registry.slot
        assert set(examples) == set(declared), f"{registry.slot}: the twin's example laws"
        # the examples hold exactly each law's declared parameters
        for code, values in examples.items():
            law = law_of(registry, code)
            assert set(values) == {p.name for p in law.parameters}, law.__name__


def unknown_codes(declared) -> tuple[int, int]:
    """Two codes no law has: one past the largest and one below the smallest."""
    return max(declared) + 1, min(declared) - 1


def friction_inputs() -> tuple[np.ndarray, ...]:
    """Pressures [Pa], sliding speeds [m/s] and sliding-speed problems, fixed."""
    rng = np.random.default_rng(71)
    n = 60
    pressure = 10 ** rng.uniform(3.5, 6.2, n)
    speed = 10 ** rng.uniform(-6.0, 1.5, n)
    normal = rng.uniform(5.0, 150.0, n)
    admittance = 10 ** rng.uniform(0.5, 2.5, n)
    guess = np.where(rng.random(n) < 0.5, 0.0, 10 ** rng.uniform(-6.0, 0.0, n))
    return pressure, speed, normal, admittance, guess


@pytest.mark.parametrize("code", FRICTION_CODES)
def test_every_friction_code_through_kernel_and_twin(code):
    """Each declared friction code: finite kernel values, equal to the twin's."""
    params = law_of(FRICTION_LAWS, code).pack(friction_numpy.EXAMPLES[code])
    pressure, speed, normal, admittance, guess = friction_inputs()
    factor_k = np.array([kernels.pressure_factor(code, params, p) for p in pressure])
    mu_k = np.array([kernels.speed_coefficient(code, params, f, v)
                     for f, v in zip(factor_k, speed, strict=True)])
    static_k = np.array([kernels.static_coefficient(code, params, f) for f in factor_k])
    table_k = kernels.friction_table(code, params)
    # sliding problems: drives from just above the static limit to several times the friction
    drive = np.maximum(static_k * normal, 0.0) * 1.01 + normal * np.linspace(0.01, 2.0,
                                                                            normal.size)
    solved_k = np.array([kernels.sliding_speed(code, params, table_k, f, fn, y, d, g)
                         for f, fn, y, d, g in zip(factor_k, normal, admittance, drive, guess,
                                                   strict=True)])
    for values in (factor_k, mu_k, static_k, table_k, solved_k):
        assert np.all(np.isfinite(values)), f"friction code {code}"
    np.testing.assert_allclose(factor_k, friction_numpy.pressure_factor(code, params, pressure),
                               rtol=1e-10, atol=0.0)
    mu_t, dmu_t = friction_numpy.speed_coefficient(code, params, factor_k, speed)
    np.testing.assert_allclose(mu_k[:, 0], mu_t, rtol=1e-10, atol=0.0)
    np.testing.assert_allclose(mu_k[:, 1], dmu_t, rtol=1e-10, atol=1e-14)
    np.testing.assert_allclose(static_k, friction_numpy.static_coefficient(code, params,
                                                                           factor_k),
                               rtol=1e-10, atol=0.0)
    np.testing.assert_allclose(table_k, friction_numpy.friction_table(code, params), rtol=1e-10,
                               atol=1e-15)
    speed_t, mu_solved_t = solve_numpy.sliding_speed(code, params, table_k, factor_k, normal,
                                                     admittance, drive, guess)
    top = drive / admittance
    np.testing.assert_allclose(solved_k[:, 0] / top, speed_t / top, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(solved_k[:, 1], mu_solved_t, rtol=1e-10, atol=0.0)
    # the solve balances the drive: Y s + mu F_n = drive (or the brush would stick)
    np.testing.assert_allclose(admittance * solved_k[:, 0] + solved_k[:, 1] * normal, drive,
                               rtol=1e-6)


@pytest.mark.parametrize("code", WEAR_CODES)
def test_every_wear_code_through_kernel_and_twin(code):
    """Each declared wear code: finite kernel values, equal to the twin's, positive but for
    ``none``."""
    params = law_of(WEAR_LAWS, code).pack(wear_numpy.EXAMPLES[code])
    rng = np.random.default_rng(72)
    n = 60
    power = 10 ** rng.uniform(-6.0, 2.0, n)
    normal = rng.uniform(1.0, 150.0, n)
    area = rng.uniform(1e-4, 4e-4, n)
    width = rng.uniform(0.01, 0.04, n)
    speed = 10 ** rng.uniform(-6.0, 1.0, n)
    covered = rng.uniform(0.1, 2.0, n)
    pass_energy = 10 ** rng.uniform(-5.0, 0.0, n)
    dt = 10 ** rng.uniform(-5.0, -3.0, n)
    inputs = (power, normal, area, width, speed, covered, pass_energy, 1150.0, dt)
    mass_k = np.array([kernels.wear_mass_increment(code, params, *(
        np.broadcast_to(a, (n,))[q] for a in inputs)) for q in range(n)])
    assert np.all(np.isfinite(mass_k)), f"wear code {code}"
    np.testing.assert_allclose(mass_k, wear_numpy.wear_mass_increment(code, params, *inputs),
                               rtol=1e-10, atol=0.0)
    if law_of(WEAR_LAWS, code).parameters:
        assert np.all(mass_k > 0.0)
    else:
        assert np.all(mass_k == 0.0)


def test_an_unknown_friction_code_is_never_silent():
    """A code no friction law has: NaN from every kernel, an error from every twin."""
    params = np.ones(8)
    for code in unknown_codes(FRICTION_CODES):
        assert math.isnan(kernels.pressure_factor(code, params, 3e5))
        assert all(math.isnan(v) for v in kernels.speed_coefficient(code, params, 1.0, 0.1))
        assert math.isnan(kernels.static_coefficient(code, params, 1.0))
        table = kernels.friction_table(code, params)
        assert np.all(np.isnan(table[1:]))
        # the solve's coefficient, and with it the friction force, is NaN
        _, mu = kernels.sliding_speed(code, params, table, 1.0, 50.0, 10.0, 60.0, 0.0)
        assert math.isnan(mu)
        for twin, arguments in ((friction_numpy.pressure_factor, (3e5,)),
                                (friction_numpy.speed_coefficient, (1.0, 0.1)),
                                (friction_numpy.static_coefficient, (1.0,))):
            with pytest.raises(ValueError, match="unknown friction law code"):
                twin(code, params, *arguments)


def test_an_unknown_wear_code_is_never_silent():
    """A code no wear law has: NaN from the kernel for a brush that does frictional work, an
    error from the twin."""
    params = np.ones(5)
    for code in unknown_codes(WEAR_CODES):
        assert math.isnan(kernels.wear_mass_increment(code, params, 2.0, 50.0, 2e-4, 0.02, 0.1,
                                                      1.0, 0.01, 1150.0, 1e-4))
        with pytest.raises(ValueError, match="unknown wear law code"):
            wear_numpy.wear_mass_increment(code, params, 2.0, 50.0, 2e-4, 0.02, 0.1, 1.0, 0.01,
                                           1150.0, 1e-4)


def test_an_unknown_code_turns_the_time_loop_totals_nan(reference_tyre):
    """Through the time loop: an unknown friction or wear code makes the forces or the wear
    NaN (which the rig's finite check reports) where a range test would have given zero."""
    from parrt.model import TyreModel

    model = TyreModel(reference_tyre, pitch=0.01, rows=4)
    grid = model.grid
    fz = 4500.0
    footprint = model.footprint(fz)
    radius = model.rolling_radius(fz)
    hub_vx, hub_vy = 10.0 * math.cos(0.05), 10.0 * math.sin(0.05)
    spin = hub_vx / radius
    dt = 2.0 * math.pi / grid.n_theta / (2.0 * spin)
    structure = model.structure(fz, spin)

    def run(friction_code, wear_code):
        # the pressure factors and the speed table of the law, as TyreModel computes them
        params = model.friction_params
        factor = kernels.pressure_factor_grid(friction_code, params, footprint.pressure,
                                              model.tyre.values["land_ratio"])
        table = kernels.friction_table(friction_code, params)
        state = model.new_state()
        n_steps = 30
        totals = np.zeros((n_steps, kernels.N_TOTALS))
        record = np.zeros((n_steps, kernels.N_STRUCTURE))
        kernels.advance_tyre(
            n_steps, dt, state.rotation, state.kinematics, state.flags, state.pass_energy,
            state.wear_mass, grid.y_centres, footprint.pressure, factor, footprint.x0,
            footprint.dx, 1.0, footprint.lead, footprint.trail, footprint.length, 0.0, 1,
            0.0, grid.mass, grid.stiffness, grid.damping, grid.area,
            grid.width, model.coupling, friction_code, params, table, wear_code,
            model.wear_params, model.rho, model.tyre.values["land_ratio"], -footprint.x0, radius,
            hub_vx, hub_vy, spin, 0.0, True, state.displacement, state.velocity,
            state.acceleration, structure.mass, structure.damping, structure.effective_inverse(dt),
            totals, record)
        return totals

    known = run(model.friction_code, model.wear_code)
    assert np.all(np.isfinite(known)) and np.abs(known[-1, kernels.TOTAL_FY]) > 100.0
    assert known[-1, kernels.TOTAL_WEAR_MASS] > 0.0
    bad_friction = run(max(FRICTION_CODES) + 1, model.wear_code)
    assert np.all(np.isnan(bad_friction[5:, kernels.TOTAL_FY]))
    bad_wear = run(model.friction_code, max(WEAR_CODES) + 1)
    np.testing.assert_array_equal(bad_wear[:, kernels.TOTAL_FY], known[:, kernels.TOTAL_FY])
    assert np.all(np.isnan(bad_wear[5:, kernels.TOTAL_WEAR_MASS]))


# --------------------------------------------------------------------------------------------
# the kernels' cache


class FakeCache:
    """A kernel's cache as :func:`parrt.kernels.flush_stale_caches` sees it."""

    def __init__(self, path):
        self.cache_path = str(path)
        self.flushes = 0

    def flush(self):
        self.flushes += 1


def test_kernel_caches_are_flushed_when_any_kernel_module_changes(tmp_path):
    """numba keys each cached kernel on its own file: an edit of one module must empty the
    caches of all, since kernels inline their callees from other modules."""
    sources = [tmp_path / "wear.py", tmp_path / "brush.py"]
    for path in sources:
        path.write_text("x = 1\n")
    caches = [FakeCache(tmp_path / "cache"), FakeCache(tmp_path / "cache")]
    assert kernels.flush_stale_caches(sources, caches)  # no digest yet
    assert [c.flushes for c in caches] == [1, 1]
    assert not kernels.flush_stale_caches(sources, caches)  # nothing changed
    sources[0].write_text("x = 2\n")  # one module edited: every kernel's cache goes
    assert kernels.flush_stale_caches(sources, caches)
    assert [c.flushes for c in caches] == [2, 2]
    assert not kernels.flush_stale_caches(sources, caches)
    # the package's own kernels are found, and their digest is current after the import
    assert not kernels.flush_stale_caches()
