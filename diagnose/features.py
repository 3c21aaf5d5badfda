"""What an unexplained residual correlates with: a sparse regression on candidate features.

When no effect of the catalogue explains a mismatch, naming one anyway would mislead. Instead
each mismatching series' residual is regressed on a library of candidate terms built from the
recording (speed and its square, the accelerations, yaw rate, steer, the series itself, which a
gain error follows, and its rate, which a delay follows), by orthogonal matching pursuit (Pati,
Rezaiifar and Krishnaprasad 1993), which takes the few terms that carry the residual one by
one and stops when the next adds little.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.ndimage import gaussian_filter1d

from diagnose.compare import Comparison, Residual

#: Terms taken per series at most.
MAX_TERMS = 3
#: A term is taken only when it explains at least this share more of the residual's variance.
MIN_GAIN = 0.05


@dataclass(frozen=True)
class Term:
    """One term a residual correlates with.

    Attributes
    ----------
    series : str
        The mismatching series.
    feature : str
        The candidate term.
    coefficient : float
        Residual per unit of the feature [series unit per feature unit].
    share : float
        Share of the series' residual variance the term adds to those taken before it.
    """

    series: str
    feature: str
    coefficient: float
    share: float

    def as_dict(self) -> dict:
        """JSON-ready."""
        return {"series": self.series, "feature": self.feature,
                "coefficient": self.coefficient, "share": round(self.share, 4)}


def library(comp: Comparison) -> tuple[list[str], np.ndarray]:
    """Candidate features ``(names, (n, n_features))`` from the recorded series."""
    names: list[str] = ["constant"]
    columns: list[np.ndarray] = [np.ones(comp.time.size)]
    step = float(np.median(np.diff(comp.time)))

    def smooth(values: np.ndarray) -> np.ndarray:
        ok = np.isfinite(values)
        filled = np.interp(np.arange(values.size), np.flatnonzero(ok), values[ok])
        return gaussian_filter1d(filled, max(0.1 / step, 1.0))

    rec = {k: smooth(comp.recorded[:, j]) for j, k in enumerate(comp.keys)
           if np.isfinite(comp.recorded[:, j]).sum() > 10}
    if "vx" in rec:
        v = rec["vx"]
        names += ["speed", "speed^2"]
        columns += [v, v * np.abs(v)]
    for key in ("ax", "ay", "yaw_rate"):
        if key in rec:
            names += [key, f"|{key}|"]
            columns += [rec[key], np.abs(rec[key])]
    for key, values in rec.items():
        if key in ("vx", "ax", "ay", "yaw_rate"):
            pass
        else:
            names.append(key)
            columns.append(values)
        names.append(f"d({key})/dt")
        columns.append(np.gradient(values, comp.time))
    return names, np.stack(columns, axis=1)


def pursuit(x: np.ndarray, y: np.ndarray, *, max_terms: int = MAX_TERMS,
            min_gain: float = MIN_GAIN) -> list[tuple[int, float]]:
    """Orthogonal matching pursuit of ``y`` on the columns of ``x`` (centred).

    Each step takes the column most correlated with what is left of ``y``, refits ``y`` on
    every column taken so far, and stops when the share of ``y``'s variance explained grows by
    less than ``min_gain``. Returns ``(column, share gained)`` in the order taken; collinear
    candidates (ay and v r) do not split a term between them as a joint least squares would.
    """
    yc = y - y.mean()
    xc = x - x.mean(axis=0)
    norms = np.linalg.norm(xc, axis=0)
    total = float(yc @ yc) or 1.0
    chosen: list[int] = []
    out: list[tuple[int, float]] = []
    explained = 0.0
    rest = yc.copy()
    for _ in range(max_terms):
        score = np.abs(xc.T @ rest) / np.where(norms > 0, norms, np.inf)
        score[chosen] = -1.0
        best = int(np.argmax(score))
        if score[best] <= 0.0:
            break
        trial = chosen + [best]
        coef, *_ = np.linalg.lstsq(xc[:, trial], yc, rcond=None)
        new_rest = yc - xc[:, trial] @ coef
        share = 1.0 - float(new_rest @ new_rest) / total
        if share - explained < min_gain:
            break
        chosen, rest = trial, new_rest
        out.append((best, share - explained))
        explained = share
    return out


def sparse_terms(comp: Comparison, res: Residual, keys: Sequence[int]) -> list[Term]:
    """The terms each mismatching series' residual follows, strongest first."""
    names, features = library(comp)
    use = comp.use & np.all(np.isfinite(features), axis=1)
    out: list[Term] = []
    for j in keys:
        y = res.smooth[:, j] * comp.noise[j] / np.sqrt(
            2.0 * np.sqrt(np.pi) * max(0.5 / float(np.median(np.diff(comp.time))), 1.0))
        ok = use & np.isfinite(y)
        if ok.sum() < 20:
            continue
        x = features[ok][:, 1:]  # the constant is taken out by centring
        for column, share in pursuit(x, y[ok]):
            xc = x[:, column] - x[:, column].mean()
            coefficient = float(xc @ (y[ok] - y[ok].mean()) / (xc @ xc))
            out.append(Term(comp.keys[j], names[column + 1], coefficient, share))
    out.sort(key=lambda t: t.share, reverse=True)
    return out
