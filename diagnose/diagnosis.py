"""The diagnosis of a recording: calibrate, locate the mismatch, try every hypothesis, decide.

1. Replay the recording on the nominal car (:mod:`diagnose.replay`) and calibrate its uncertain
   parameters (:mod:`diagnose.calibration`); a calibration that strains a factor beyond what
   the car's file can be wrong by has taken up missing physics, and is done again within it.
2. Residuals per series, normalised by the recording's own noise; a series mismatches where
   its held-out residual stands above the noise by more than :data:`MISMATCH` (the replay's
   own floor, the scale a correct model reaches on noisy data).
3. Every effect of the catalogue (:mod:`vehicle.effects`) is fitted on the fitting blocks and
   judged on the held-out blocks; pairs of the best when no single one explains enough.
4. A verdict in words: the effect that explains the mismatch, with its fitted values and
   where it shows; or "not explained by the catalogue" with what the residual correlates
   with (:mod:`diagnose.features`); or "consistent with the model".
"""

from __future__ import annotations

import time as time_module
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from diagnose import compare
from diagnose.calibration import (
    CALIBRATED,
    PLAUSIBLE,
    UNCERTAINTY,
    Calibration,
    apply,
    calibrate,
    strain,
)
from diagnose.calibration import strained as strained_factors
from diagnose.features import Term, sparse_terms
from diagnose.floor import replay_floor
from diagnose.hypotheses import (
    Candidate,
    Evaluator,
    Fit,
    calibration_columns,
    candidates,
    fit_candidate,
    heldout_energy,
    refit_jointly,
    screen,
)
from diagnose.recording import Recording
from diagnose.replay import (
    CELL,
    Car,
    ReplayPath,
    comparable,
    refine_speed_target,
    replay_path,
)
from vehicle.effects import EFFECTS, AppliedEffect

#: A series mismatches when its held-out mean squared smoothed normalised residual exceeds
#: this (1 is the noise) ...
MISMATCH = 10.0
#: ... and exceeds the floor a correct model leaves (:func:`diagnose.floor.replay_floor`)
#: by this factor.
FLOOR_FACTOR = 3.0
#: A hypothesis explains the mismatch when it cuts the held-out error by at least this share.
EXPLAINS = 0.3
#: A pair must do better than its best member by this share of the error to be preferred.
PAIR_GAIN = 0.1
#: Penalty on the held-out error reduction per fitted parameter (prefers the simpler).
PER_PARAMETER = 0.02
#: Hypotheses fitted in full after the screening (each of a distinct effect).
FULL_FITS = 3
#: A hypothesis is judged on a mismatching series its fit changes by more than this share of
#: the series' held-out excess energy, whether or not its effect declares the channel.
MOVES = 0.1
#: Inputs of an inputs-mode replay, equal by construction, not compared.
INPUTS = ("steer",)


@dataclass
class Location:
    """A section where the mismatch shows (and, with a verdict, where the effect explains it).

    Attributes
    ----------
    label, kind : str
        Section label (S1, ...) and kind (straight, left turn, right turn).
    s0, s1 : float
        Extent along the path [m].
    t0, t1 : float
        Time span in the recording [s].
    series : list of str
        Series that stand out there.
    share : float
        Share of the explained (or, without a verdict, of the whole) mismatch found there.
    p_value : float
        Chance of so large a residual from noise alone, smallest over its series.
    """

    label: str
    kind: str
    s0: float
    s1: float
    t0: float
    t1: float
    series: list
    share: float
    p_value: float


@dataclass
class Diagnosis:
    """What :func:`diagnose` found (fields as ``diagnosis.json``)."""

    verdict: str
    mechanism: str | None
    outcome: str
    locations: list
    parameters: dict
    heldout_error_before: float
    heldout_error_after: float
    calibration: Calibration
    ranking: list
    features: list
    mismatching: list
    regions: dict
    evaluations: int
    wall_time: float
    replay: ReplayPath = field(repr=False)
    comparison: compare.Comparison = field(repr=False)
    baseline: compare.Residual = field(repr=False)
    best: Fit | None = field(repr=False)
    simulated_before: np.ndarray = field(repr=False)
    simulated_after: np.ndarray = field(repr=False)
    #: series → held-out mean square smoothed normalised residual and the replay's floor
    energies: dict = field(default_factory=dict)
    #: every hypothesis fitted, with its held-out energy per series (for the benchmark's study
    #: of the decision rule)
    fits: list = field(default_factory=list, repr=False)
    #: factor → its free calibration, where that was strained
    #: (:func:`diagnose.calibration.strained`; the calibration then kept within
    #: :data:`diagnose.calibration.PLAUSIBLE` uncertainties of the file)
    strained: dict = field(default_factory=dict)


def excess(energy: np.ndarray, floor: np.ndarray) -> np.ndarray:
    """Energy above the replay's floor (at least the noise's 1)."""
    return np.maximum(energy - floor, 0.0) + 1.0


def _error(energy: np.ndarray, keys: Sequence[int]) -> float:
    """RMS normalised residual over series ``keys`` [noise units]."""
    if not len(keys):
        return float(np.sqrt(np.nanmean(energy)))
    return float(np.sqrt(np.nanmean(energy[list(keys)])))


def _reduction(before: float, after: float) -> float:
    return 1.0 - after / before if before > 0 else 0.0


def _simulated(ev: Evaluator, res: compare.Residual) -> np.ndarray:
    """The simulated series a residual came from (recorded + residual x noise, offsets in)."""
    comp = ev.comparison
    return comp.recorded + res.values * comp.noise


def _locations(comp: compare.Comparison, replay: ReplayPath, before: compare.Residual,
               after: compare.Residual | None, keys: Sequence[int]) -> list[Location]:
    """Sections that hold the explained mismatch (``after`` given) or the mismatch itself."""
    scores = compare.section_scores(comp, before, replay.sections)
    keys = list(keys) or list(range(len(comp.keys)))
    gain = []
    after_scores = compare.section_scores(comp, after, replay.sections) if after else None
    for k, sc in enumerate(scores):
        n = int((comp.use & (comp.section == k)).sum())
        e0 = np.nan_to_num(sc.energy[keys])
        e1 = np.nan_to_num(after_scores[k].energy[keys]) if after_scores else np.ones_like(e0)
        gain.append(float(np.sum(np.maximum(e0 - e1, 0.0))) * n)
    total = sum(gain)
    out = []
    if total <= 0.0:
        return out
    for k, sc in enumerate(scores):
        share = gain[k] / total
        p = float(np.nanmin(sc.p_value[keys])) if len(keys) else 1.0
        if share >= 0.15 and p < 1e-3:
            inside = comp.use & (comp.section == k)
            t = comp.time[inside] if inside.any() else np.array([np.nan])
            series = [comp.keys[j] for j in keys
                      if sc.energy[j] > MISMATCH and sc.p_value[j] < 1e-3]
            out.append(Location(sc.label, sc.kind, sc.s0, sc.s1, float(t[0]), float(t[-1]),
                                series, round(share, 3), p))
    return out


def _regions(comp: compare.Comparison, res: compare.Residual, keys: Sequence[int],
             rec_series: dict) -> dict:
    """Mean squared residual of the mismatching series by operating region (speed, lateral
    and longitudinal acceleration), on the compared samples."""
    out: dict = {}
    keys = list(keys) or list(range(len(comp.keys)))
    energy = np.nanmean(res.values[:, keys] ** 2, axis=1)
    for name, values, edges in (
            ("speed [m/s]", rec_series.get("vx"), (0, 10, 20, 30, 45, 70, 120)),
            ("|ay| [m/s2]", rec_series.get("ay"), (0, 1, 2, 4, 6, 9, 60)),
            ("ax [m/s2]", rec_series.get("ax"), (-60, -3, -1, -0.3, 0.3, 1, 3, 60))):
        if values is None:
            continue
        v = np.abs(values) if name.startswith("|") else values
        bins = []
        for lo, hi in zip(edges[:-1], edges[1:], strict=True):
            inside = comp.use & (v >= lo) & (v < hi)
            if inside.sum() >= 20:
                bins.append({"from": lo, "to": hi, "samples": int(inside.sum()),
                             "mean_square": round(float(np.nanmean(energy[inside])), 3)})
        out[name] = bins
    return out


def _series(comp: compare.Comparison) -> dict:
    return {k: comp.recorded[:, j] for j, k in enumerate(comp.keys)}


def _describe(fit: Fit, replay: ReplayPath) -> dict:
    """Fitted values with their standard errors, a local effect's stretch in metres."""
    out = {}
    cells = replay.cells
    for applied in fit.applied:
        effect = EFFECTS.get(applied.name)
        for name, value in applied.values.items():
            key = f"{applied.name}.{name}"
            if applied.sections:
                key += "[" + ",".join(map(str, applied.sections)) + "]"
            entry = {"value": value, "error": fit.errors.get(key, float("nan")),
                     "unit": effect.parameter(name).unit, "wheel": applied.option or None}
            shown = f"{applied.name}.{name}"
            if applied.sections:
                s0 = float(cells[min(applied.sections)])
                s1 = float(cells[max(applied.sections)] + CELL)
                entry.update(s_from_m=s0, s_to_m=s1)
                shown += f"[{s0:.0f}-{s1:.0f} m]"
            if applied.option:
                shown += f"[{applied.option}]"
            out[shown] = entry
    return out


def _verdict_text(fit: Fit, parameters: dict, locations: list[Location], before: float,
                  after: float) -> str:
    """The verdict in words: what was left out, its fitted values, where, before and after."""
    values = "; ".join(
        f"{key} = {v['value']:.4g}" + ("" if v["unit"] == "1" else f" {v['unit']}")
        + (f" +- {v['error']:.2g}" if np.isfinite(v["error"]) else "")
        for key, v in parameters.items())
    physics = " ".join(dict.fromkeys(EFFECTS.get(a.name).physics for a in fit.applied))
    names = " and ".join(dict.fromkeys(a.name.replace("_", " ") for a in fit.applied))
    where = ", ".join(f"{loc.label} ({loc.kind}, {loc.s0:.0f}-{loc.s1:.0f} m, "
                      f"t = {loc.t0:.1f}-{loc.t1:.1f} s)" for loc in locations) or \
        "throughout the recording"
    return (f"Left out of the model: {names} ({values}). {physics} It shows in {where}. With "
            f"it the held-out error falls from {before:.2f} to {after:.2f} (noise units).")


def _strain_text(strained: dict[str, float]) -> str:
    """What the free calibration took up, in words."""
    departures = strain(strained)
    said = ", ".join(f"{name.replace('_', ' ')} to {factor:.2f} of its file "
                     f"({abs(departures[name]):.1f} times the file's "
                     f"{UNCERTAINTY[name]:.0%} uncertainty)"
                     for name, factor in strained.items())
    return (f"Calibrated freely, the car took {said}: more than a car's file can be wrong by, "
            f"so the calibration had taken up physics the model lacks and was kept within "
            f"{PLAUSIBLE:g} uncertainties of the file.")


def diagnose(rec: Recording, car: Car, *, effects: Sequence[str] | None = None,
             progress: Callable[[str, int, int], None] | None = None,
             calibrate_first: bool = True, always_fit: bool = False) -> Diagnosis:
    """Diagnose a recording against a car (see the module docstring).

    Parameters
    ----------
    rec
        The recording (time, speed, and positions or yaw; steer to replay the inputs).
    car
        The nominal car.
    effects
        Effect names to try (default: the whole catalogue but ``none``).
    progress
        ``progress(stage, done, total)`` as hypotheses are fitted.
    calibrate_first
        Fit the calibration factors first (off: judge the nominal car as it is).
    always_fit
        Fit the hypotheses even when no series mismatches (the verdict stays "consistent";
        the fits are kept in :attr:`Diagnosis.fits` for a study of the decision rule).
    """
    started = time_module.perf_counter()
    replay = replay_path(rec)
    channels = [c for c in comparable(rec)
                if not (replay.mode == "inputs" and c in INPUTS)]
    comp = compare.prepare(rec, replay, channels, car.vehicle)
    ev = Evaluator(replay, comp, car)
    strained: dict[str, float] = {}
    if calibrate_first:
        def residual_of(c: Car) -> np.ndarray:
            return ev.train_vector(ev.residual(car=c))

        cal = calibrate(residual_of, car)
        strained = strained_factors(cal.factors)
        if strained:
            # the free fit took up with the car's factors what the model lacks: calibrated
            # again within the file's uncertainty, the missing physics shows in the residual
            cal = calibrate(residual_of, car, plausible=True)
    else:
        cal = Calibration({p.name: 1.0 for p in CALIBRATED},
                          {p.name: 0.0 for p in CALIBRATED}, float("nan"), 0)
    ev.car = apply(car, cal.factors)
    # the speed target's v r term from the calibrated car (the compared samples stay)
    replay = ev.replay = refine_speed_target(rec, replay, ev.car)
    baseline = ev.residual()
    if baseline is None:
        raise RuntimeError("the calibrated car cannot replay the recording")
    # the noise the replay itself carries from noisy inputs counts as noise from here on
    comp = compare.with_replay_noise(comp, comp.recorded + baseline.values * comp.noise)
    ev.comparison = comp
    baseline = ev.residual()
    floor = replay_floor(rec, comp, ev.last_run, ev.car)
    ev.evaluations += 2
    raw0 = heldout_energy(comp, baseline)
    # what stands above the floor a correct model would leave is the mismatch
    energy0 = excess(raw0, floor)
    mismatching = [j for j in range(len(comp.keys))
                   if raw0[j] > MISMATCH and raw0[j] > FLOOR_FACTOR * floor[j]]
    before = _error(energy0, mismatching)
    names = list(effects) if effects is not None else [n for n in EFFECTS.names()
                                                        if n != "none"]
    fits: list[Fit] = []
    fit_calibrations: dict[int, Calibration] = {}  # the car each fit was made on
    screened: list[tuple[float, Candidate, np.ndarray]] = []
    if mismatching or always_fit:
        cands = [c for n in names for c in candidates(ev, baseline, EFFECTS.get(n))]
        # where the calibration was strained, each effect is screened with it refitted
        columns = (calibration_columns(ev, car, cal, baseline, plausible=True)
                   if strained else None)
        # every candidate screened by a linearised fit, the most promising fitted in full
        for i, cand in enumerate(cands):
            if progress:
                progress("hypotheses", i, len(cands) + FULL_FITS)
            screened.append((*screen(ev, baseline, cand, columns), cand))
        screened.sort(key=lambda x: -x[0])
        kept, seen = [], set()
        for gain, estimate, cand in screened:
            effect_name = cand.templates[0].name
            if effect_name not in seen and gain > 0.0:
                seen.add(effect_name)
                kept.append((cand, estimate))
            if len(kept) == FULL_FITS:
                break
        for i, (cand, estimate) in enumerate(kept):
            if progress:
                progress("hypotheses", len(cands) + i, len(cands) + FULL_FITS)
            n_free = len(cand.parameters())
            start_cal = cal
            if columns is not None:
                # on the car the joint screening gave back what the calibration had taken up
                start_cal = replace(cal, factors={
                    p.name: cal.factors[p.name] + float(step)
                    for p, step in zip(CALIBRATED, estimate[n_free:], strict=True)})
                ev.car = apply(car, start_cal.factors)
            # from where the screening's linear fit puts it (an effect flat at neutral, as a
            # road's grip below the limit, gives a least-squares start nowhere to go)
            fits.append(fit_candidate(ev, cand, start=estimate[:n_free]))
            fit_calibrations[id(fits[-1])] = start_cal
            ev.car = apply(car, cal.factors)
        if progress:
            progress("hypotheses", len(cands) + FULL_FITS, len(cands) + FULL_FITS)

    def judged(fit: Fit) -> list[int]:
        """The mismatching series a hypothesis' physics acts on: its effects' declared
        channels, and those its fit moves by more than :data:`MOVES` of their excess energy
        (the couplings no list declares: a carcass that lags in a turn changes the cornering
        drag the driver's pedal works against)."""
        acts = {c for a in fit.applied for c in EFFECTS.get(a.name).shows_in}
        moved = np.abs(excess(fit.heldout, floor) - energy0) > MOVES * energy0
        return [j for j in mismatching if comp.keys[j].split("[")[0] in acts or moved[j]]

    def score(fit: Fit) -> float:
        keys = judged(fit)
        after_all = _error(excess(fit.heldout, floor), mismatching)
        if not keys or after_all > 1.02 * before:
            return -1.0  # acts on nothing that mismatches, or worsens the whole
        return _reduction(_error(energy0, keys), _error(excess(fit.heldout, floor), keys)) \
            - PER_PARAMETER * fit.n_parameters

    fits.sort(key=score, reverse=True)
    # each hypothesis fitted in full is refitted jointly with the calibration: what the
    # calibration took of the effect before it was modelled (a yaw offset taken up by the
    # tyre's lateral factor and the load distribution) is given back
    calibrations = {id(f): fit_calibrations.get(id(f), cal) for f in fits}
    for k, fit in enumerate(list(fits)):
        joint, joint_cal = refit_jointly(ev, car, calibrations[id(fit)], fit,
                                         plausible=bool(strained))
        ev.car = apply(car, cal.factors)
        if score(joint) > score(fit):
            fits[k] = joint
            calibrations[id(joint)] = joint_cal
    fits.sort(key=score, reverse=True)
    best = fits[0] if fits else None
    if best is not None:
        cal = calibrations[id(best)]
        ev.car = apply(car, cal.factors)
    chosen = None
    if best is not None and score(best) >= EXPLAINS:
        chosen = best
    elif best is not None and mismatching:
        # no single effect explains enough: pairs of the best distinct effects
        tops, seen = [], set()
        for f in fits:
            effect_name = f.applied[0].name
            if effect_name not in seen:
                seen.add(effect_name)
                tops.append(f)
            if len(tops) == 3:
                break
        for a in range(len(tops)):
            for b in range(a + 1, len(tops)):
                templates = tuple(AppliedEffect(x.name, {}, x.sections, x.option)
                                  for x in (*tops[a].applied, *tops[b].applied))
                pair = fit_candidate(ev, Candidate(f"{tops[a].name}+{tops[b].name}",
                                                   templates))
                fits.append(pair)
                if score(pair) >= EXPLAINS and score(pair) >= score(best) + PAIR_GAIN \
                        and (chosen is None or score(pair) > score(chosen)):
                    chosen = pair
        fits.sort(key=score, reverse=True)
    ranking = [{"hypothesis": f.name,
                "heldout_error": round(_error(excess(f.heldout, floor),
                                              judged(f) or mismatching), 4),
                "heldout_error_before": round(_error(energy0, judged(f) or mismatching), 4),
                "reduction": round(score(f) + PER_PARAMETER * f.n_parameters, 4),
                "parameters": f.n_parameters} for f in fits]
    features: list[Term] = []
    if chosen is not None:
        before = _error(energy0, judged(chosen))
        after = _error(excess(chosen.heldout, floor), judged(chosen))
        locations = _locations(comp, replay, baseline, chosen.residual, judged(chosen))
        parameters = _describe(chosen, replay)
        verdict = _verdict_text(chosen, parameters, locations, before, after)
        mechanism = "+".join(dict.fromkeys(a.name for a in chosen.applied))
        outcome = "explained"
        sim_after = _simulated(ev, chosen.residual)
    else:
        after = before
        locations = _locations(comp, replay, baseline, None, mismatching) if mismatching \
            else []
        mechanism = None
        parameters = {}
        sim_after = _simulated(ev, baseline)
        if mismatching:
            outcome = "unexplained"
            features = sparse_terms(comp, baseline, mismatching)
            best_text = (f" The closest hypothesis, {fits[0].name}, cuts the held-out error "
                         f"by only {ranking[0]['reduction']:.0%}.") if fits else ""
            lead = "; ".join(f"{t.series} ~ {t.feature} ({t.share:.0%} of its variance)"
                             for t in features[:4]) or "no candidate feature"
            verdict = ("Not explained by the catalogue: "
                       + ", ".join(comp.keys[j] for j in mismatching)
                       + " stand above the noise after calibration, and no effect or pair "
                       f"explains it.{best_text} The residual correlates with: {lead}.")
        else:
            outcome = "consistent"
            verdict = ("Consistent with the model: after calibration no recorded channel "
                       f"stands above the noise by more than a factor {MISMATCH:g} in mean "
                       "square on the held-out data.")
    if strained:
        verdict += " " + _strain_text(strained)
    return Diagnosis(
        verdict, mechanism, outcome, locations, parameters, before, after, cal, ranking,
        [t.as_dict() for t in features], [comp.keys[j] for j in mismatching],
        _regions(comp, baseline, mismatching, _series(comp)), ev.evaluations,
        time_module.perf_counter() - started, replay, comp, baseline, chosen,
        _simulated(ev, baseline), sim_after,
        {k: {"heldout": round(float(raw0[j]), 4), "floor": round(float(floor[j]), 4)}
         for j, k in enumerate(comp.keys)},
        [{"hypothesis": f.name, "parameters": f.n_parameters,
          "effects": [a.name for a in f.applied],
          "heldout": [round(float(x), 4) for x in f.heldout]} for f in fits],
        strained)
