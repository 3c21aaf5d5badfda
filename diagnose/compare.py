"""Residuals between a replay and its recording: noise, sensor nuisance, blocks, sections.

Every compared series (a vehicle channel, or one wheel of a wheel channel) is normalised by its
own noise, estimated from the recording alone (the spread of second differences, which a smooth
signal barely has). The sensors' constant offsets (accelerometers, gyro) and the logger's delay
are profiled out of every comparison: they are the instruments', not the car's.

The compared samples are cut into blocks along the path, two of every three for fitting and
the third held out for judging, so that a hypothesis is judged on data its fit did not see.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace

import numpy as np
from scipy.stats import chi2

from diagnose.calibration import MAX_DELAY, OFFSET_CHANNELS
from diagnose.channels import WHEELS
from diagnose.recording import Recording, noise_level
from diagnose.replay import ReplayPath, comparable, recorded_channels
from vehicle.parameters import VehicleParameters

#: Length of one fitting or held-out block along the path [m].
BLOCK = 40.0
#: Every how many blocks one is held out.
HOLD_OUT_EVERY = 3
#: Width of the Gaussian window residuals are judged over [s]: structure persists, noise
#: averages out (see :func:`smoothed`).
JUDGING_WINDOW = 0.5
#: Floor of a series' noise as a share of its RMS (quantisation, the model's own resolution).
NOISE_FLOOR = 0.003


@dataclass(frozen=True, eq=False)
class Comparison:
    """The recorded side of every comparison, prepared once.

    Attributes
    ----------
    keys : list of str
        Compared series: channel names, wheel channels as ``name[LF]``.
    channels : list of str
        Channel names compared (wheel channels once).
    recorded : numpy.ndarray
        ``(n, n_keys)`` recorded values at the samples, NaN where missing.
    time, s : numpy.ndarray
        Time [s] and arc length [m] of the samples.
    noise : numpy.ndarray
        ``(n_keys,)`` noise of each series.
    use : numpy.ndarray
        ``(n,)`` samples compared at all (settled, moving).
    train, test : numpy.ndarray
        ``(n,)`` masks of fitting and held-out samples (within ``use``).
    section : numpy.ndarray
        ``(n,)`` section index of each sample.
    """

    keys: list
    channels: list
    recorded: np.ndarray
    time: np.ndarray
    s: np.ndarray
    noise: np.ndarray
    use: np.ndarray
    train: np.ndarray
    test: np.ndarray
    section: np.ndarray
    inputs_mode: bool = False

    def column(self, key: str) -> int:
        """Index of series ``key``."""
        return self.keys.index(key)


def prepare(rec: Recording, replay: ReplayPath, channels: Sequence[str] | None = None,
            vehicle: VehicleParameters | None = None) -> Comparison:
    """The recorded series of ``channels`` (default: every comparable one) on the replay;
    ``vehicle`` gives the pedal map of ``pedal_force``."""
    channels = list(channels or comparable(rec))
    got = {name: values[replay.first:replay.last]
           for name, values in recorded_channels(rec, channels, vehicle).items()}
    keys, columns = [], []
    for name in channels:
        values = got[name]
        if values.ndim == 1:
            keys.append(name)
            columns.append(values)
        else:
            for i, wheel in enumerate(WHEELS):
                if np.isfinite(values[:, i]).any():
                    keys.append(f"{name}[{wheel}]")
                    columns.append(values[:, i])
    recorded = np.stack(columns, axis=1)
    rms = np.sqrt(np.nanmean(recorded ** 2, axis=0))
    noise = np.array([noise_level(recorded[:, j]) for j in range(recorded.shape[1])])
    noise = np.fmax(np.nan_to_num(noise, nan=0.0), NOISE_FLOOR * rms)
    noise = np.where(noise > 0.0, noise, 1.0)
    use = replay.compared.copy()
    block = np.floor(replay.sample_s / BLOCK).astype(int)
    test = use & (block % HOLD_OUT_EVERY == HOLD_OUT_EVERY - 1)
    train = use & ~test
    return Comparison(keys, channels, recorded, replay.time, replay.sample_s, noise, use,
                      train, test, replay.section_of(replay.sample_s),
                      replay.mode == "inputs")


def simulated_matrix(comp: Comparison, simulated: Mapping[str, np.ndarray]) -> np.ndarray:
    """The simulated series in the layout of ``comp.recorded``."""
    columns = []
    for key in comp.keys:
        if "[" in key:
            name, wheel = key[:-1].split("[")
            columns.append(simulated[name][:, WHEELS.index(wheel)])
        else:
            columns.append(simulated[key])
    return np.stack(columns, axis=1)


@dataclass(frozen=True)
class Residual:
    """Normalised residuals of one replay with the sensor nuisance profiled out.

    Attributes
    ----------
    values : numpy.ndarray
        ``(n, n_keys)`` (simulated - recorded) / noise; NaN where either is missing.
    delay : float
        Logger delay found [s].
    offsets : dict
        Key → sensor offset found [its unit] (recorded minus true).
    """

    values: np.ndarray
    delay: float
    offsets: dict
    smooth: np.ndarray = field(repr=False, default=None)

    def vector(self, mask: np.ndarray) -> np.ndarray:
        """Finite residuals of the masked samples, flattened (for least squares)."""
        block = self.values[mask]
        return np.nan_to_num(block, nan=0.0).ravel() / np.sqrt(max(mask.sum(), 1))

    def sse(self, mask: np.ndarray) -> float:
        """Mean over the masked samples of the summed squared normalised residual."""
        block = self.values[mask]
        return float(np.nansum(block ** 2) / max(mask.sum(), 1))


def smoothed(values: np.ndarray, time: np.ndarray, window: float = JUDGING_WINDOW
             ) -> np.ndarray:
    """Normalised residuals averaged over a Gaussian window of ``window`` [s], rescaled so that
    white noise of unit variance stays of unit variance.

    A Gaussian of ``w`` samples standard deviation divides the variance of white noise by
    ``2 sqrt(pi) w``; multiplying back by its square root keeps noise at 1 while a structured
    residual, which the window does not average away, grows by the same factor. Missing
    samples count as zero.
    """
    from scipy.ndimage import gaussian_filter1d

    step = float(np.median(np.diff(time)))
    width = max(window / step, 1.0)
    filled = np.nan_to_num(values, nan=0.0)
    out = gaussian_filter1d(filled, width, axis=0, mode="nearest")
    out *= np.sqrt(2.0 * np.sqrt(np.pi) * width)
    out[~np.isfinite(values)] = np.nan
    return out


def _shifted(comp: Comparison, delay: float) -> np.ndarray:
    """Recorded series read ``delay`` later (undoing a logger that lags by ``delay``)."""
    if delay == 0.0:
        return comp.recorded
    out = np.empty_like(comp.recorded)
    for j in range(comp.recorded.shape[1]):
        column = comp.recorded[:, j]
        ok = np.isfinite(column)
        out[:, j] = np.interp(comp.time + delay, comp.time[ok], column[ok]) if ok.any() \
            else np.nan
    return out


def with_replay_noise(comp: Comparison, simulated: np.ndarray) -> Comparison:
    """The comparison with each series' noise raised to the white noise of its residual
    against ``simulated`` (a replay on noisy inputs carries their noise into what it
    computes, which the recording's own noise does not count)."""
    diff = simulated - comp.recorded
    noise = np.array([noise_level(diff[comp.use, j]) for j in range(diff.shape[1])])
    noise = np.fmax(comp.noise, np.nan_to_num(noise, nan=0.0))
    return replace(comp, noise=noise)


def residual(comp: Comparison, simulated: np.ndarray, *, fit_mask: np.ndarray | None = None,
             delays: Sequence[float] | None = None) -> Residual:
    """Residuals of ``simulated`` (layout of ``comp.recorded``), the nuisance fitted on
    ``fit_mask`` (default: the training samples)."""
    fit_mask = comp.train if fit_mask is None else fit_mask
    if delays is None:
        # replayed on recorded inputs, inputs and outputs share the logger's delay: none to find
        delays = (0.0,) if comp.inputs_mode else np.linspace(0.0, MAX_DELAY, 7)
    best = None
    for delay in delays:
        recorded = _shifted(comp, float(delay))
        diff = simulated - recorded
        offsets = {}
        for key in OFFSET_CHANNELS:
            if key in comp.keys:
                j = comp.column(key)
                part = diff[fit_mask, j]
                offset = float(np.nanmedian(part)) if np.isfinite(part).any() else 0.0
                diff[:, j] -= offset
                offsets[key] = -offset
        values = diff / comp.noise
        score = float(np.nansum(values[fit_mask] ** 2))
        if best is None or score < best[0]:
            best = (score, Residual(values, float(delay), offsets))
    found = best[1]
    return Residual(found.values, found.delay, found.offsets,
                    smoothed(found.values, comp.time))


@dataclass(frozen=True)
class SectionScore:
    """How far one section's residual stands above the noise.

    Attributes
    ----------
    index : int
    label, kind : str
    s0, s1 : float
        Extent [m].
    energy : numpy.ndarray
        ``(n_keys,)`` mean squared smoothed normalised residual per series (1: noise).
    p_value : numpy.ndarray
        ``(n_keys,)`` chance of so large a residual from noise alone (chi-square on the
        effective number of independent samples).
    """

    index: int
    label: str
    kind: str
    s0: float
    s1: float
    energy: np.ndarray
    p_value: np.ndarray


def _effective(values: np.ndarray) -> float:
    """Effective number of independent samples of an autocorrelated series (AR(1))."""
    ok = values[np.isfinite(values)]
    if ok.size < 4:
        return float(ok.size)
    a, b = ok[:-1] - ok.mean(), ok[1:] - ok.mean()
    denom = float(np.sqrt((a @ a) * (b @ b)))
    rho = float(a @ b) / denom if denom > 0 else 0.0
    rho = min(max(rho, 0.0), 0.999)
    return max(ok.size * (1.0 - rho) / (1.0 + rho), 1.0)


def section_scores(comp: Comparison, res: Residual, sections: Sequence[tuple]
                   ) -> list[SectionScore]:
    """Residual energy and its significance per section (compared samples only)."""
    out = []
    for k, (label, kind, s0, s1) in enumerate(sections):
        inside = comp.use & (comp.section == k)
        energy = np.full(len(comp.keys), np.nan)
        p = np.ones(len(comp.keys))
        if inside.sum() >= 5:
            block = res.values[inside]
            energy = np.nanmean(res.smooth[inside] ** 2, axis=0)
            for j in range(len(comp.keys)):
                n_eff = _effective(block[:, j])
                p[j] = float(chi2.sf(n_eff * energy[j], n_eff)) if np.isfinite(energy[j]) \
                    else 1.0
        out.append(SectionScore(k, label, kind, float(s0), float(s1), energy, p))
    return out

