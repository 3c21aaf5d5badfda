"""Hypotheses: each effect of the catalogue switched on, fitted on the fitting blocks and judged
on the held-out blocks of a recording.

An :class:`Evaluator` replays the recording on a car with a set of effects and returns the
residual with the sensor nuisance profiled out. A :class:`Fit` holds one hypothesis: its effect
(or pair), the fitted values with standard errors, and the held-out error before and after.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import lsq_linear

from diagnose.calibration import (
    CALIBRATED,
    ROBUST_SCALE,
    Calibration,
    apply,
    factor_bounds,
    fit_factors,
)
from diagnose.compare import Comparison, Residual, residual, simulated_matrix
from diagnose.replay import Car, ReplayPath, drive, replay_channels
from vehicle.effects import EFFECTS, AppliedEffect, Effect
from vehicle.simulation import RunError

#: Series that integrate a missing force (speeds): their rate locates it.
INTEGRATING = ("vx", "wheel_speed")
#: A local effect's stretch holds the residual above this share of its peak.
PEAK_SHARE = 0.2
#: Local effects are fitted on at most this many of the sections where their channels stand out.
MAX_LOCAL_SECTIONS = 2


@dataclass
class Evaluator:
    """Replays of one recording on one (calibrated) car, counted.

    Attributes
    ----------
    replay, comparison : ReplayPath, Comparison
    car : Car
    evaluations : int
        Replays run so far.
    """

    replay: ReplayPath
    comparison: Comparison
    car: Car
    evaluations: int = 0
    failures: int = 0
    last_run: object = field(default=None, repr=False)

    def residual(self, effects: Sequence[AppliedEffect] = (), car: Car | None = None
                 ) -> Residual | None:
        """Residual of a replay with ``effects`` (None if the replay blew up)."""
        self.evaluations += 1
        try:
            result = drive(self.replay, car or self.car, effects)
        except RunError:
            self.failures += 1
            return None
        self.last_run = result
        simulated = simulated_matrix(self.comparison,
                                     replay_channels(self.replay, result,
                                                     self.comparison.channels))
        return residual(self.comparison, simulated)

    def train_vector(self, res: Residual | None, keys: Sequence[int] | None = None
                     ) -> np.ndarray:
        """Least-squares vector of the fitting samples (large where the replay failed)."""
        comp = self.comparison
        if res is None:
            return np.full(int(comp.train.sum()) * len(keys or comp.keys), 1e3)
        values = res.values if keys is None else res.values[:, list(keys)]
        block = np.nan_to_num(values[comp.train], nan=0.0)
        return block.ravel() / np.sqrt(max(comp.train.sum(), 1))


def heldout_energy(comp: Comparison, res: Residual | None) -> np.ndarray:
    """Mean squared smoothed normalised residual per series on the held-out samples (1: the
    noise, :func:`diagnose.compare.smoothed`)."""
    if res is None:
        return np.full(len(comp.keys), np.inf)
    return np.nanmean(res.smooth[comp.test] ** 2, axis=0)


@dataclass
class Fit:
    """One hypothesis fitted and judged.

    Attributes
    ----------
    name : str
        Effect name, or two joined by ``+``.
    applied : list of AppliedEffect
        The effects at their fitted values.
    errors : dict
        ``effect.parameter[section]`` → standard error of the fitted value.
    train_cost : float
        Fitting-samples cost at the optimum.
    heldout : numpy.ndarray
        Held-out mean squared normalised residual per series after the fit.
    evaluations : int
    """

    name: str
    applied: list
    errors: dict
    train_cost: float
    heldout: np.ndarray
    evaluations: int
    n_parameters: int
    residual: Residual | None = field(default=None, repr=False)


def _to_value(p, neutral: float, u: float) -> float:
    return neutral + u * ((p.upper - neutral) if u >= 0.0 else (neutral - p.lower))


def _half_range(p, neutral: float, u: float) -> float:
    return (p.upper - neutral) if u >= 0.0 else (neutral - p.lower)


@dataclass(frozen=True)
class Candidate:
    """What one hypothesis fits: effects (with sections or wheel fixed) whose parameters are
    free, named."""

    name: str
    templates: tuple[AppliedEffect, ...]

    def parameters(self) -> list[tuple[int, str]]:
        """``(template index, parameter name)`` of every free parameter."""
        return [(i, p.name) for i, t in enumerate(self.templates)
                for p in EFFECTS.get(t.name).parameters]


def fit_candidate(ev: Evaluator, cand: Candidate, *, max_evaluations: int | None = None,
                  start: np.ndarray | None = None) -> Fit:
    """Least squares of the candidate's parameters on the fitting samples (normalised
    coordinates: -1, 0, 1 at the lower bound, the neutral value and the upper bound)."""
    free = cand.parameters()
    effects = [EFFECTS.get(t.name) for t in cand.templates]

    def build(u: np.ndarray) -> list[AppliedEffect]:
        values: list[dict] = [dict() for _ in cand.templates]
        for (i, name), ui in zip(free, u, strict=True):
            p = effects[i].parameter(name)
            values[i][name] = _to_value(p, effects[i].neutral[name], float(ui))
        return [AppliedEffect(t.name, values[i], t.sections, t.option)
                for i, t in enumerate(cand.templates)]

    last: dict = {}

    def objective(u: np.ndarray) -> np.ndarray:
        res = ev.residual(build(u))
        last[tuple(np.round(u, 12))] = res
        return ev.train_vector(res)

    start_count = ev.evaluations
    n = len(free)
    u, err_u, cost, _ = fit_factors(objective, [f"{i}.{nm}" for i, nm in free],
                                    -np.ones(n), np.ones(n),
                                    np.zeros(n) if start is None else np.clip(start, -1, 1),
                                    step=0.05,
                                    max_evaluations=max_evaluations or (4 + 3 * n))
    applied = build(u)
    res = last.get(tuple(np.round(u, 12)))
    if res is None:
        res = ev.residual(applied)
    errors = {}
    for (i, name), ui, ei in zip(free, u, err_u, strict=True):
        p = effects[i].parameter(name)
        key = f"{cand.templates[i].name}.{name}"
        if cand.templates[i].sections:
            key += "[" + ",".join(map(str, cand.templates[i].sections)) + "]"
        errors[key] = float(ei * _half_range(p, effects[i].neutral[name], float(ui)))
    return Fit(cand.name, applied, errors, cost, heldout_energy(ev.comparison, res),
               ev.evaluations - start_count, n, res)


def _probe_u(effect: Effect, name: str) -> float:
    """The effect's typical value of ``name`` in the normalised coordinate (-1, 0, 1 at the
    lower bound, neutral, upper bound)."""
    p = effect.parameter(name)
    neutral = effect.neutral[name]
    value = effect.probe[name]
    half = (p.upper - neutral) if value >= neutral else (neutral - p.lower)
    return (value - neutral) / half


def calibration_columns(ev: Evaluator, nominal: Car, calibration: Calibration,
                        baseline: Residual, plausible: bool, step: float = 0.02
                        ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The fitting residual's sensitivity to each calibration factor at ``calibration``
    (one replay each), with how far each factor may move within its bounds
    (:func:`diagnose.calibration.factor_bounds`), for :func:`screen` to refit the calibration
    with the effect."""
    names = [p.name for p in CALIBRATED]
    r0 = ev.train_vector(baseline)
    x0 = np.array([calibration.factors[n] for n in names])
    lower, upper = factor_bounds(plausible)
    columns = []
    for k, _name in enumerate(names):
        h = step if x0[k] + step <= upper[k] else -step
        x = x0.copy()
        x[k] += h
        car = apply(nominal, dict(zip(names, map(float, x), strict=True)))
        columns.append((ev.train_vector(ev.residual(car=car)) - r0) / h)
    return np.stack(columns, axis=1), np.minimum(lower - x0, 0.0), np.maximum(upper - x0, 0.0)


def screen(ev: Evaluator, baseline: Residual, cand: Candidate,
           calibration: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
           ) -> tuple[float, np.ndarray]:
    """Cost reduction on the fitting samples a linearised fit of ``cand`` predicts, and the
    parameters (normalised) it predicts.

    One replay per parameter, at the effect's typical value (its ``probe``: an effect that only
    shows near the tyres' limit, as a road's lower grip, would show nothing a small step away
    from neutral), gives the secant Jacobian; the Gauss-Newton step from neutral and the
    quadratic model give the predicted cost. With ``calibration`` (from
    :func:`calibration_columns`) the calibration factors are refitted with the effect, within
    their bounds, and the reduction is against the calibration refitted alone: an effect the
    calibration had taken up is then screened for what it explains with the car given back;
    the predicted calibration steps then follow the parameters in the returned vector.
    """
    r0 = ev.train_vector(baseline)
    columns = []
    free = cand.parameters()
    for i, name in free:
        values: list[dict] = []
        for _j, t in enumerate(cand.templates):
            e = EFFECTS.get(t.name)
            values.append({p.name: e.neutral[p.name] for p in e.parameters})
        e = EFFECTS.get(cand.templates[i].name)
        p = e.parameter(name)
        step = _probe_u(e, name)
        values[i][name] = _to_value(p, e.neutral[name], step)
        applied = [AppliedEffect(t.name, values[j], t.sections, t.option)
                   for j, t in enumerate(cand.templates)]
        columns.append((ev.train_vector(ev.residual(applied)) - r0) / step)
    jac = np.stack(columns, axis=1)
    if calibration is not None:
        cal_jac, cal_lower, cal_upper = calibration
        alone = lsq_linear(cal_jac, -r0, bounds=(cal_lower, cal_upper)).x
        refitted = r0 + cal_jac @ alone
        n = jac.shape[1]
        joint = lsq_linear(np.hstack((jac, cal_jac)), -r0,
                           bounds=(np.concatenate((-np.ones(n), cal_lower)),
                                   np.concatenate((np.ones(n), cal_upper)))).x
        predicted = r0 + np.hstack((jac, cal_jac)) @ joint
        return float(refitted @ refitted - predicted @ predicted), joint
    delta, *_ = np.linalg.lstsq(jac, -r0, rcond=None)
    delta = np.clip(delta, -1.0, 1.0)
    predicted = r0 + jac @ delta
    return float(r0 @ r0 - predicted @ predicted), delta


def candidates(ev: Evaluator, baseline: Residual, effect: Effect) -> list[Candidate]:
    """The ways an effect can be fitted to this recording: one per wheel for a wheel option,
    on the sections where its channels stand out for a local effect."""
    if effect.options:
        return [Candidate(f"{effect.name}[{o}]", (AppliedEffect(effect.name, {}, (), o),))
                for o in effect.options]
    if not effect.local:
        return [Candidate(effect.name, (AppliedEffect(effect.name, {}),))]
    comp = ev.comparison
    keys = [j for j, k in enumerate(comp.keys) if k.split("[")[0] in effect.shows_in]
    if not keys:
        return []
    spans = mismatch_spans(comp, baseline, keys)[:MAX_LOCAL_SECTIONS]
    if not spans:
        return []
    single = [Candidate(f"{effect.name}[{a:.0f}-{b:.0f} m]",
                        (AppliedEffect(effect.name, {}, ev.replay.cells_in(a, b)),))
              for a, b, _ in spans]
    if len(spans) > 1:
        single.append(Candidate(
            f"{effect.name}[" + ", ".join(f"{a:.0f}-{b:.0f} m" for a, b, _ in spans) + "]",
            tuple(AppliedEffect(effect.name, {}, ev.replay.cells_in(a, b))
                  for a, b, _ in spans)))
    return single


def mismatch_spans(comp: Comparison, res: Residual, keys: Sequence[int], *,
                   level: float = 4.0, gap: float = 20.0, shortest: float = 20.0
                   ) -> list[tuple[float, float, float]]:
    """Stretches of path where the smoothed residual of series ``keys`` stands above
    ``level`` (mean square over the series), as ``(s0, s1, weight)``, heaviest first."""
    columns = []
    for j in keys:
        series = res.smooth[:, j]
        if comp.keys[j].split("[")[0] in INTEGRATING:
            # a speed gains while the force is missing and keeps what it gained: its rate
            # shows where the force acts, scaled to unit spread
            rate = np.gradient(np.nan_to_num(series), comp.time)
            spread = np.nanmedian(np.abs(rate[comp.use])) / 0.6745
            series = rate / spread if spread > 0 else rate * 0.0
        columns.append(series)
    energy = np.nan_to_num(np.nanmean(np.stack(columns, axis=1) ** 2, axis=1))
    # where it stands out: above the noise, and within a few times of its peak (a mismatch
    # spread thinly over the whole recording is not where a local effect acts)
    peak = float(np.max(energy[comp.use])) if comp.use.any() else 0.0
    hot = comp.use & (energy > max(level, PEAK_SHARE * peak))
    spans: list[list[float]] = []
    for i in np.flatnonzero(hot):
        s = float(comp.s[i])
        if spans and s - spans[-1][1] <= gap:
            spans[-1][1] = s
            spans[-1][2] += float(energy[i])
        else:
            spans.append([s, s, float(energy[i])])
    out = [(a, b, w) for a, b, w in spans if b - a >= shortest]
    return sorted(out, key=lambda x: -x[2])


def refit_jointly(ev: Evaluator, nominal: Car, calibration: Calibration, fit: Fit, *,
                  max_evaluations: int = 12, plausible: bool = False
                  ) -> tuple[Fit, Calibration]:
    """The calibration factors and the hypothesis' parameters fitted together, from where
    each was fitted alone; the evaluator's car is left at the new calibration (its factors
    within :func:`diagnose.calibration.factor_bounds` of ``plausible``)."""
    names = [p.name for p in CALIBRATED]
    effects = [EFFECTS.get(a.name) for a in fit.applied]
    free = [(i, p.name) for i, e in enumerate(effects) for p in e.parameters]
    n_cal = len(names)
    cal_lower, cal_upper = factor_bounds(plausible)
    lower = np.concatenate((cal_lower, [p.lower for e in effects for p in e.parameters]))
    upper = np.concatenate((cal_upper, [p.upper for e in effects for p in e.parameters]))
    start = np.array([calibration.factors[n] for n in names]
                     + [fit.applied[i].values[nm] for i, nm in free])
    start = np.clip(start, lower, upper)
    scale = upper - lower

    def build(x: np.ndarray) -> tuple[Car, list[AppliedEffect]]:
        values: list[dict] = [dict() for _ in fit.applied]
        for (i, nm), xi in zip(free, x[n_cal:], strict=True):
            values[i][nm] = float(xi)
        applied = [AppliedEffect(a.name, values[i], a.sections, a.option)
                   for i, a in enumerate(fit.applied)]
        return apply(nominal, dict(zip(names, map(float, x[:n_cal]), strict=True))), applied

    def objective(z: np.ndarray) -> np.ndarray:
        car, applied = build(lower + z * scale)
        return ev.train_vector(ev.residual(applied, car=car))

    before = ev.evaluations
    z, err_z, cost, _ = fit_factors(objective, [f"p{i}" for i in range(start.size)],
                                    np.zeros(start.size), np.ones(start.size),
                                    (start - lower) / scale, max_evaluations=max_evaluations,
                                    loss="soft_l1", f_scale=ROBUST_SCALE)
    x = lower + z * scale
    errors_x = err_z * scale
    car, applied = build(x)
    ev.car = car
    res = ev.residual(applied)
    errors = {}
    for _k, ((i, nm), e) in enumerate(zip(free, errors_x[n_cal:], strict=True)):
        key = f"{fit.applied[i].name}.{nm}"
        if fit.applied[i].sections:
            key += "[" + ",".join(map(str, fit.applied[i].sections)) + "]"
        errors[key] = float(e)
    cal = Calibration(dict(zip(names, map(float, x[:n_cal]), strict=True)),
                      dict(zip(names, map(float, errors_x[:n_cal]), strict=True)), cost,
                      calibration.evaluations + ev.evaluations - before)
    return Fit(fit.name, applied, errors, cost, heldout_energy(ev.comparison, res),
               fit.evaluations + ev.evaluations - before, fit.n_parameters, res), cal
