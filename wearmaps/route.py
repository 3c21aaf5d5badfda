"""Route extrapolation (seed 002, section 5.2): wear per unit length over (ax, ay, v).

Simulated manoeuvres give, chunk by chunk, how much tread each wheel lost while the car drove
a short distance at some longitudinal acceleration ``ax``, lateral acceleration ``ay`` and
speed ``v``. Binned over (ax, ay, v), these become operating points with a mean wear per unit
length each (the paper's "mean wear normalised with respect to the length of the manoeuvre").
A Delaunay triangulation of the points interpolates the wear per unit length linearly inside
their convex hull; outside it the value is extrapolated linearly (:func:`evaluate` explains
how). Integrating the interpolated wear per unit length over the distance of a long route
(a time series of v, ax, ay) gives the mass each wheel loses on it.

Like the paper's hyper-surface, the map holds steady operating conditions of a new tyre: it
knows nothing of the order of the manoeuvres nor of the worn profile.

Coordinates are SI throughout: ax, ay [m s-2] (ISO vehicle axes: ay > 0 turning left), v
[m s-1]; wear per unit length [kg m-1].
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

AXES = ("ax", "ay", "v")
# how far apart 0.5 m/s^2 of acceleration and 20 m/s of speed count when triangulating and
# when looking for the nearest hull point: at calm levels wear per metre about doubles with
# 0.5 m/s^2 more ay or ax, and changes less than that over the whole range of road speeds at
# a given acceleration, so simplices join manoeuvres of like severity across speeds rather
# than a straight with a curve at the same speed
DEFAULT_SCALES = (0.5, 0.5, 20.0)
DEFAULT_BIN = (0.2, 0.2, 2.0)  # m s-2, m s-2, m s-1
MIN_SPEED = 1.0  # m/s: below this a chunk's wear per metre is not defined well enough to map
MIN_BIN_DISTANCE = 2.0  # m: bins driven for less are transients, not operating points
GRADIENT_NEIGHBOURS = 8  # map points of the local linear fit that extrapolates
GRADIENT_RCOND = 1e-2  # directions the neighbours hardly span get no slope (constant there)
RATE_FLOOR = 1e-15  # kg/m (1 ug per 1000 km): the smallest wear rate the logarithm sees
HULL_TOLERANCE = 1e-6  # scaled distance from the hull below which a point counts as on it
RANK_TOLERANCE = 1e-9  # relative singular value below which the points span no such direction


@dataclass(frozen=True)
class WearRateMap:
    """Mean wear per unit length of each wheel at operating points (ax, ay, v).

    Attributes
    ----------
    points : numpy.ndarray
        ``(n, 3)`` operating points: ax [m s-2], ay [m s-2], v [m s-1].
    rates : numpy.ndarray
        ``(n, n_wheels)`` mean wear per unit length at each point [kg m-1].
    distance : numpy.ndarray
        ``(n,)`` distance driven in each point's bin [m] (its weight).
    wheels : tuple of str
        Wheel labels of the columns of ``rates``.
    scales : tuple of float
        Lengths [m s-2, m s-2, m s-1] that make the three axes comparable.
    tread_density, radius, tread_width, land_ratio : float
        Of the tyre the map was built for [kg m-3], [m], [m], [-] (the depth rates).
    sources : tuple of str
        What the map was built from (file names, scenario hashes).
    """

    points: np.ndarray
    rates: np.ndarray
    distance: np.ndarray
    wheels: tuple[str, ...]
    scales: tuple[float, float, float] = DEFAULT_SCALES
    tread_density: float = float("nan")
    radius: float = float("nan")
    tread_width: float = float("nan")
    land_ratio: float = float("nan")
    sources: tuple[str, ...] = field(default_factory=tuple)

    def __post_init__(self) -> None:
        points = np.asarray(self.points, dtype=float)
        rates = np.asarray(self.rates, dtype=float)
        if points.ndim != 2 or points.shape[1] != 3:
            raise ValueError("points must be (n, 3): ax, ay, v")
        if rates.shape != (points.shape[0], len(self.wheels)):
            raise ValueError(f"rates must be (n_points, n_wheels) = ({points.shape[0]}, "
                             f"{len(self.wheels)}), got {rates.shape}")
        if points.shape[0] < 4:
            raise ValueError(f"a map over (ax, ay, v) needs at least 4 operating points, got "
                             f"{points.shape[0]}")
        if not (np.all(np.isfinite(points)) and np.all(np.isfinite(rates))):
            raise ValueError("operating points and rates must be finite")

    @cached_property
    def _scaled(self) -> np.ndarray:
        return np.asarray(self.points, dtype=float) / np.asarray(self.scales)

    @cached_property
    def _frame(self) -> tuple[np.ndarray, np.ndarray]:
        """Origin and orthonormal basis ``(r, 3)`` of the affine span of the scaled points.

        Manoeuvres that never change one quantity (all at ax = 0, say) span a plane: they are
        triangulated in it, and the map is constant across it.
        """
        origin = self._scaled.mean(axis=0)
        _, singular, basis = np.linalg.svd(self._scaled - origin, full_matrices=False)
        rank = int(np.sum(singular > RANK_TOLERANCE * singular[0])) if singular[0] > 0 else 0
        if rank < 2:
            raise ValueError("the operating points vary along fewer than two of ax, ay, v: "
                             "a map needs manoeuvres that differ in at least two")
        return origin, basis[:rank]

    def reduced(self, scaled: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Coordinates of scaled points in the span of the map, and their distance from it."""
        origin, basis = self._frame
        offset = np.asarray(scaled) - origin
        inside = offset @ basis.T
        return inside, np.linalg.norm(offset - inside @ basis, axis=1)

    @cached_property
    def triangulation(self):
        """Delaunay triangulation of the operating points (scipy.spatial.Delaunay), scaled and
        in their span."""
        from scipy.spatial import Delaunay, QhullError

        coordinates, _ = self.reduced(self._scaled)
        try:
            return Delaunay(coordinates)
        except QhullError:
            # nearly flat or cospherical leftovers: joggle the input by round-off
            return Delaunay(coordinates, qhull_options="QJ Qbb")

    @cached_property
    def _tree(self):
        from scipy.spatial import cKDTree

        return cKDTree(self.triangulation.points)


def operating_samples(time: np.ndarray, speed: np.ndarray, ax: np.ndarray, ay: np.ndarray,
                      wear_time: np.ndarray, wear_rate: np.ndarray
                      ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Chunk by chunk: where the car was, how far it went and what each wheel lost.

    Parameters
    ----------
    time, speed, ax, ay
        The car's motion over time [s], [m s-1], [m s-2], [m s-2].
    wear_time
        Centres of the tyre's equal chunks [s], ``(n_chunks,)``.
    wear_rate
        Mass loss rate of each wheel in each chunk [kg s-1], ``(n_wheels, n_chunks)``.

    Returns
    -------
    (coordinates, mass, distance)
        ``(n_chunks, 3)`` ax, ay, v at the chunk centres; ``(n_chunks, n_wheels)`` mass lost in
        each chunk [kg]; ``(n_chunks,)`` distance driven in it [m].
    """
    wear_time = np.asarray(wear_time, dtype=float)
    if wear_time.size < 2:
        raise ValueError("at least two chunks are needed")
    # chunks are equal: their length is the spacing of their centres
    chunk = float(np.mean(np.diff(wear_time)))
    coordinates = np.column_stack([np.interp(wear_time, time, channel)
                                   for channel in (ax, ay, speed)])
    mass = np.asarray(wear_rate, dtype=float).T * chunk
    distance = np.maximum(coordinates[:, 2], 0.0) * chunk
    return coordinates, mass, distance


def bin_operating_points(coordinates: np.ndarray, mass: np.ndarray, distance: np.ndarray, *,
                         bin_size: tuple[float, float, float] = DEFAULT_BIN,
                         min_speed: float = MIN_SPEED,
                         min_distance: float = MIN_BIN_DISTANCE
                         ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Operating points: chunks gathered in (ax, ay, v) bins, wear per unit length per bin.

    Each bin's point is the distance-weighted mean of its chunks' coordinates and its rate the
    mass lost in it over the distance driven in it, so that rate times distance gives back
    the bin's mass exactly.

    Parameters
    ----------
    coordinates
        ``(n, 3)`` ax [m s-2], ay [m s-2], v [m s-1] of the chunks.
    mass
        ``(n, n_wheels)`` mass lost in each chunk [kg].
    distance
        ``(n,)`` distance driven in each chunk [m].
    bin_size
        Bin widths along ax, ay, v [m s-2, m s-2, m s-1].
    min_speed
        Chunks slower than this [m s-1] are left out.
    min_distance
        Bins with less distance than this [m] are left out.

    Returns
    -------
    (points, rates, bin_distance)
        ``(m, 3)``, ``(m, n_wheels)`` [kg m-1], ``(m,)`` [m].
    """
    coordinates = np.asarray(coordinates, dtype=float)
    mass = np.asarray(mass, dtype=float)
    distance = np.asarray(distance, dtype=float)
    keep = coordinates[:, 2] >= min_speed
    coordinates, mass, distance = coordinates[keep], mass[keep], distance[keep]
    if coordinates.shape[0] == 0:
        raise ValueError(f"no chunk at or above {min_speed} m/s")
    cells = np.floor(coordinates / np.asarray(bin_size)).astype(np.int64)
    _, bin_of = np.unique(cells, axis=0, return_inverse=True)
    bin_of = bin_of.ravel()
    n_bins = int(bin_of.max()) + 1
    bin_distance = np.bincount(bin_of, weights=distance, minlength=n_bins)
    points = np.column_stack([np.bincount(bin_of, weights=coordinates[:, k] * distance,
                                          minlength=n_bins) for k in range(3)])
    bin_mass = np.column_stack([np.bincount(bin_of, weights=mass[:, w], minlength=n_bins)
                                for w in range(mass.shape[1])])
    kept = bin_distance >= min_distance
    points = points[kept] / bin_distance[kept, None]
    return points, bin_mass[kept] / bin_distance[kept, None], bin_distance[kept]


def closest_points_on_triangles(query: np.ndarray, a: np.ndarray, b: np.ndarray,
                                c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Closest point of each triangle to each query point, with its barycentric coordinates.

    Ericson, *Real-Time Collision Detection* (2005), section 5.1.5, vectorised.

    Parameters
    ----------
    query
        ``(q, 3)`` points.
    a, b, c
        ``(f, 3)`` triangle vertices.

    Returns
    -------
    (closest, barycentric)
        ``(q, f, 3)`` closest points and ``(q, f, 3)`` their weights on (a, b, c).
    """
    p = query[:, None, :]
    ab, ac = (b - a)[None], (c - a)[None]
    ap, bp, cp = p - a[None], p - b[None], p - c[None]
    d1, d2 = np.sum(ab * ap, -1), np.sum(ac * ap, -1)
    d3, d4 = np.sum(ab * bp, -1), np.sum(ac * bp, -1)
    d5, d6 = np.sum(ab * cp, -1), np.sum(ac * cp, -1)
    va, vb, vc = d3 * d6 - d5 * d4, d5 * d2 - d1 * d6, d1 * d4 - d3 * d2
    with np.errstate(divide="ignore", invalid="ignore"):
        t_ab = d1 / (d1 - d3)
        t_ac = d2 / (d2 - d6)
        t_bc = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        total = va + vb + vc
        v_face, w_face = vb / total, vc / total
    zeros, ones = np.zeros_like(d1), np.ones_like(d1)
    regions = [
        (d1 <= 0) & (d2 <= 0),                                   # vertex a
        (d3 >= 0) & (d4 <= d3),                                  # vertex b
        (vc <= 0) & (d1 >= 0) & (d3 <= 0),                       # edge ab
        (d6 >= 0) & (d5 <= d6),                                  # vertex c
        (vb <= 0) & (d2 >= 0) & (d6 <= 0),                       # edge ac
        (va <= 0) & ((d4 - d3) >= 0) & ((d5 - d6) >= 0),         # edge bc
    ]
    weight_b = np.select(regions, [zeros, ones, t_ab, zeros, zeros, 1.0 - t_bc], v_face)
    weight_c = np.select(regions, [zeros, zeros, zeros, ones, t_ac, t_bc], w_face)
    # a degenerate (zero-area) triangle leaves NaN weights: fall back to its first vertex
    bad = ~(np.isfinite(weight_b) & np.isfinite(weight_c))
    weight_b, weight_c = np.where(bad, 0.0, weight_b), np.where(bad, 0.0, weight_c)
    weights = np.stack([1.0 - weight_b - weight_c, weight_b, weight_c], axis=-1)
    closest = (weights[..., 0:1] * a[None] + weights[..., 1:2] * b[None]
               + weights[..., 2:3] * c[None])
    return closest, weights


def closest_points_on_segments(query: np.ndarray, a: np.ndarray, b: np.ndarray
                               ) -> tuple[np.ndarray, np.ndarray]:
    """Closest point of each segment ``a``-``b`` (``(f, d)``) to each query point (``(q, d)``),
    with its weights on (a, b): ``(q, f, d)`` and ``(q, f, 2)``."""
    ab = (b - a)[None]
    length2 = np.sum(ab * ab, axis=-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.sum((query[:, None, :] - a[None]) * ab, axis=-1) / length2
    t = np.clip(np.nan_to_num(t, nan=0.0), 0.0, 1.0)
    weights = np.stack([1.0 - t, t], axis=-1)
    return a[None] + t[..., None] * ab, weights


def _nearest_hull_points(wear_map: WearRateMap, values: np.ndarray, scaled: np.ndarray,
                         batch: int = 256) -> tuple[np.ndarray, np.ndarray]:
    """For (reduced) points outside the hull: the nearest hull point and its interpolated
    rates."""
    tri = wear_map.triangulation
    facets = tri.convex_hull
    vertices = tri.points[facets]  # (f, r, r): segments in a plane, triangles in space
    nearest = np.empty_like(scaled)
    at_hull = np.empty((scaled.shape[0], values.shape[1]))
    for start in range(0, scaled.shape[0], batch):
        chunk = scaled[start:start + batch]
        if vertices.shape[1] == 2:
            closest, weights = closest_points_on_segments(chunk, vertices[:, 0], vertices[:, 1])
        else:
            closest, weights = closest_points_on_triangles(chunk, vertices[:, 0],
                                                           vertices[:, 1], vertices[:, 2])
        best = np.argmin(np.sum((closest - chunk[:, None, :]) ** 2, axis=-1), axis=1)
        rows = np.arange(chunk.shape[0])
        nearest[start:start + batch] = closest[rows, best]
        corners = values[facets[best]]  # (q, r, m)
        at_hull[start:start + batch] = np.einsum("qk,qkw->qw", weights[rows, best], corners)
    return nearest, at_hull


def _local_gradients(wear_map: WearRateMap, values: np.ndarray, at: np.ndarray) -> np.ndarray:
    """Slope of a least-squares plane through the map points nearest each (reduced) point."""
    k = min(GRADIENT_NEIGHBOURS, wear_map.points.shape[0])
    _, neighbours = wear_map._tree.query(at, k=k)
    offsets = wear_map.triangulation.points[neighbours] - at[:, None, :]  # (q, k, r)
    design = np.concatenate([np.ones(offsets.shape[:2] + (1,)), offsets], axis=-1)
    coefficients = np.linalg.pinv(design, rcond=GRADIENT_RCOND) @ values[neighbours]
    return coefficients[:, 1:, :]  # per scaled unit of each axis


def interpolate(wear_map: WearRateMap, values: np.ndarray, ax: np.ndarray, ay: np.ndarray,
                v: np.ndarray, *, extrapolate: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """Any per-point quantity of the map at (ax, ay, v), linear inside the hull and outside.

    Inside the convex hull of the operating points: linear (barycentric) interpolation on the
    Delaunay simplex holding the point. Outside: the value at the nearest point of the hull,
    continued with the slope of a least-squares plane through the map points nearest to that
    hull point. This is continuous across the hull and follows the local trend of the map,
    where a single plane fitted to all points (the other common choice) would jump at the hull
    and, wear being strongly convex in ay, be wrong at both ends; and where the boundary
    simplex's own slope would be that of a thin sliver, which hull simplices of manoeuvre data
    often are.

    Parameters
    ----------
    wear_map
        The map (its points and triangulation).
    values
        ``(n_points, m)`` what to interpolate.
    ax, ay, v
        Operating conditions [m s-2], [m s-2], [m s-1], broadcastable.
    extrapolate
        If False, points outside the hull get NaN (the caller extrapolates).

    Returns
    -------
    (values, outside)
        ``(n, m)`` and ``(n,)`` whether each point lay outside the hull (extrapolated).
    """
    ax, ay, v = np.broadcast_arrays(*(np.asarray(x, dtype=float).ravel() for x in (ax, ay, v)))
    query, off_span = wear_map.reduced(np.column_stack([ax, ay, v]) / np.asarray(wear_map.scales))
    tri = wear_map.triangulation
    r = query.shape[1]
    values = np.asarray(values, dtype=float)
    simplex = tri.find_simplex(query)
    outside = simplex < 0
    result = np.empty((query.shape[0], values.shape[1]))
    inside = ~outside
    if np.any(inside):
        transform = tri.transform[simplex[inside]]  # (q, r + 1, r)
        partial = np.einsum("qij,qj->qi", transform[:, :r, :], query[inside] - transform[:, r, :])
        weights = np.column_stack([partial, 1.0 - partial.sum(axis=1)])
        result[inside] = np.einsum("qk,qkw->qw", weights,
                                   values[tri.simplices[simplex[inside]]])
    if np.any(outside):
        nearest, at_hull = _nearest_hull_points(wear_map, values, query[outside])
        step = query[outside] - nearest
        if extrapolate:
            slopes = _local_gradients(wear_map, values, nearest)
            result[outside] = at_hull + np.einsum("qa,qaw->qw", step, slopes)
        else:
            result[outside] = np.nan
        # a point on the hull within round-off (or on the plane of flat manoeuvres, which
        # the triangulation only holds joggled) is interpolated, not extrapolated
        on_hull = np.linalg.norm(step, axis=1) <= HULL_TOLERANCE
        rows = np.flatnonzero(outside)[on_hull]
        result[rows] = at_hull[on_hull]
        outside[outside] = ~on_hull
    # off the span of flat manoeuvres the map is constant, which is an extrapolation too
    return result, outside | (off_span > HULL_TOLERANCE)


def evaluate(wear_map: WearRateMap, ax: np.ndarray, ay: np.ndarray, v: np.ndarray
             ) -> tuple[np.ndarray, np.ndarray]:
    """Wear per unit length of each wheel at (ax, ay, v) [kg m-1], and where it extrapolates.

    Inside the hull the logarithm of the wear per unit length is interpolated
    (:func:`interpolate`): wear grows by about the same factor for each step in lateral or
    longitudinal acceleration (it goes roughly with the cube of the forces), so a simplex that
    spans a straight and a curve, where wear differs tenfold, gives their geometric rather than
    their arithmetic mean. Outside the hull the wear itself is continued linearly from the
    nearest hull point, with the slope of a least-squares plane through the nearest
    operating points: continuous at the hull, never the runaway growth an exponential would
    give far out, and cut at zero.

    Returns
    -------
    (rates, outside)
        ``(n, n_wheels)`` [kg m-1] and ``(n,)`` whether each point lay outside the hull.
    """
    logs = np.log(np.maximum(wear_map.rates, RATE_FLOOR))
    rates, outside = interpolate(wear_map, logs, ax, ay, v, extrapolate=False)
    rates = np.exp(rates)
    beyond = np.isnan(rates[:, 0])
    if np.any(beyond):
        ax, ay, v = np.broadcast_arrays(*(np.asarray(x, dtype=float).ravel()
                                          for x in (ax, ay, v)))
        query, _ = wear_map.reduced(np.column_stack([ax[beyond], ay[beyond], v[beyond]])
                                    / np.asarray(wear_map.scales))
        nearest, at_hull = _nearest_hull_points(wear_map, logs, query)
        slopes = _local_gradients(wear_map, np.asarray(wear_map.rates), nearest)
        rates[beyond] = np.maximum(np.exp(at_hull) + np.einsum("qa,qaw->qw", query - nearest,
                                                               slopes), 0.0)
    return rates, outside


def route_wear(wear_map: WearRateMap, time: np.ndarray, speed: np.ndarray, ax: np.ndarray,
               ay: np.ndarray) -> dict[str, np.ndarray | float]:
    """Integrate the map's wear per unit length over a route given as a time series.

    Parameters
    ----------
    wear_map
        The map.
    time
        Increasing times [s].
    speed
        Speed [m s-1], >= 0.
    ax, ay
        Longitudinal and lateral acceleration [m s-2].

    Returns
    -------
    dict
        ``mass`` ``(n_wheels,)`` lost over the route [kg]; ``distance`` [m];
        ``rate`` ``(n, n_wheels)`` wear per unit length at each sample [kg m-1];
        ``outside`` ``(n,)`` extrapolated samples; ``extrapolated_share`` of the distance
        driven outside the map's hull [-].
    """
    time = np.asarray(time, dtype=float)
    speed = np.asarray(speed, dtype=float)
    rate, outside = evaluate(wear_map, ax, ay, speed)
    # trapezoidal integration of (wear per metre) x (metres per second) over time
    mass_rate = rate * speed[:, None]
    dt = np.diff(time)
    mass = np.sum(0.5 * (mass_rate[1:] + mass_rate[:-1]) * dt[:, None], axis=0)
    segment_distance = 0.5 * (speed[1:] + speed[:-1]) * dt
    distance = float(segment_distance.sum())
    segment_outside = 0.5 * (outside[1:].astype(float) + outside[:-1].astype(float))
    share = float(np.sum(segment_outside * segment_distance) / distance) if distance > 0 else 0.0
    return {"mass": mass, "distance": distance, "rate": rate, "outside": outside,
            "extrapolated_share": share}


def band_depth_rate_of(mass_per_length: np.ndarray, wear_map: WearRateMap) -> np.ndarray:
    """Mean worn depth over the tread band, ``(M/L) / (rho 2 pi R d)`` [mm per 1000 km] (eq. 7
    of seed 002)."""
    from wearmaps.maps import band_depth_rate

    return band_depth_rate(np.asarray(mass_per_length), 1.0, wear_map.tread_density,
                           wear_map.radius, wear_map.tread_width)


def rubber_depth_rate_of(mass_per_length: np.ndarray, wear_map: WearRateMap) -> np.ndarray:
    """Mean worn depth of the rubber, ``(M/L) / (rho 2 pi R d land_ratio)`` [mm per 1000 km]:
    what a tread-depth gauge on the ribs reads."""
    from wearmaps.maps import rubber_depth_rate

    rubber_area = 2.0 * np.pi * wear_map.radius * wear_map.tread_width * wear_map.land_ratio
    return rubber_depth_rate(np.asarray(mass_per_length), 1.0, wear_map.tread_density,
                             rubber_area)


def map_from_results(results: list, names: list[str] | None = None, *,
                     bin_size: tuple[float, float, float] = DEFAULT_BIN,
                     scales: tuple[float, float, float] = DEFAULT_SCALES,
                     min_speed: float = MIN_SPEED,
                     min_distance: float = MIN_BIN_DISTANCE) -> WearRateMap:
    """Build a wear-rate map from the ``results.nc`` Datasets of simulated manoeuvres.

    Every Dataset must come from the same tyre and carry the same wheels; their chunks are
    pooled before binning, so manoeuvres driven in several runs count as one set.

    Parameters
    ----------
    results
        Datasets written by ``parrt run``, with ``tyre_wear_rate`` over (wheel, tyre_time) and
        ``vehicle_speed``, ``vehicle_ax``, ``vehicle_ay`` over time.
    names
        What to call each in the map's ``sources`` (file names).

    Raises
    ------
    KeyError
        Naming the missing variable or attribute of a Dataset.
    ValueError
        When the Datasets disagree on wheels or tyre.
    """
    names = names or [f"results {k}" for k in range(len(results))]
    coordinates, masses, distances, sources = [], [], [], []
    wheels = None
    geometry = None
    for data, name in zip(results, names, strict=True):
        for variable in ("tyre_wear_rate", "vehicle_speed", "vehicle_ax", "vehicle_ay"):
            if variable not in data:
                raise KeyError(f"{name}: no variable {variable!r} (written by parrt run)")
        these = tuple(str(w) for w in data["wheel"].values)
        if wheels is None:
            wheels = these
        elif these != wheels:
            raise ValueError(f"{name}: wheels {these} differ from {wheels}")
        try:
            this_geometry = tuple(float(data.attrs[key]) for key in
                                  ("tread_density_kg_m3", "unloaded_radius_m", "tread_width_m",
                                   "land_ratio"))
        except KeyError as missing:
            raise KeyError(f"{name}: no attribute {missing} (written by parrt run)") from None
        if geometry is None:
            geometry = this_geometry
        elif not np.allclose(this_geometry, geometry):
            raise ValueError(f"{name}: tyre {this_geometry} differs from {geometry}")
        c, m, d = operating_samples(data["time"].values, data["vehicle_speed"].values,
                                    data["vehicle_ax"].values, data["vehicle_ay"].values,
                                    data["tyre_time"].values,
                                    data["tyre_wear_rate"].transpose("wheel", "tyre_time").values)
        coordinates.append(c)
        masses.append(m)
        distances.append(d)
        sources.append(f"{name} (scenario {data.attrs.get('scenario_hash', '?')})")
    points, rates, distance = bin_operating_points(
        np.concatenate(coordinates), np.concatenate(masses), np.concatenate(distances),
        bin_size=bin_size, min_speed=min_speed, min_distance=min_distance)
    return WearRateMap(points, rates, distance, wheels, scales, *geometry, tuple(sources))


def map_from_dataset(data) -> WearRateMap:
    """The map of a ``wear_map.nc`` Dataset (:func:`wearmaps.datasets.wear_map_dataset`)."""
    for variable in ("point_ax", "point_ay", "point_v", "wear_per_length", "bin_distance"):
        if variable not in data:
            raise KeyError(f"no variable {variable!r} (written by parrt wear-map)")
    points = np.column_stack([data[f"point_{axis}"].values for axis in AXES])
    scales = tuple(float(data.attrs[f"scale_{axis}"]) for axis in AXES)
    return WearRateMap(points, data["wear_per_length"].transpose("point", "wheel").values,
                       data["bin_distance"].values, tuple(str(w) for w in data["wheel"].values),
                       scales, float(data.attrs["tread_density_kg_m3"]),
                       float(data.attrs["unloaded_radius_m"]), float(data.attrs["tread_width_m"]),
                       float(data.attrs["land_ratio"]),
                       tuple(str(s) for s in np.atleast_1d(data.attrs.get("sources", ""))))
