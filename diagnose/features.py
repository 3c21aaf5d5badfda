"""What an unexplained residual correlates with: a sparse regression on candidate features.

When no effect of the catalogue explains a mismatch, naming one anyway would mislead. Instead
each mismatching series' residual is regressed on a library of candidate terms built from the
recording (speed and its square, the accelerations, yaw rate, steer, the series itself, which a
gain error follows, and its rate, which a delay follows), by sequentially thresholded least
squares (Brunton, Proctor and Kutz 2016, PNAS 113, 3932: the SINDy regression), which keeps the
few terms that carry the residual and drops the rest.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.ndimage import gaussian_filter1d

from diagnose.compare import Comparison, Residual

#: Terms whose standardised coefficient falls below this share of the largest are dropped.
THRESHOLD = 0.1
#: Terms reported per series at most.
MAX_TERMS = 3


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
        Share of the series' residual variance the term explains alone.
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


def stlsq(x: np.ndarray, y: np.ndarray, threshold: float = THRESHOLD,
          iterations: int = 10) -> np.ndarray:
    """Sequentially thresholded least squares of ``y`` on standardised columns of ``x``.

    Returns the coefficients on the standardised columns (zero where dropped).
    """
    coef = np.linalg.lstsq(x, y, rcond=None)[0]
    for _ in range(iterations):
        big = np.abs(coef) >= threshold * np.max(np.abs(coef))
        new = np.zeros_like(coef)
        if big.any():
            new[big] = np.linalg.lstsq(x[:, big], y, rcond=None)[0]
        if np.array_equal(new != 0, coef != 0):
            coef = new
            break
        coef = new
    return coef


def sparse_terms(comp: Comparison, res: Residual, keys: Sequence[int]) -> list[Term]:
    """The terms each mismatching series' residual follows, strongest first."""
    names, features = library(comp)
    use = comp.use & np.all(np.isfinite(features), axis=1)
    out: list[Term] = []
    for j in keys:
        y = res.values[:, j] * comp.noise[j]
        ok = use & np.isfinite(y)
        if ok.sum() < 20:
            continue
        yy = y[ok] - 0.0
        x = features[ok]
        scale = np.std(x, axis=0)
        scale[0] = 1.0
        live = scale > 0
        xs = x[:, live] / scale[live]
        coef = stlsq(xs, yy)
        live_names = [n for n, keep in zip(names, live, strict=True) if keep]
        total = float(np.sum((yy - yy.mean()) ** 2)) or 1.0
        terms = []
        for c, name, column, s in zip(coef, live_names, xs.T, scale[live], strict=True):
            if c == 0.0 or name == "constant":
                continue
            fitted = c * (column - column.mean())
            share = max(0.0, 1.0 - float(np.sum((yy - yy.mean() - fitted) ** 2)) / total)
            terms.append(Term(comp.keys[j], name, float(c / s), share))
        terms.sort(key=lambda t: t.share, reverse=True)
        out += terms[:MAX_TERMS]
    out.sort(key=lambda t: t.share, reverse=True)
    return out
