"""The diagnosis of wear measurements: mass loss per wheel and cycle against the wear chain.

1. The model's wear per unit distance of each wheel over each cycle
   (:mod:`diagnose.wear_prediction`) is compared with the measured one in log space.
2. **Calibration**: one abrasion factor ``k`` on the wear law's coefficient (never known for a
   real compound) is fitted first, by weighted least squares of ``log(measured / predicted)``,
   with its standard error.
3. **Noise**: each log ratio's noise is the relative error of the measurement
   (:data:`RELATIVE_NOISE`, or what repeated cycles on the same track show, or what the
   recording's attribute ``wear_relative_noise`` states) combined with the weighing
   resolution over the mass lost (:data:`WEIGHING_RESOLUTION`).
4. **Mismatch**: the calibrated residual's chi-square against the noise; below significance
   :data:`SIGNIFICANCE` the measurements are consistent with the model.
5. **Hypotheses** (:data:`diagnose.wear_hypotheses.WEAR_HYPOTHESES`) are fitted jointly with
   the calibration on some cycles and judged on held-out ones (leave one cycle out, or
   :data:`MAX_FOLDS` folds of interleaved cycles when there are more); one explains the
   mismatch when it cuts the held-out error by :data:`diagnose.diagnosis.EXPLAINS` or more
   (less :data:`diagnose.diagnosis.PER_PARAMETER` per parameter), as in the vehicle
   diagnosis; pairs of the best when none does.
6. A verdict in words: consistent; what was left out, where it shows and its values; or not
   explained, with what the residual follows (wheel position, the cycles' severity, speed).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from diagnose.diagnosis import EXPLAINS, PAIR_GAIN, PER_PARAMETER
from diagnose.wear_hypotheses import (
    FRONT,
    LEFT,
    WEAR_HYPOTHESES,
    LinearFit,
    WearData,
    WearHypothesis,
    fit,
    surface_names,
)
from toolbox.parameter import Parameter

RELATIVE_NOISE = Parameter(
    "wear_relative_noise", "1", 0.005, 1.0,
    "relative standard error of a measured wear rate per wheel and cycle (weighing, tyre "
    "conditioning, the driver and the weather between repeats); default 0.10",
    "a stated default, of the order of the scatter between repeated road cycles weighed "
    "tyre by tyre (an assumption, not a measured figure): the recording's attribute "
    "wear_relative_noise, or the scatter of its repeated cycles, overrides it")
WEIGHING_RESOLUTION = Parameter(
    "weighing_resolution", "kg", 0.0, 0.1,
    "standard error of weighing one tyre (or its mass loss); default 0.001 kg",
    "a tyre-and-wheel of 10-25 kg weighed on a platform balance of 0.1-1 g readability; the "
    "recording's attribute weighing_resolution_kg overrides it")
DEFAULT_RELATIVE_NOISE = 0.10
DEFAULT_WEIGHING_RESOLUTION = 1e-3  # kg
#: Chance of the calibrated residual's chi-square from noise alone below which it mismatches.
SIGNIFICANCE = 1e-3
#: Degrees of freedom of repeated cycles needed to take the noise from their scatter.
REPEATS_MIN_DOF = 4
#: Folds of interleaved cycles when there are more cycles than this (else leave one out).
MAX_FOLDS = 10
#: Fewest cycles for a hypothesis to be judged on held-out cycles.
MIN_CYCLES = 3
#: A measurement stands out where its normalised residual exceeds this.
STANDS_OUT = 2.5
#: Share of a term's explained variance for the residual to follow it (as the vehicle's).
FEATURE_SHARE = 0.05


@dataclass
class Noise:
    """The noise of the log ratios and where it came from."""

    sigma: np.ndarray
    relative: float
    resolution: float
    source: str


def measurement_noise(measured_mass: np.ndarray, tracks: tuple[str, ...], measured: np.ndarray,
                      *, relative: float | None = None, resolution: float | None = None,
                      attributes: dict | None = None) -> Noise:
    """Noise of ``log(measured rate)`` per cycle and wheel [-].

    ``sigma^2 = relative^2 + (resolution / mass)^2``. The relative error is, first found:
    ``relative`` (given by the user), the recording's attribute ``wear_relative_noise``, the
    scatter of log rates over cycles repeated on the same track (pooled, when they give at
    least :data:`REPEATS_MIN_DOF` degrees of freedom), else :data:`DEFAULT_RELATIVE_NOISE`.

    Parameters
    ----------
    measured_mass
        Mass lost per cycle and wheel [kg], ``(n_c, n_w)`` (rate times distance).
    tracks
        Track of each cycle (repeats share it).
    measured
        Measured rate [kg m-1], ``(n_c, n_w)``.
    relative, resolution
        Given by the user (None: from the recording or the defaults) [-], [kg].
    attributes
        The recording's global attributes.
    """
    attributes = attributes or {}
    if resolution is None:
        resolution = float(attributes.get("weighing_resolution_kg",
                                          DEFAULT_WEIGHING_RESOLUTION))
        WEIGHING_RESOLUTION.check(resolution, key="weighing_resolution_kg")
        res_source = ("recording attribute" if "weighing_resolution_kg" in attributes
                      else "default")
    else:
        res_source = "given"
    if relative is not None:
        source = "given"
    elif "wear_relative_noise" in attributes:
        relative = RELATIVE_NOISE.check(float(attributes["wear_relative_noise"]),
                                        key="wear_relative_noise")
        source = "recording attribute wear_relative_noise"
    else:
        relative, dof = repeat_scatter(tracks, measured)
        if relative is not None and dof >= REPEATS_MIN_DOF:
            relative = max(relative, RELATIVE_NOISE.lower)
            source = f"scatter of repeated cycles ({dof} degrees of freedom)"
        else:
            relative = DEFAULT_RELATIVE_NOISE
            source = "default (no repeated cycles to estimate it from)"
    mass = np.maximum(np.abs(measured_mass), 1e-12)
    sigma = np.sqrt(relative ** 2 + (resolution / mass) ** 2)
    return Noise(sigma, float(relative), float(resolution),
                 f"relative {relative:.3g}: {source}; weighing {resolution * 1e3:.3g} g: "
                 f"{res_source}")


def repeat_scatter(tracks: tuple[str, ...], measured: np.ndarray) -> tuple[float | None, int]:
    """Pooled standard deviation of ``log(rate)`` within cycles on the same track, per wheel,
    and its degrees of freedom (None, 0 without repeats)."""
    squares, dof = 0.0, 0
    with np.errstate(divide="ignore", invalid="ignore"):
        logs = np.log(measured)
    for track in dict.fromkeys(tracks):
        rows = [i for i, t in enumerate(tracks) if t == track]
        if len(rows) < 2:
            continue
        for w in range(measured.shape[1]):
            values = logs[rows, w]
            values = values[np.isfinite(values)]
            if values.size >= 2:
                squares += float(np.sum((values - values.mean()) ** 2))
                dof += values.size - 1
    return (math.sqrt(squares / dof), dof) if dof else (None, 0)


# --- fitting and judging -----------------------------------------------------------------
@dataclass
class Hypothesis:
    """A hypothesis fitted on all cycles and judged on held-out ones."""

    name: str
    entries: tuple[tuple[WearHypothesis, str], ...]
    full: LinearFit
    heldout_z: np.ndarray
    heldout_error: float
    reduction: float = float("nan")
    n_parameters: int = 0

    @property
    def score(self) -> float:
        """Held-out error reduction less the penalty per parameter."""
        return self.reduction - PER_PARAMETER * self.n_parameters


def _design(data: WearData, entries) -> tuple[np.ndarray, tuple[np.ndarray, np.ndarray]]:
    parts = [h.columns(data, option) for h, option in entries]
    bounds = [h.bounds(data, option) for h, option in entries]
    columns = np.concatenate(parts, axis=-1) if parts else np.zeros(data.measured.shape + (0,))
    lower = np.concatenate([b[0] for b in bounds]) if bounds else np.zeros(0)
    upper = np.concatenate([b[1] for b in bounds]) if bounds else np.zeros(0)
    return columns, (lower, upper)


def folds(n_cycles: int) -> list[np.ndarray]:
    """Held-out cycle sets: each cycle alone, or :data:`MAX_FOLDS` interleaved sets."""
    k = min(n_cycles, MAX_FOLDS)
    return [np.arange(n_cycles)[i::k] for i in range(k)]


def judge(data: WearData, name: str,
          entries: tuple[tuple[WearHypothesis, str], ...]) -> Hypothesis:
    """Fit a hypothesis (with the calibration) on all cycles, and on each fold's others to
    predict its held-out cycles; the held-out normalised residuals and their RMS."""
    columns, bounds = _design(data, entries)
    valid, r, sigma = data.valid, data.ratio, data.sigma
    full = fit(r[valid], sigma[valid], columns[valid], bounds)
    z = np.full(r.shape, np.nan)
    for held in folds(len(data.cycles)):
        train = valid.copy()
        train[held] = False
        test = np.zeros_like(valid)
        test[held] = valid[held]
        if train.sum() < 2 or not test.any():
            continue
        part = fit(r[train], sigma[train], columns[train], bounds)
        model = part.coefficients[0] + columns[test] @ part.coefficients[1:]
        z[test] = (r[test] - model) / sigma[test]
    error = float(np.sqrt(np.nanmean(z ** 2))) if np.isfinite(z).any() else float("nan")
    return Hypothesis(name, tuple(entries), full, z, error, n_parameters=columns.shape[-1])


def candidates(data: WearData, names: list[str] | None) -> list[tuple[str, tuple]]:
    """Every (name, entries) to try: each hypothesis with each of its options."""
    out = []
    for name in names or [n for n in WEAR_HYPOTHESES.names() if n != "none"]:
        hypothesis = WEAR_HYPOTHESES.get(name, key="--effects")
        for option in hypothesis.options(data):
            columns = hypothesis.columns(data, option)[data.valid]
            # a column constant over the measurements is the abrasion factor again (an axle
            # share with one axle weighed, the severity of cycles all alike): not told apart
            if columns.shape[0] < 2 or np.any(np.ptp(columns, axis=0) <= 1e-12):
                continue
            label = f"{name}[{option}]" if option else name
            out.append((label, ((hypothesis, option),)))
    return out


# --- the diagnosis -----------------------------------------------------------------------
@dataclass
class WearDiagnosis:
    """What :func:`diagnose_wear` found (fields as ``diagnosis.json``)."""

    verdict: str
    mechanism: str | None
    outcome: str
    locations: list
    parameters: dict
    heldout_error_before: float
    heldout_error_after: float
    calibration: dict
    noise: Noise
    chi2: float
    dof: int
    p_value: float
    ranking: list
    features: list
    data: WearData = field(repr=False)
    predicted_before: np.ndarray = field(repr=False)
    predicted_after: np.ndarray = field(repr=False)
    z_before: np.ndarray = field(repr=False)
    z_after: np.ndarray = field(repr=False)


def _chi2_p(chi2: float, dof: int) -> float:
    from scipy.stats import chi2 as distribution

    return float(distribution.sf(chi2, max(dof, 1)))


def _parameters(h: Hypothesis, data: WearData) -> dict:
    """Fitted values with standard errors in their physical form."""
    out, j = {}, 1
    for entry, option in h.entries:
        names = [p.name for p in entry.parameters]
        n = entry.columns(data, option).shape[-1]
        labels = surface_names(data) if entry.name == "surface_abrasiveness" else [option] * n
        for k in range(n):
            p = entry.parameters[min(k, len(names) - 1)]
            log = entry.logarithmic[min(k, len(entry.logarithmic) - 1)]
            theta = float(h.full.coefficients[j])
            se = float(np.sqrt(h.full.covariance[j, j]))
            value = math.exp(theta) if log else theta
            error = value * se if log else se
            key = f"{entry.name}.{p.name}" + (f"[{labels[k]}]" if labels[k] else "")
            out[key] = {"value": value, "error": error, "unit": p.unit,
                        "wheel": option if entry.name == "wheel_factor" else None,
                        "surface": labels[k] if entry.name == "surface_abrasiveness" else None}
            j += 1
    return out


def _fitted(h: Hypothesis, data: WearData) -> np.ndarray:
    """Log ratio the hypothesis' full fit gives per cycle and wheel (calibration included)."""
    columns, _ = _design(data, h.entries)
    return h.full.coefficients[0] + columns @ h.full.coefficients[1:]


def _locations(data: WearData, z_before: np.ndarray, z_after: np.ndarray | None,
               effect: np.ndarray | None = None) -> list:
    """Where it shows: with a verdict, the measurements the mechanism moves by the noise or
    more (``effect``: its log change); without, those that stand out before any fit."""
    out = []
    for c, cycle in enumerate(data.cycles):
        for w, wheel in enumerate(data.wheels):
            zb = z_before[c, w]
            za = None if z_after is None else z_after[c, w]
            if not np.isfinite(zb):
                continue
            if effect is None and abs(zb) < STANDS_OUT:
                continue
            if effect is not None and abs(effect[c, w]) < data.sigma[c, w]:
                continue
            out.append({"cycle": cycle, "wheel": wheel, "z_before": round(float(zb), 2),
                        "z_after": None if za is None else round(float(za), 2),
                        "measured_mg_per_km": round(float(data.measured[c, w]) * 1e9, 2)})
    out.sort(key=lambda x: -abs(x["z_before"]))
    return out


def _where(locations: list, data: WearData) -> str:
    """Where it shows, in words: wheels with the cycles they stand out in."""
    if not locations:
        return "spread over all wheels and cycles, none alone above the noise"
    by_wheel: dict[str, list[str]] = {}
    for loc in locations:
        by_wheel.setdefault(loc["wheel"], []).append(loc["cycle"])
    parts = []
    for wheel in data.wheels:
        if wheel in by_wheel:
            cycles = by_wheel[wheel]
            parts.append(f"{wheel} (" + ("all cycles" if len(cycles) == len(data.cycles)
                                         else "cycles " + ", ".join(cycles)) + ")")
    return "; ".join(parts)


def features(data: WearData, residual: np.ndarray) -> list[dict]:
    """What the calibrated residual follows: a greedy orthogonal matching pursuit (weighted by
    the noise) over wheel position, the cycles' severity and speed, the predicted level and
    each wheel; terms taken while each adds :data:`FEATURE_SHARE` of its variance."""
    valid = data.valid
    n_c, n_w = data.measured.shape
    front = np.array([1.0 if w in FRONT else -1.0 for w in data.wheels])
    left = np.array([1.0 if w in LEFT else -1.0 for w in data.wheels])
    with np.errstate(divide="ignore"):
        library = {
            "front vs rear wheels": np.broadcast_to(front, (n_c, n_w)),
            "left vs right wheels": np.broadcast_to(left, (n_c, n_w)),
            "cycle severity (log mean |a|)": np.repeat(
                np.log(np.maximum(data.severity, 1e-3))[:, None], n_w, axis=1),
            "cycle mean speed": np.repeat(data.speed[:, None], n_w, axis=1),
            "predicted wear level (log)": np.log(data.predicted),
            **{f"wheel {w}": np.broadcast_to((np.arange(n_w) == k).astype(float), (n_c, n_w))
               for k, w in enumerate(data.wheels)},
        }
    weight = 1.0 / data.sigma[valid]
    target = (residual[valid] - np.average(residual[valid], weights=weight ** 2)) * weight
    total = float(target @ target)
    if not total > 0:
        return []
    chosen: list[str] = []
    basis = [np.ones(valid.sum()) * weight]
    left_over = target.copy()
    out = []
    while len(chosen) < 4:
        best, best_gain = None, 0.0
        for name, values in library.items():
            if name in chosen:
                continue
            column = np.asarray(values)[valid] * weight
            if not np.all(np.isfinite(column)):
                continue
            design = np.column_stack([*basis, column])
            coefficients, *_ = np.linalg.lstsq(design, target, rcond=None)
            rest = target - design @ coefficients
            gain = (float(left_over @ left_over) - float(rest @ rest)) / total
            if gain > best_gain:
                best, best_gain = name, gain
        if best is None or best_gain < FEATURE_SHARE:
            break
        chosen.append(best)
        basis.append(np.asarray(library[best])[valid] * weight)
        design = np.column_stack(basis)
        coefficients, *_ = np.linalg.lstsq(design, target, rcond=None)
        left_over = target - design @ coefficients
        out.append({"feature": best, "share": round(best_gain, 3),
                    "sign": "+" if coefficients[-1] > 0 else "-"})
    return out


def diagnose_wear(data: WearData, noise: Noise, *, hypotheses: list[str] | None = None
                  ) -> WearDiagnosis:
    """Diagnose wear measurements against the model (see the module docstring).

    Parameters
    ----------
    data
        Measured and predicted wear per cycle and wheel (``sigma`` the noise's).
    noise
        Where the noise came from (for the report).
    hypotheses
        Names to try (default: the whole catalogue but ``none``).
    """
    if not data.valid.any():
        raise ValueError("no cycle and wheel with both a measurement and a prediction")
    base = judge(data, "none", ())
    k_log = float(base.full.coefficients[0])
    k_se = float(np.sqrt(base.full.covariance[0, 0]))
    calibration = {"abrasion_factor": {"value": math.exp(k_log), "error": math.exp(k_log) * k_se,
                                       "unit": "1"}}
    r = data.ratio
    z_before = np.where(data.valid, (r - k_log) / data.sigma, np.nan)
    chi2, dof = base.full.chi2, base.full.dof
    p = _chi2_p(chi2, dof)
    mismatch = p < SIGNIFICANCE
    before = base.heldout_error
    judged: list[Hypothesis] = []
    enough = len(data.cycles) >= MIN_CYCLES and np.isfinite(before)
    if mismatch and enough:
        for name, entries in candidates(data, hypotheses):
            h = judge(data, name, entries)
            h.reduction = 1.0 - h.heldout_error / before if before > 0 else 0.0
            judged.append(h)
        judged.sort(key=lambda h: -h.score)
    chosen = judged[0] if judged and judged[0].score >= EXPLAINS else None
    if judged and chosen is None:
        tops, seen = [], set()
        for h in judged:
            root = h.entries[0][0].name
            if root not in seen:
                seen.add(root)
                tops.append(h)
            if len(tops) == 3:
                break
        pairs = []
        for a in range(len(tops)):
            for b in range(a + 1, len(tops)):
                pair = judge(data, f"{tops[a].name}+{tops[b].name}",
                             tops[a].entries + tops[b].entries)
                pair.reduction = 1.0 - pair.heldout_error / before if before > 0 else 0.0
                pairs.append(pair)
                if pair.score >= EXPLAINS and pair.score >= judged[0].score + PAIR_GAIN and (
                        chosen is None or pair.score > chosen.score):
                    chosen = pair
        judged = sorted(judged + pairs, key=lambda h: -h.score)
    ranking = [{"hypothesis": h.name, "heldout_error": round(h.heldout_error, 4),
                "heldout_error_before": round(before, 4), "reduction": round(h.reduction, 4),
                "parameters": h.n_parameters} for h in judged]
    predicted_before = data.predicted * math.exp(k_log)
    stats = (f"chi-square {chi2:.1f} over {dof} degrees of freedom, p = {p:.2g}")
    found: list = []
    if chosen is not None:
        fitted = _fitted(chosen, data)
        predicted_after = data.predicted * np.exp(fitted)
        z_after = np.where(data.valid, (r - fitted) / data.sigma, np.nan)
        parameters = _parameters(chosen, data)
        cal = float(chosen.full.coefficients[0])
        calibration["abrasion_factor_with_mechanism"] = {
            "value": math.exp(cal), "error": math.exp(cal) * float(
                np.sqrt(chosen.full.covariance[0, 0])), "unit": "1"}
        locations = _locations(data, z_before, z_after, fitted - cal)
        mechanism = "+".join(dict.fromkeys(e.name for e, _ in chosen.entries))
        after = chosen.heldout_error
        values = "; ".join(f"{key} = {v['value']:.4g}" + (f" +- {v['error']:.2g}"
                                                          if np.isfinite(v["error"]) else "")
                           for key, v in parameters.items())
        physics = " ".join(dict.fromkeys(e.physics for e, _ in chosen.entries))
        names = " and ".join(dict.fromkeys(e.name.replace("_", " ") for e, _ in chosen.entries))
        verdict = (f"Left out of the model: {names} ({values}), with the abrasion factor "
                   f"{math.exp(cal):.3g}. {physics} It shows on {_where(locations, data)}. "
                   f"With it the held-out error falls from {before:.2f} to {after:.2f} "
                   "(noise units).")
        outcome = "explained"
    else:
        predicted_after = predicted_before
        z_after = z_before
        parameters = {}
        mechanism = None
        after = before
        locations = _locations(data, z_before, None) if mismatch else []
        k_text = (f"the abrasion factor calibrated to {math.exp(k_log):.3g} +- "
                  f"{math.exp(k_log) * k_se:.2g}")
        if mismatch:
            outcome = "unexplained"
            found = features(data, r - k_log)
            lead = "; ".join(f"{t['feature']} ({t['share']:.0%} of its variance, "
                             f"{t['sign']})" for t in found) or "no candidate feature"
            if not enough:
                closest = (f" With {len(data.cycles)} cycle(s) no hypothesis can be judged on "
                           f"held-out cycles (at least {MIN_CYCLES} are needed).")
            elif judged:
                closest = (f" The closest hypothesis, {judged[0].name}, cuts the held-out "
                           f"error by only {judged[0].reduction:.0%}.")
            else:
                closest = ""
            verdict = ("Not explained by the catalogue: with " + k_text + ", the measured "
                       f"wear stands above the noise ({stats}) on {_where(locations, data)}, "
                       f"and no hypothesis or pair explains it.{closest} The residual "
                       f"follows: {lead}.")
        else:
            outcome = "consistent"
            verdict = ("Consistent with the model: with " + k_text + ", the measured wear of "
                       f"every wheel and cycle lies within the noise ({stats}; noise "
                       f"{noise.source}).")
            if dof >= 5 and chi2 / dof < 0.5:
                verdict += (f" The scatter is {math.sqrt(chi2 / dof):.2g} times the noise "
                            "assumed: a smaller noise (--wear-noise) would judge more "
                            "sharply.")
    return WearDiagnosis(verdict, mechanism, outcome, locations, parameters, before, after,
                         calibration, noise, chi2, dof, p, ranking, found, data,
                         predicted_before, predicted_after, z_before, z_after)
