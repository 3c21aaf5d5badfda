"""Calibration of the nominal car to a recording, before any hypothesis is tried.

A real car is never its nominal file: its load, its drag, its tyres' grip differ by some per
cent. Those few uncertain parameters are fitted first, as factors on the nominal values, so that
what stays in the residual is structure the nominal model cannot absorb. The sensors' own
errors (accelerometer and gyro offsets, a logger delay) are profiled out of every comparison.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace

import numpy as np
from scipy.optimize import least_squares
from scipy.stats import chi2

from diagnose.replay import Car, scaled_tyre
from toolbox.parameter import Parameter

_SRC = "calibration factor on the nominal vehicle file (docs/diagnose.md)"

#: The factors calibrated on every recording, each on one nominal value.
CALIBRATED: tuple[Parameter, ...] = (
    Parameter("mass", "1", 0.7, 1.3, "factor on the vehicle mass (load, fuel, passengers)",
              _SRC),
    Parameter("drag_area", "1", 0.5, 1.5, "factor on the drag area C_D A", _SRC),
    Parameter("rolling_resistance", "1", 0.5, 1.5, "factor on the rolling resistance "
              "coefficient", _SRC),
    Parameter("tyre_lateral", "1", 0.7, 1.3, "factor on the table's lateral force and aligning "
              "moment (compound, pressure, temperature)", _SRC),
    Parameter("cg_to_front_axle", "1", 0.85, 1.15, "factor on the distance from the centre of "
              "gravity to the front axle (load distribution)", _SRC),
)

#: How well a nominal vehicle file knows each calibrated value: the relative standard deviation
#: of the real car's value about the file's [-]. Load (passengers, fuel) moves a saloon's mass
#: by about a tenth; road drag departs from the wind-tunnel figure by as much; rolling
#: resistance spreads over a fifth between tyres of one label class (EU 2020/740 classes); grip
#: moves a tenth with temperature, pressure and wear; the centre of gravity moves a few per cent
#: with the load.
UNCERTAINTY: dict[str, float] = {"mass": 0.10, "drag_area": 0.10, "rolling_resistance": 0.20,
                                 "tyre_lateral": 0.10, "cg_to_front_axle": 0.05}
#: A calibrated car is strained when a car whose factors spread about its file by
#: :data:`UNCERTAINTY` lies so far from the file (the sum of the squared departures in
#: uncertainties, chi-square with one degree of freedom per factor) with at most this
#: probability: the calibration has taken up something the model lacks (a force growing with
#: speed taken up by drag and rolling resistance), and the car is calibrated again within ...
STRAIN_PROBABILITY = 0.01
#: ... this many :data:`UNCERTAINTY` of its file, so that what was taken up shows.
PLAUSIBLE = 2.0

#: Channels whose constant offset is a sensor's, not the car's (profiled out): the
#: accelerometers (offset, mounting tilt) and the gyro. A misaligned wheel's steady yaw is then
#: told from a gyro offset by how it grows with speed.
OFFSET_CHANNELS = ("ax", "ay", "yaw_rate")
#: Scale of the robust calibration loss, in noise units per sample scaled like
#: :meth:`diagnose.hypotheses.Evaluator.train_vector` (residuals beyond it count linearly).
ROBUST_SCALE = 0.05
#: Largest logger delay looked for [s].
MAX_DELAY = 0.06


def apply(car: Car, factors: Mapping[str, float]) -> Car:
    """The car with calibration ``factors`` (names of :data:`CALIBRATED`) applied."""
    v = car.vehicle
    changes = {name: v[name] * float(factors[name])
               for name in ("mass", "drag_area", "rolling_resistance", "cg_to_front_axle")
               if name in factors}
    vehicle = v.replace(**changes) if changes else v
    tyre = scaled_tyre(car.tyre, float(factors.get("tyre_lateral", 1.0)))
    return replace(car, vehicle=vehicle, tyre=tyre)


@dataclass(frozen=True)
class Calibration:
    """Fitted calibration factors with their standard errors, and the fit's cost.

    Attributes
    ----------
    factors : dict
        Name → factor.
    errors : dict
        Name → standard error (from the Jacobian at the optimum; NaN where singular).
    cost : float
        Sum of squared normalised residuals at the optimum.
    evaluations : int
        Replays the fit took.
    """

    factors: dict
    errors: dict
    cost: float
    evaluations: int


def fit_factors(residual: Callable[[np.ndarray], np.ndarray], names: Sequence[str],
                lower: np.ndarray, upper: np.ndarray, start: np.ndarray, *,
                step: float = 0.02, max_evaluations: int = 40, loss: str = "linear",
                f_scale: float = 1.0) -> tuple[np.ndarray, np.ndarray, float, int]:
    """Least squares of ``residual(x)`` in box bounds, with standard errors.

    Returns
    -------
    (x, errors, cost, evaluations)
        Optimum, standard errors from ``(J^T J)^-1 s^2`` (s^2 the residual variance per
        degree of freedom), sum of squares and the number of residual evaluations.
    """
    count = [0]

    def counted(x: np.ndarray) -> np.ndarray:
        count[0] += 1
        return residual(x)

    result = least_squares(counted, start, bounds=(lower, upper), diff_step=step,
                           x_scale="jac", max_nfev=max_evaluations, method="trf", loss=loss,
                           f_scale=f_scale)
    jac = result.jac
    dof = max(result.fun.size - len(names), 1)
    s2 = float(result.fun @ result.fun) / dof
    try:
        cov = np.linalg.inv(jac.T @ jac) * s2
        errors = np.sqrt(np.clip(np.diag(cov), 0.0, None))
    except np.linalg.LinAlgError:
        errors = np.full(len(names), np.nan)
    return result.x, errors, float(result.fun @ result.fun), count[0]


def strain(factors: Mapping[str, float]) -> dict[str, float]:
    """Each calibrated factor's departure from its file in units of its :data:`UNCERTAINTY`."""
    return {n: (float(f) - 1.0) / UNCERTAINTY[n] for n, f in factors.items()}


def strained(factors: Mapping[str, float]) -> dict[str, float]:
    """The factors of a strained calibration (see :data:`STRAIN_PROBABILITY`) that lie beyond
    :data:`PLAUSIBLE` uncertainties of their file, else (or when none does) nothing."""
    departures = strain(factors)
    total = sum(d * d for d in departures.values())
    if chi2.sf(total, len(departures)) > STRAIN_PROBABILITY:
        return {}
    return {n: float(factors[n]) for n, d in departures.items() if abs(d) > PLAUSIBLE}


def factor_bounds(plausible: bool) -> tuple[np.ndarray, np.ndarray]:
    """Bounds on the factors of :data:`CALIBRATED`: their declared ones, or (``plausible``)
    within :data:`PLAUSIBLE` uncertainties of the file."""
    lower = np.array([p.lower for p in CALIBRATED])
    upper = np.array([p.upper for p in CALIBRATED])
    if plausible:
        sigma = np.array([UNCERTAINTY[p.name] for p in CALIBRATED])
        lower = np.maximum(lower, 1.0 - PLAUSIBLE * sigma)
        upper = np.minimum(upper, 1.0 + PLAUSIBLE * sigma)
    return lower, upper


def calibrate(residual_of: Callable[[Car], np.ndarray], car: Car, *,
              max_evaluations: int = 20, plausible: bool = False) -> Calibration:
    """Fit the factors of :data:`CALIBRATED` to make ``residual_of(car)`` small.

    Parameters
    ----------
    residual_of
        The normalised residual vector of a car (a replay on the training samples).
    car
        The nominal car.
    max_evaluations
        Replays the fit may take.
    plausible
        Keep every factor within :data:`PLAUSIBLE` uncertainties of its file
        (:func:`factor_bounds`).
    """
    names = [p.name for p in CALIBRATED]
    lower, upper = factor_bounds(plausible)

    def residual(x: np.ndarray) -> np.ndarray:
        return residual_of(apply(car, dict(zip(names, x, strict=True))))

    # a robust loss: an effect the model lacks, strong in one place, must not pull the
    # calibration of the whole car (it is to be found afterwards, not absorbed)
    x, errors, cost, n = fit_factors(residual, names, lower, upper,
                                     np.clip(np.ones(len(names)), lower, upper),
                                     max_evaluations=max_evaluations, loss="soft_l1",
                                     f_scale=ROBUST_SCALE)
    return Calibration(dict(zip(names, map(float, x), strict=True)),
                       dict(zip(names, map(float, errors), strict=True)), cost, n)
