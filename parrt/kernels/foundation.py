"""numba kernels of the ``foundation`` footprint: the belt on a Winkler foundation pressed onto
a flat road, row by row (:class:`parrt.footprint.Foundation`).

A footprint is solved whenever the load or the ring's tilt moves to a new grid value, a few
thousand times per wheel and lap; in Python the root search and the pressure grid cost about
half a millisecond each time and hold the interpreter, which the tyres of a coupled vehicle step
then wait for. Here they are plain loops over some twenty rows, without the interpreter.

Twin: ``tests/reference/foundation_numpy.py`` (the numpy formulas, with scipy's ``brentq`` for
the load balance).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

# the root search stops where the bracket is narrower than this plus a relative 4 eps [m]
APPROACH_TOLERANCE = 1e-13
_RELATIVE_TOLERANCE = 4.0 * 2.220446049250313e-16
_MAX_ITERATIONS = 100
# first trial approach above the lowest crown point [m]; doubled until the load is carried
_FIRST_BRACKET = 1e-3


@njit(cache=True, nogil=True, error_model="numpy")
def belt_row(approach, radius, modulus, beta):
    """Contact of one row of the belt beam on its elastic foundation, pressed onto a flat road.

    Inside the contact the belt follows the road, so its deflection is the crown's approach
    ``d - x**2/(2R)`` and the foundation reacts ``modulus`` times it; outside, the belt's
    deflection decays as ``exp(-beta u)(A cos beta u + B sin beta u)``. Continuity of
    deflection, slope and moment at the edge gives the contact half-length
    ``c = sqrt(2 R d) - 1/beta`` and a concentrated edge load equal to what the foundation
    carries outside (Hetenyi, Beams on elastic foundation).

    Parameters
    ----------
    approach : float
        Approach of the row's crown line into the road [m] (<= 0: no contact).
    radius : float
        Circumferential radius of the crown [m].
    modulus : float
        Foundation modulus [Pa/m].
    beta : float
        Inverse bending length ``(k W / (4 EJ))**0.25`` [1/m].

    Returns
    -------
    (half_length, edge_load, total_load) : (float, float, float)
        Contact half-length [m], load per unit width at each edge [N/m] and total load per
        unit width of the row [N/m].
    """
    d = max(approach, 0.0)
    half = max(math.sqrt(2.0 * radius * d) - 1.0 / beta, 0.0)
    if d <= 0.0:
        return half, 0.0, 0.0
    if half > 0.0:
        edge_load = modulus * (d - half * half / (2.0 * radius)
                               + 1.0 / (2.0 * beta * beta * radius)) / (2.0 * beta)
    else:
        edge_load = modulus * (d + d) / (2.0 * beta)
    inside = modulus * 2.0 * (d * half - half * half * half / (6.0 * radius))
    return half, edge_load, inside + 2.0 * edge_load


@njit(cache=True, nogil=True, error_model="numpy")
def belt_rows(approach, radius, modulus, beta):
    """:func:`belt_row` for every row.

    Parameters
    ----------
    approach : float64[n_y]
        Approach of each row's crown line into the road [m].
    radius, modulus, beta : float
        As :func:`belt_row`.

    Returns
    -------
    (half_length, edge_load, total_load) : three float64[n_y]
        Each row's contact half-length [m], edge load [N/m] and total load [N/m].
    """
    n = approach.shape[0]
    half = np.zeros(n)
    edge_load = np.zeros(n)
    total = np.zeros(n)
    for j in range(n):
        half[j], edge_load[j], total[j] = belt_row(approach[j], radius, modulus, beta)
    return half, edge_load, total


@njit(cache=True, nogil=True, error_model="numpy")
def carried_load(approach, gap, widths, radius, modulus, beta):
    """Load the footprint carries [N] at an approach of the crown's lowest line.

    Parameters
    ----------
    approach : float
        Approach of the undeformed tread's lowest point into the road [m].
    gap : float64[n_y]
        Gap of each row's crown line above that point [m].
    widths : float64[n_y]
        Row widths [m].
    radius, modulus, beta : float
        As :func:`belt_row`.
    """
    load = 0.0
    for j in range(gap.shape[0]):
        load += belt_row(approach - gap[j], radius, modulus, beta)[2] * widths[j]
    return load


@njit(cache=True, nogil=True, error_model="numpy")
def foundation_approach(gap, widths, radius, modulus, beta, fz):
    """Approach of the crown [m] at which the footprint carries ``fz`` [N].

    The bracket starts a millimetre above the lowest row and doubles until it carries the
    load; Brent's method (inverse quadratic interpolation, secant and bisection, Brent 1973,
    chapter 4) then closes it to :data:`APPROACH_TOLERANCE`. The carried load rises
    monotonically with the approach, so the root is unique.

    Parameters
    ----------
    gap : float64[n_y]
        Gap of each row's crown line above the lowest point of the undeformed tread [m].
    widths : float64[n_y]
        Row widths [m].
    radius, modulus, beta : float
        As :func:`belt_row`.
    fz : float
        Load [N], > 0.

    Returns
    -------
    float
        The approach [m]; NaN where the bracket grows past half the radius (the crown cannot
        carry the load).
    """
    low = gap[0]
    for j in range(1, gap.shape[0]):
        low = min(low, gap[j])
    high = low + _FIRST_BRACKET
    f_high = carried_load(high, gap, widths, radius, modulus, beta) - fz
    while f_high < 0.0:
        high = low + 2.0 * (high - low)
        if high - low > 0.5 * radius:
            return np.nan
        f_high = carried_load(high, gap, widths, radius, modulus, beta) - fz
    f_low = carried_load(low, gap, widths, radius, modulus, beta) - fz
    # b: the best estimate; c: the other end of the bracket; a: the previous b
    a, fa, b, fb = low, f_low, high, f_high
    if fa == 0.0:
        return a
    if fb == 0.0:
        return b
    c, fc = a, fa
    d = e = b - a
    for _ in range(_MAX_ITERATIONS):
        if (fb > 0.0) == (fc > 0.0):
            c, fc = a, fa
            d = e = b - a
        if abs(fc) < abs(fb):
            a, fa = b, fb
            b, fb = c, fc
            c, fc = a, fa
        tolerance = 0.5 * (APPROACH_TOLERANCE + _RELATIVE_TOLERANCE * abs(b))
        middle = 0.5 * (c - b)
        if abs(middle) <= tolerance or fb == 0.0:
            return b
        if abs(e) >= tolerance and abs(fa) > abs(fb):
            s = fb / fa
            if a == c:
                p = 2.0 * middle * s
                q = 1.0 - s
            else:
                q = fa / fc
                r = fb / fc
                p = s * (2.0 * middle * q * (q - r) - (b - a) * (r - 1.0))
                q = (q - 1.0) * (r - 1.0) * (s - 1.0)
            if p > 0.0:
                q = -q
            else:
                p = -p
            if 2.0 * p < min(3.0 * middle * q - abs(tolerance * q), abs(e * q)):
                e = d
                d = p / q
            else:
                d = e = middle
        else:
            d = e = middle
        a, fa = b, fb
        if abs(d) > tolerance:
            b += d
        elif middle > 0.0:
            b += tolerance
        else:
            b -= tolerance
        fb = carried_load(b, gap, widths, radius, modulus, beta) - fz
    return b


@njit(cache=True, nogil=True, error_model="numpy")
def foundation_pressure(x, rows, half, edge_load, radius, modulus, tread_depth, grid_step,
                        spread):
    """Nominal pressure of the foundation footprint on its grid [Pa], ``(n_x, n_y)``.

    Inside each row's contact the foundation reacts ``modulus`` times the crown's approach;
    the belt's two edge loads are spread over the tread depth just inside each edge (at least
    one grid step, so a row in point contact still carries its load); then the tread layer
    spreads every row with a triangle of ``spread`` grid steps each side (load kept), so the
    pressure falls to zero continuously at the patch edges.

    Parameters
    ----------
    x : float64[n_x]
        Abscissae along the patch, ``grid_step`` apart [m].
    rows : float64[n_y]
        Approach of each row's crown line [m].
    half, edge_load : float64[n_y]
        Each row's contact half-length [m] and edge load [N/m] (:func:`belt_rows`).
    radius, modulus : float
        As :func:`belt_row`.
    tread_depth : float
        Depth of the tread layer [m].
    grid_step : float
        Spacing of ``x`` [m].
    spread : int
        Half-width of the tread layer's triangle, in grid steps (>= 1).
    """
    n_x = x.shape[0]
    n_y = rows.shape[0]
    weights = np.empty(2 * spread + 1)
    for m in range(-spread, spread + 1):
        weights[m + spread] = 1.0 - abs(m) / (spread + 1)
    weights /= weights.sum()
    pressure = np.zeros((n_x, n_y))
    raw = np.zeros(n_x)  # one row before the spread, contiguous
    for j in range(n_y):
        if rows[j] <= 0.0:
            continue
        band = max(min(tread_depth, half[j]), grid_step)
        outer = max(half[j], 0.5 * grid_step)
        inner = half[j] - band
        count = 0
        for i in range(n_x):
            if inner < abs(x[i]) <= outer:
                count += 1
        edge_pressure = 2.0 * edge_load[j] / (max(count, 1) * grid_step)
        first = n_x
        last = -1
        for i in range(n_x):
            distance = abs(x[i])
            p = 0.0
            if distance < half[j]:
                p = modulus * (rows[j] - x[i] * x[i] / (2.0 * radius))
            if inner < distance <= outer:
                p += edge_pressure
            raw[i] = p
            if p != 0.0:
                first = min(first, i)
                last = i
        # the spread reaches ``spread`` nodes beyond the loaded ones, no further
        for i in range(max(first - spread, 0), min(last + spread, n_x - 1) + 1):
            acc = 0.0
            for m in range(max(-spread, -i), min(spread, n_x - 1 - i) + 1):
                acc += raw[i + m] * weights[m + spread]
            pressure[i, j] = max(acc, 0.0)
    return pressure


@njit(cache=True, nogil=True, error_model="numpy")
def row_extents(x, pressure):
    """Front and rear ends of each row's contact [m]: the zero nodes that follow its last
    loaded node and precede its first (the edges lie between them); 0 for an unloaded row.

    Parameters
    ----------
    x : float64[n_x]
        Grid abscissae [m].
    pressure : float64[n_x, n_y]
        Pressure [Pa].
    """
    n_x, n_y = pressure.shape
    lead = np.zeros(n_y)
    trail = np.zeros(n_y)
    for j in range(n_y):
        first = -1
        last = -1
        for i in range(n_x):
            if pressure[i, j] > 0.0:
                if first < 0:
                    first = i
                last = i
        if first >= 0:
            lead[j] = x[min(last + 1, n_x - 1)]
            trail[j] = x[max(first - 1, 0)]
    return lead, trail
