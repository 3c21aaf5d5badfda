"""Pure-numpy twin of the foundation footprint's kernels, :mod:`parrt.kernels.foundation`.

The belt-on-foundation row loads as array expressions, the load balance closed by scipy's
``brentq``, the tread layer's spread as ``numpy.convolve`` and each row's contact ends from
``numpy.nonzero``.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import brentq


def belt_row_loads(row_approach: np.ndarray, radius: float, modulus: float, beta: float
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Half-length [m], edge load [N/m] and total load [N/m] of each row (Hetenyi's beam on
    an elastic foundation: ``c = sqrt(2 R d) - 1/beta``, the edge load what the foundation
    would carry outside)."""
    d = np.maximum(row_approach, 0.0)
    half = np.maximum(np.sqrt(2.0 * radius * d) - 1.0 / beta, 0.0)
    edge_deflection = np.where(half > 0.0, d - half ** 2 / (2.0 * radius), d)
    moment_term = np.where(half > 0.0, 1.0 / (2.0 * beta ** 2 * radius), d)
    edge_load = modulus * (edge_deflection + moment_term) / (2.0 * beta)
    edge_load = np.where(d > 0.0, edge_load, 0.0)
    inside = modulus * 2.0 * (d * half - half ** 3 / (6.0 * radius))
    return half, edge_load, inside + 2.0 * edge_load


def carried_load(approach: float, gap: np.ndarray, widths: np.ndarray, radius: float,
                 modulus: float, beta: float) -> float:
    """Load carried at the crown's approach ``approach`` [m] [N]."""
    return float(np.sum(belt_row_loads(approach - gap, radius, modulus, beta)[2] * widths))


def foundation_approach(gap: np.ndarray, widths: np.ndarray, radius: float, modulus: float,
                        beta: float, fz: float) -> float:
    """Approach carrying ``fz`` [m]: a doubling bracket from 1 mm, then ``brentq``; NaN where
    the bracket passes half the radius."""
    low = float(np.min(gap))
    high = low + 1e-3
    while carried_load(high, gap, widths, radius, modulus, beta) < fz:
        high = low + 2.0 * (high - low)
        if high - low > 0.5 * radius:
            return float("nan")
    return brentq(lambda a: carried_load(a, gap, widths, radius, modulus, beta) - fz,
                  low, high, xtol=1e-13)


def foundation_pressure(x: np.ndarray, rows: np.ndarray, half: np.ndarray,
                        edge_load: np.ndarray, radius: float, modulus: float,
                        tread_depth: float, grid_step: float, spread: int) -> np.ndarray:
    """Foundation pressure, edge loads in a band of the tread depth inside each edge, spread
    by a triangle of ``spread`` grid steps each side [Pa]."""
    inside = np.abs(x)[:, None] < half[None, :]
    pressure = np.where(inside, modulus * (rows[None, :] - x[:, None] ** 2 / (2 * radius)),
                        0.0)
    band = np.clip(np.minimum(tread_depth, half), grid_step, None)
    in_band = (np.abs(x)[:, None] <= np.maximum(half, 0.5 * grid_step)[None, :]) & (
        np.abs(x)[:, None] > (half - band)[None, :])
    counts = np.maximum(in_band.sum(axis=0), 1)
    pressure = pressure + in_band * (2.0 * edge_load / (counts * grid_step))[None, :]
    pressure = np.where(rows[None, :] > 0.0, pressure, 0.0)
    kernel = 1.0 - np.abs(np.arange(-spread, spread + 1)) / (spread + 1)
    kernel /= kernel.sum()
    out = np.empty_like(pressure)
    for j in range(pressure.shape[1]):
        out[:, j] = np.convolve(pressure[:, j], kernel, mode="same")
    return np.clip(out, 0.0, None)


def row_extents(x: np.ndarray, pressure: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Front and rear contact ends of each row [m] (the zero nodes beside its loaded ones)."""
    n_y = pressure.shape[1]
    lead = np.zeros(n_y)
    trail = np.zeros(n_y)
    for j in range(n_y):
        loaded = np.nonzero(pressure[:, j] > 0.0)[0]
        if loaded.size:
            lead[j] = x[min(loaded[-1] + 1, x.size - 1)]
            trail[j] = x[max(loaded[0] - 1, 0)]
    return lead, trail
