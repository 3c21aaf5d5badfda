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

from diagnose.calibration import fit_factors
from diagnose.compare import Comparison, Residual, residual, simulated_matrix
from diagnose.replay import Car, ReplayPath, drive, replay_channels
from vehicle.effects import EFFECTS, AppliedEffect, Effect
from vehicle.simulation import RunError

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

    def residual(self, effects: Sequence[AppliedEffect] = (), car: Car | None = None
                 ) -> Residual | None:
        """Residual of a replay with ``effects`` (None if the replay blew up)."""
        self.evaluations += 1
        try:
            result = drive(self.replay, car or self.car, effects)
        except RunError:
            self.failures += 1
            return None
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


def fit_candidate(ev: Evaluator, cand: Candidate, *, max_evaluations: int | None = None
                  ) -> Fit:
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
                                    -np.ones(n), np.ones(n), np.zeros(n), step=0.05,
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
    energy = np.nanmean(res.smooth[:, list(keys)] ** 2, axis=1)
    hot = comp.use & (np.nan_to_num(energy) > level)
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
