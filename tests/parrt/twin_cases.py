"""What the tests of the numba kernels against their numpy twins share: the law parameter sets,
the small models, and the comparisons with tolerances on the quantities' physical scales.

The twin tests (``test_kernel_twins_*.py``, one per group of kernel modules) are described in
``test_kernel_twins_laws.py``.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from parrt import kernels
from parrt.friction import FRICTION_LAWS
from parrt.model import TyreModel
from parrt.wear import WEAR_LAWS
from tests.reference.wear_numpy import FORMER_POWER_LAW_CONSTANTS

ROOT = Path(__file__).resolve().parents[2]
TYRE_FILE = ROOT / "scenarios" / "tyres" / "reference_195_65_R15.yaml"
HUEMER_FILE = ROOT.parent / "shared" / "reference" / "huemer_friction_params.csv"
# Table 5 of seed 000 (Huemer law, paper units), as in ../shared/reference/
# huemer_friction_params.csv, for checkouts without the shared directory
HUEMER_TABLE5 = {"a": 5.109363, "b": -4.330187, "c": 3.411753, "n": 1.758465, "m": 10.64962,
                 "alpha": -2.016165, "beta": 5.882340}
COULOMB = {"mu_s": 1.0, "mu_d": 0.8}
# energy-rate wear of seed 000 (Table 6, ../shared/reference/wear_energy_params.csv) in SI:
# k_w [mm2/N] at a_w = 1.1017 -> 1e-3 * (1e-3)**a_w * k_w; E_w0 2.879 N mm = 2.879e-3 J of one
# contact node, whose area A_node the seed does not state (parrt.wear.SEED_000_EVOLUTION)
ENERGY_RATE = {"k_w": 1e-3 * 1e-3 ** 1.1017 * 7.783e-5, "a_w": 1.1017}
ENERGY_EVOLUTION = {**ENERGY_RATE, "E_w0": 2.879e-3, "A_node": 2e-6, "p_w": 0.03}
POWER_LAW = FORMER_POWER_LAW_CONSTANTS
ARCHARD = {"k": 2e-13}

RTOL = 1e-10
FZ = 4500.0  # N
PITCH = 0.01  # m: a small grid
ROWS = 4
SPEED = 10.0  # m/s

FRICTION_NAMES = ("none", "savkoor", "huemer", "coulomb")
WEAR_NAMES = ("none", "power_law", "power_law_sliding_distance", "energy_rate",
              "energy_rate_evolution", "archard")


# --------------------------------------------------------------------------------------------
# parameter sets and models


def huemer_values() -> dict[str, float]:
    """Huemer parameters from the shared reference CSV (Table 5 of seed 000)."""
    if not HUEMER_FILE.is_file():
        return dict(HUEMER_TABLE5)
    with HUEMER_FILE.open() as handle:
        rows = [line for line in handle if not line.startswith("#")]
    record = next(csv.DictReader(rows))
    return {key: float(value) for key, value in record.items()}


def friction_choice(tyre, name: str) -> dict[str, float]:
    """Parameter values of a friction law for the tests."""
    return {"none": {}, "savkoor": dict(tyre.friction.values), "huemer": huemer_values(),
            "coulomb": COULOMB}[name]


def wear_choice(tyre, name: str) -> dict[str, float]:
    """Parameter values of a wear law for the tests."""
    return {"none": {}, "power_law": POWER_LAW, "power_law_sliding_distance": POWER_LAW,
            "energy_rate": ENERGY_RATE, "energy_rate_evolution": ENERGY_EVOLUTION,
            "archard": ARCHARD}[name]


def friction_law(tyre, name: str) -> tuple[int, np.ndarray]:
    """Code and packed parameters of a friction law."""
    law = FRICTION_LAWS.get(name)
    return law.code, law.pack(friction_choice(tyre, name))


def wear_law(tyre, name: str) -> tuple[int, np.ndarray]:
    """Code and packed parameters of a wear law."""
    law = WEAR_LAWS.get(name)
    return law.code, law.pack(wear_choice(tyre, name))


_MODELS: dict[tuple[str, str, float], TyreModel] = {}


def small_model(tyre, friction: str, wear: str = "power_law",
                coupling: float | None = None) -> TyreModel:
    """The reference tyre on a 10 mm x 4 row grid with the given laws (cached)."""
    key = (friction, wear, -1.0 if coupling is None else coupling)
    if key not in _MODELS:
        chosen = (tyre.with_law("friction", friction, **friction_choice(tyre, friction))
                  .with_law("wear", wear, **wear_choice(tyre, wear)))
        if coupling is not None:
            chosen = chosen.replace(neighbour_coupling=coupling)
        _MODELS[key] = TyreModel(chosen, pitch=PITCH, rows=ROWS)
    return _MODELS[key]


def law_codes_of(model: TyreModel) -> tuple[int, np.ndarray, np.ndarray, int, np.ndarray]:
    """Friction code, parameters and table, wear code and parameters of a model."""
    return (model.friction_code, model.friction_params, model.friction_table, model.wear_code,
            model.wear_params)


def scaled_close(actual, desired, scale, *, rtol: float = RTOL, floor: float = 1e-12,
                 err_msg: str = "") -> float:
    """``assert_allclose`` with ``atol = floor * scale``; return the largest relative error."""
    actual = np.asarray(actual, dtype=float)
    desired = np.asarray(desired, dtype=float)
    # |a - d| <= floor scale + rtol |d|, with a per-element scale
    np.testing.assert_allclose(actual / scale, desired / scale, rtol=rtol, atol=floor,
                               err_msg=err_msg)
    return max_relative(actual, desired)


def max_relative(actual, desired) -> float:
    """Largest ``|a - d| / max(|a|, |d|)`` over the non-zero entries (0 if none)."""
    actual = np.asarray(actual, dtype=float)
    desired = np.asarray(desired, dtype=float)
    size = np.maximum(np.abs(actual), np.abs(desired))
    nonzero = size > 0.0
    if not nonzero.any():
        return 0.0
    return float(np.max(np.abs(actual - desired)[nonzero] / size[nonzero]))


def scalar_map(function, *arrays):
    """Call a scalar kernel element by element; stack its (tuple) results."""
    out = [function(*values) for values in zip(*(np.ravel(a) for a in arrays), strict=True)]
    return np.array(out, dtype=float)


def compare_states(state_k, state_t, context: str) -> dict[str, float]:
    """Assert two brush-layer states agree; return the largest relative differences."""
    kin_k, flags_k, energy_k, wear_k = state_k
    kin_t, flags_t, energy_t, wear_t = state_t
    np.testing.assert_array_equal(flags_k, flags_t, err_msg=context)
    errors = {
        "deflection": scaled_close(kin_k[..., :2], kin_t[..., :2], 1.0, floor=1e-14,
                                   err_msg=context),
        "velocity": scaled_close(kin_k[..., 2:], kin_t[..., 2:], 1.0, err_msg=context),
        "pass_energy": scaled_close(energy_k, energy_t, np.abs(energy_k).max(),
                                    err_msg=context),
        "wear_mass": scaled_close(wear_k, wear_t, np.abs(wear_k).max(), err_msg=context),
    }
    return errors


def compare_totals(totals_k, totals_t, context: str) -> float:
    """Assert two sets of totals agree; return the largest relative difference."""
    fz = max(abs(float(np.max(np.abs(np.atleast_2d(totals_k)[:, kernels.TOTAL_FZ])))), 1.0)
    scale = np.full(kernels.N_TOTALS, fz)
    scale[[kernels.TOTAL_MZ, kernels.TOTAL_MX]] = 0.1 * fz
    scale[kernels.TOTAL_EXIT_ENERGY] = fz * 1e-5  # J: a load over a 10 um deflection
    scale[[kernels.TOTAL_SLIDING, kernels.TOTAL_CONTACT]] = 1.0
    scale[kernels.TOTAL_WEAR_MASS] = max(
        float(np.max(np.abs(np.atleast_2d(totals_k)[:, kernels.TOTAL_WEAR_MASS]))), 1e-300)
    return scaled_close(totals_k, totals_t, scale, err_msg=context)


def stick_slip_counts(kinematics: np.ndarray, flags: np.ndarray, theta_index: np.ndarray
                      ) -> tuple[int, int]:
    """Brushes of the window in contact that stick (tip at rest) and that slide."""
    in_contact = flags[theta_index] == kernels.IN
    resting = np.all(kinematics[theta_index][..., 2:] == 0.0, axis=-1)
    return int(np.sum(in_contact & resting)), int(np.sum(in_contact & ~resting))
