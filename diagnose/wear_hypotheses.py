"""Hypotheses for wear measurements: what the wear chain may leave out, per wheel and cycle.

The measured wear rate of wheel w over cycle c is compared with the model's prediction in log
space, ``r = log(measured) - log(predicted)``: wear rates are positive and their errors are
multiplicative (a wear coefficient, a road's abrasiveness, a misaligned wheel's scrub all
scale the wear). Every hypothesis of :data:`WEAR_HYPOTHESES` is then linear in log space,

    r[c, w] = log k + sum_j theta_j X_j[c, w] + noise,

with ``k`` the abrasion factor (the calibration: a factor on the wear law's coefficient, never
known for a real compound) and ``X_j`` the hypothesis' columns. Fitting is a bounded weighted
linear least-squares problem (:func:`fit`), so a hypothesis is fitted and judged on held-out
cycles in microseconds, jointly with the calibration.

Each entry declares its parameters (unit, bounds, source), a one-sentence physics and an
option (the wheel a one-wheel factor acts on); ``none`` adds nothing.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from toolbox.parameter import Parameter
from toolbox.registry import Registry

FRONT = ("LF", "RF")
LEFT = ("LF", "LR")


@dataclass(frozen=True)
class WearData:
    """Measured and predicted wear per cycle and wheel, and what describes each cycle.

    Attributes
    ----------
    cycles : tuple of str
        Cycle labels, ``(n_c,)``.
    wheels : tuple of str
        Wheel labels, ``(n_w,)``.
    measured, predicted : numpy.ndarray
        Wear per unit distance [kg m-1], ``(n_c, n_w)``; NaN where not measured.
    sigma : numpy.ndarray
        Noise of ``log(measured)`` [-], ``(n_c, n_w)``.
    severity : numpy.ndarray
        Severity of each cycle: distance-weighted mean of ``hypot(ax, ay)`` [m s-2], ``(n_c,)``.
    speed : numpy.ndarray
        Distance-weighted mean speed of each cycle [m s-1], ``(n_c,)``.
    surfaces : tuple of str or None
        Road surface label of each cycle, None when the recording labels none.
    """

    cycles: tuple[str, ...]
    wheels: tuple[str, ...]
    measured: np.ndarray
    predicted: np.ndarray
    sigma: np.ndarray
    severity: np.ndarray
    speed: np.ndarray
    surfaces: tuple[str, ...] | None = None

    @property
    def ratio(self) -> np.ndarray:
        """``log(measured / predicted)`` [-], ``(n_c, n_w)``; NaN where not measured."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.log(self.measured) - np.log(self.predicted)

    @property
    def valid(self) -> np.ndarray:
        """Where a measurement and a prediction are both there, ``(n_c, n_w)`` bool."""
        return np.isfinite(self.ratio) & np.isfinite(self.sigma) & (self.sigma > 0)


@dataclass(frozen=True)
class WearHypothesis:
    """One hypothesis of the wear catalogue (see the module docstring).

    Attributes
    ----------
    name : str
        Registry name.
    physics : str
        The physics it adds, in one sentence.
    source : str
        Where the physics and the parameter ranges come from.
    parameters : tuple of Parameter
        Its parameters with their bounds, in their physical form.
    logarithmic : tuple of bool
        Per parameter: whether its log-space coefficient is ``log(value)`` (a factor) rather
        than the value itself (an exponent).
    columns : callable
        ``columns(data, option) -> (n_c, n_w, p)`` design columns in log space.
    options : callable
        ``options(data) -> tuple of str``: the discrete choices to try (``("",)`` for none);
        empty when the recording cannot tell (no surfaces labelled).
    shows : str
        What it follows, for the verdict: a wheel, an axle, the cycles' severity or surface.
    """

    name: str
    physics: str
    source: str
    parameters: tuple[Parameter, ...]
    logarithmic: tuple[bool, ...]
    columns: Callable[[WearData, str], np.ndarray] = field(repr=False)
    options: Callable[[WearData], tuple[str, ...]] = field(repr=False)
    shows: str = ""

    def __post_init__(self) -> None:
        object.__setattr__(self, "__doc__", self.physics)

    def bounds(self, data: WearData, option: str) -> tuple[np.ndarray, np.ndarray]:
        """Bounds of the log-space coefficients (one parameter per column)."""
        n = self.columns(data, option).shape[-1]
        lower, upper = np.empty(n), np.empty(n)
        for j in range(n):
            p = self.parameters[min(j, len(self.parameters) - 1)]
            log = self.logarithmic[min(j, len(self.logarithmic) - 1)]
            lower[j], upper[j] = (np.log(p.lower), np.log(p.upper)) if log else (p.lower,
                                                                                  p.upper)
        return lower, upper


WEAR_HYPOTHESES: Registry[WearHypothesis] = Registry("wear hypothesis")

_SCHALLAMACH = ("Schallamach and Turner (1960), The wear of slipping wheels, Wear 3, 1-25: wear "
                "proportional to the frictional work")
_VEITH = ("Veith (1992), A review of important factors affecting treadwear, Rubber Chem. "
          "Technol. 65, 601-659")
_GILLESPIE = "Gillespie (1992), Fundamentals of Vehicle Dynamics, SAE"


def _register(name: str, physics: str, source: str, parameters: Sequence[Parameter],
              logarithmic: Sequence[bool], options: Callable[[WearData], tuple[str, ...]],
              shows: str) -> Callable[[Callable], Callable]:
    def wrap(columns: Callable[[WearData, str], np.ndarray]) -> Callable:
        WEAR_HYPOTHESES.register(name)(WearHypothesis(
            name, physics, source, tuple(parameters), tuple(logarithmic), columns, options,
            shows))
        return columns
    return wrap


def _single(data: WearData) -> tuple[str, ...]:
    return ("",)


def _empty(data: WearData, option: str) -> np.ndarray:
    return np.zeros(data.measured.shape + (0,))


WEAR_HYPOTHESES.register("none")(WearHypothesis(
    "none", "Nothing beyond the calibrated wear chain.", "-", (), (), _empty, _single, ""))


@_register("severity_exponent",
           "Wear rising faster (exponent > 0) or slower (< 0) with the severity of a cycle than "
           "the model's wear law gives: the compound's exponent on frictional power differs, so "
           "the ratio of measured to predicted wear follows the cycle's mean acceleration as "
           "(severity / its mean)^exponent.",
           _SCHALLAMACH + "; " + _VEITH + " (treadwear rising steeply with cornering "
           "severity); exponent bounds chosen to span a law from linear to cubic in power",
           (Parameter("exponent", "1", -2.0, 2.0, "added exponent of the wear rate on the "
                      "cycle's mean acceleration", _VEITH),),
           (False,), _single, "the cycles' severity")
def _severity(data: WearData, option: str) -> np.ndarray:
    log_s = np.log(np.maximum(data.severity, 1e-3))
    weights = np.isfinite(data.ratio).sum(axis=1)
    centre = np.sum(log_s * weights) / max(weights.sum(), 1)
    column = np.repeat((log_s - centre)[:, None], len(data.wheels), axis=1)
    return column[..., None]


@_register("axle_share",
           "The share of wear between the axles differs from the model's: the drive axle's "
           "traction and the brake balance load the front or the rear tyres more than the "
           "vehicle file says, so both front wheels wear by a common factor more (ratio > 1) or "
           "less than both rear wheels.",
           _GILLESPIE + ", ch. 3 (brake proportioning) and ch. 2 (traction); ratio bounds a "
           "factor 5 either way",
           (Parameter("front_rear_ratio", "1", 0.2, 5.0, "factor on the front wheels' wear "
                      "over the rear wheels'", _GILLESPIE),),
           (True,), _single, "the axle")
def _axle(data: WearData, option: str) -> np.ndarray:
    sign = np.array([0.5 if w in FRONT else -0.5 for w in data.wheels])
    return np.broadcast_to(sign, data.measured.shape)[..., None].copy()


@_register("wheel_factor",
           "One wheel worn more (or less) than the others in every cycle: a misaligned wheel "
           "(toe or camber set off by a bent part or a poor alignment) runs at a steady slip "
           "angle and scrubs, adding wear on that wheel alone.",
           _GILLESPIE + ", ch. 8 (toe, camber); " + _VEITH + " (alignment among the factors "
           "of treadwear); factor bounds 0.2-5",
           (Parameter("factor", "1", 0.2, 5.0, "factor on one wheel's wear", _VEITH),),
           (True,), lambda data: tuple(data.wheels), "one wheel")
def _wheel(data: WearData, option: str) -> np.ndarray:
    column = np.array([1.0 if w == option else 0.0 for w in data.wheels])
    return np.broadcast_to(column, data.measured.shape)[..., None].copy()


def _surface_options(data: WearData) -> tuple[str, ...]:
    if data.surfaces is None or len(set(data.surfaces)) < 2:
        return ()
    return ("",)


@_register("surface_abrasiveness",
           "Road surfaces of differing abrasiveness: the macro- and microtexture of a road's "
           "aggregate sets how much rubber a given frictional work tears off, so the cycles on "
           "one surface wear by a common factor against those on the first surface labelled.",
           _VEITH + " (road surface among the leading factors of "
           "treadwear); factor bounds 0.2-5",
           (Parameter("factor", "1", 0.2, 5.0, "abrasiveness of a surface against the first "
                      "surface labelled", _VEITH),),
           (True,), _surface_options, "the road surface")
def _surface(data: WearData, option: str) -> np.ndarray:
    labels = list(dict.fromkeys(data.surfaces or ()))
    columns = np.zeros(data.measured.shape + (max(len(labels) - 1, 0),))
    for j, label in enumerate(labels[1:]):
        rows = np.array([s == label for s in (data.surfaces or ())])
        columns[rows, :, j] = 1.0
    return columns


def surface_names(data: WearData) -> list[str]:
    """The surfaces a surface_abrasiveness fit names (all but the first labelled)."""
    return list(dict.fromkeys(data.surfaces or ()))[1:]


# --- the fit ---------------------------------------------------------------------------------
#: Bounds of the log of the abrasion factor (a factor 0.01-100 on the wear law's coefficient).
LOG_K_BOUNDS = (np.log(0.01), np.log(100.0))


@dataclass
class LinearFit:
    """A weighted bounded linear fit in log space.

    Attributes
    ----------
    coefficients : numpy.ndarray
        ``log k`` first, then the hypothesis' coefficients.
    covariance : numpy.ndarray
        Their covariance, scaled by the reduced chi-square when it exceeds 1.
    chi2 : float
        Sum of squared normalised residuals on the fitted observations.
    dof : int
        Observations less coefficients.
    """

    coefficients: np.ndarray
    covariance: np.ndarray
    chi2: float
    dof: int


def fit(r: np.ndarray, sigma: np.ndarray, columns: np.ndarray,
        bounds: tuple[np.ndarray, np.ndarray]) -> LinearFit:
    """Weighted bounded least squares of ``r = log k + columns @ theta`` (flat observations).

    Parameters
    ----------
    r, sigma
        ``(n,)`` log ratios and their noise [-].
    columns
        ``(n, p)`` design columns.
    bounds
        ``(lower, upper)`` of theta, ``(p,)`` each.
    """
    from scipy.optimize import lsq_linear

    design = np.column_stack([np.ones_like(r), columns]) / sigma[:, None]
    target = r / sigma
    lower = np.concatenate([[LOG_K_BOUNDS[0]], bounds[0]])
    upper = np.concatenate([[LOG_K_BOUNDS[1]], bounds[1]])
    # a column that is zero on every fitted observation (a surface absent from the training
    # cycles) is not determined: hold it at 0 (neutral)
    active = np.any(design != 0.0, axis=0)
    active[0] = True
    coefficients = np.zeros(design.shape[1])
    solution = lsq_linear(design[:, active], target, bounds=(lower[active], upper[active]),
                          method="bvls")
    coefficients[active] = solution.x
    residual = target - design @ coefficients
    chi2 = float(residual @ residual)
    dof = max(int(r.size - active.sum()), 1)
    covariance = np.full((design.shape[1], design.shape[1]), np.nan)
    normal = design[:, active].T @ design[:, active]
    try:
        inverse = np.linalg.inv(normal)
    except np.linalg.LinAlgError:
        inverse = np.linalg.pinv(normal)
    covariance[np.ix_(active, active)] = inverse * max(1.0, chi2 / dof)
    return LinearFit(coefficients, covariance, chi2, dof)
