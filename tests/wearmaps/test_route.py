"""Route extrapolation: the map's interpolation and extrapolation, binning, integration."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from wearmaps.datasets import wear_map_dataset
from wearmaps.route import (
    WearRateMap,
    bin_operating_points,
    closest_points_on_triangles,
    evaluate,
    interpolate,
    map_from_dataset,
    map_from_results,
    operating_samples,
    route_wear,
)

WHEELS = ("LF", "RF")


def linear_wear(ax, ay, v):
    """A wear per unit length [kg/m] that is linear in (ax, ay, v), different per wheel."""
    return np.column_stack([2e-8 + 4e-9 * ax + 6e-9 * ay + 1e-10 * v,
                            2e-8 + 4e-9 * ax - 6e-9 * ay + 2e-10 * v])


def exponential_wear(ax, ay, v):
    """A wear per unit length [kg/m] whose logarithm is linear: what the map interpolates."""
    return np.exp(np.log(linear_wear(0.0, 0.0, 20.0)) + np.column_stack(
        [0.3 * ax + 0.8 * ay + 0.01 * v, 0.3 * ax - 0.8 * ay + 0.02 * v]))


def convex_wear(ax, ay, v):
    """Wear growing with the square of the acceleration, as real wear does (roughly)."""
    return np.column_stack([1e-8 * (ax ** 2 + ay ** 2) + 1e-10 * v,
                            1e-8 * (ax ** 2 + 2 * ay ** 2) + 2e-10 * v])


@pytest.fixture(scope="module")
def scattered():
    rng = np.random.default_rng(7)
    points = np.column_stack([rng.uniform(-1.0, 1.0, 200), rng.uniform(-2.0, 2.0, 200),
                              rng.uniform(14.0, 28.0, 200)])
    return points


def test_a_linear_quantity_is_interpolated_and_extrapolated_exactly(scattered):
    wear_map = WearRateMap(scattered, linear_wear(*scattered.T), np.ones(200), WHEELS)
    rng = np.random.default_rng(8)
    query = np.column_stack([rng.uniform(-1.5, 1.5, 400), rng.uniform(-2.5, 2.5, 400),
                             rng.uniform(8.0, 35.0, 400)])
    values, outside = interpolate(wear_map, wear_map.rates, *query.T)
    assert 0.2 < outside.mean() < 0.95  # both branches are exercised
    np.testing.assert_allclose(values, linear_wear(*query.T), rtol=1e-9)


def test_wear_that_grows_by_a_factor_per_step_is_interpolated_exactly(scattered):
    """Inside the hull the map interpolates the logarithm of the wear: an exponential law
    comes out exact; outside, the wear is continued linearly, below the exponential."""
    wear_map = WearRateMap(scattered, exponential_wear(*scattered.T), np.ones(200), WHEELS)
    rng = np.random.default_rng(9)
    query = np.column_stack([rng.uniform(-1.5, 1.5, 400), rng.uniform(-2.5, 2.5, 400),
                             rng.uniform(8.0, 35.0, 400)])
    rates, outside = evaluate(wear_map, *query.T)
    assert 0.2 < outside.mean() < 0.95
    exact = exponential_wear(*query.T)
    np.testing.assert_allclose(rates[~outside], exact[~outside], rtol=1e-9)
    # a linear continuation of a convex law stays about at or below it (the local plane is
    # fitted over neighbours a little way in, so its slope can be a little steep)
    assert np.all(rates[outside] <= 1.15 * exact[outside]) and np.all(rates >= 0.0)
    assert np.median(rates[outside] / exact[outside]) < 1.0


def test_extrapolation_is_continuous_across_the_hull_and_never_negative(scattered):
    wear_map = WearRateMap(scattered, convex_wear(*scattered.T), np.ones(200), WHEELS)
    ts = np.linspace(0.0, 4.0, 4001)
    ray = scattered.mean(axis=0) + ts[:, None] * np.array([0.2, 1.0, 1.5])
    rates, outside = evaluate(wear_map, *ray.T)
    crossing = int(np.argmax(outside))
    assert 0 < crossing < ts.size - 1
    steps = np.abs(np.diff(rates, axis=0))
    # no jump where the hull is crossed: the step there is like its neighbours'
    assert np.all(steps[crossing - 1] <= 3.0 * np.median(steps[crossing - 50:crossing + 50],
                                                         axis=0) + 1e-15)
    # far outside, towards standstill, the wear falls but stays positive
    low = np.array([[0.0, 0.0, 14.0]]) + np.linspace(0, 1, 5)[:, None] * np.array([0, 0, -40.0])
    below, _ = evaluate(wear_map, *low.T)
    assert np.all(below > 0.0) and np.all(np.diff(below, axis=0) <= 0.0)


def test_manoeuvres_on_a_plane_extrapolate_flat_across_it():
    """Manoeuvres all at ax = 0 say nothing of ax: the map is constant along it."""
    rng = np.random.default_rng(3)
    points = np.column_stack([np.zeros(60), rng.uniform(-2, 2, 60), rng.uniform(14, 28, 60)])
    wear_map = WearRateMap(points, convex_wear(*points.T), np.ones(60), WHEELS)
    on_plane, _ = evaluate(wear_map, 0.0, 1.0, 20.0)
    off_plane, outside = evaluate(wear_map, 0.8, 1.0, 20.0)
    assert outside.all()
    np.testing.assert_allclose(off_plane, on_plane, rtol=1e-9)


def test_closest_point_on_a_triangle_covers_every_region():
    a, b, c = np.array([[0.0, 0, 0]]), np.array([[1.0, 0, 0]]), np.array([[0.0, 1, 0]])
    query = np.array([[-1.0, -1, 2],   # vertex a
                      [2.0, -0.5, 1],  # vertex b
                      [-0.2, 3, 0],    # vertex c
                      [0.5, -1, 1],    # edge ab
                      [-1.0, 0.5, 0],  # edge ac
                      [1.0, 1, -1],    # edge bc
                      [0.2, 0.2, 5]])  # face
    expected = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0.5, 0, 0], [0, 0.5, 0],
                         [0.5, 0.5, 0], [0.2, 0.2, 0]])
    closest, weights = closest_points_on_triangles(query, a, b, c)
    np.testing.assert_allclose(closest[:, 0], expected, atol=1e-12)
    np.testing.assert_allclose(weights[:, 0].sum(axis=1), 1.0)
    assert np.all(weights >= -1e-12)


def test_binning_keeps_the_mass_and_averages_where_the_distance_was():
    rng = np.random.default_rng(5)
    n = 5000
    coordinates = np.column_stack([rng.normal(0, 0.3, n), rng.normal(0, 1.0, n),
                                   rng.uniform(0.0, 30.0, n)])
    distance = coordinates[:, 2] * 0.002
    mass = linear_wear(*coordinates.T) * distance[:, None]
    points, rates, bin_distance = bin_operating_points(coordinates, mass, distance,
                                                       min_distance=0.0)
    kept = coordinates[:, 2] >= 1.0
    np.testing.assert_allclose((rates * bin_distance[:, None]).sum(axis=0),
                               mass[kept].sum(axis=0), rtol=1e-12)
    np.testing.assert_allclose(bin_distance.sum(), distance[kept].sum(), rtol=1e-12)
    # a linear law survives distance-weighted binning exactly
    np.testing.assert_allclose(rates, linear_wear(*points.T), rtol=1e-9)


def synthetic_results(time, speed, ax, ay, law, chunk=0.004):
    """A results.nc-like Dataset whose tyres lose ``law`` (kg/m) times speed."""
    edges = np.arange(time[0], time[-1] + 1e-12, chunk)
    centres = 0.5 * (edges[1:] + edges[:-1])
    at = [np.interp(centres, time, x) for x in (ax, ay, speed)]
    wear_rate = law(*at) * at[2][:, None]
    return xr.Dataset(
        {"tyre_wear_rate": (("wheel", "tyre_time"), wear_rate.T),
         "vehicle_speed": ("time", speed), "vehicle_ax": ("time", ax),
         "vehicle_ay": ("time", ay)},
        coords={"wheel": list(WHEELS), "time": time, "tyre_time": centres},
        attrs={"tread_density_kg_m3": 1150.0, "unloaded_radius_m": 0.317,
               "tread_width_m": 0.145, "land_ratio": 0.7, "scenario_hash": "abc"})


def manoeuvre(duration, v0, v1, ay_peak, seed=0):
    """A speed change with a curve on top, sampled at 200 Hz."""
    t = np.arange(0.0, duration, 0.005)
    speed = v0 + (v1 - v0) * t / duration
    ax = np.full_like(t, (v1 - v0) / duration)
    ay = ay_peak * np.sin(np.pi * t / duration) ** 2
    return t, speed, ax, ay


def test_a_map_built_from_manoeuvres_gives_the_wear_of_another_route():
    law = exponential_wear
    runs = [synthetic_results(*manoeuvre(20.0, v0, v1, ay), law)
            for v0, v1, ay in ((14.0, 22.0, 2.0), (22.0, 28.0, -2.0), (28.0, 16.0, 1.5),
                               (16.0, 14.0, -1.8))]
    wear_map = map_from_results(runs, [f"m{k}" for k in range(len(runs))])
    t, speed, ax, ay = manoeuvre(30.0, 15.0, 26.0, 1.2)
    wear = route_wear(wear_map, t, speed, ax, ay)
    exact = np.trapezoid(law(ax, ay, speed) * speed[:, None], t, axis=0)
    # not to round-off: a bin's rate is the mean over its chunks, which for a convex law lies a
    # little above the law at the bin's centroid; and where the route leaves the hull along a
    # direction the neighbouring manoeuvres hardly span, the extrapolation is flat in it
    np.testing.assert_allclose(wear["mass"], exact, rtol=0.01)
    assert wear["distance"] == pytest.approx(np.trapezoid(speed, t))
    # round trip through the file format
    again = map_from_dataset(wear_map_dataset(wear_map))
    np.testing.assert_array_equal(again.rates, wear_map.rates)
    assert again.wheels == WHEELS and again.scales == wear_map.scales


def test_convex_wear_is_reproduced_within_a_few_percent_on_a_route_inside_the_map():
    """Curves both ways at three steady speeds; the route is another curve at another speed."""
    runs = [synthetic_results(*manoeuvre(20.0, v, v, ay), convex_wear)
            for v in (13.0, 20.0, 27.0) for ay in (2.2, -2.2)]
    wear_map = map_from_results(runs)
    t, speed, ax, ay = manoeuvre(40.0, 18.0, 18.0, 2.0)
    wear = route_wear(wear_map, t, speed, ax, ay)
    exact = np.trapezoid(convex_wear(ax, ay, speed) * speed[:, None], t, axis=0)
    assert wear["extrapolated_share"] < 0.05
    np.testing.assert_allclose(wear["mass"], exact, rtol=0.03)


def test_results_without_the_car_motion_are_refused():
    data = synthetic_results(*manoeuvre(5.0, 14.0, 20.0, 1.0), linear_wear)
    with pytest.raises(KeyError, match="vehicle_ay"):
        map_from_results([data.drop_vars("vehicle_ay")], ["old.nc"])


def test_operating_samples_keep_mass_and_distance():
    t, speed, ax, ay = manoeuvre(10.0, 10.0, 20.0, 1.0)
    data = synthetic_results(t, speed, ax, ay, linear_wear)
    coordinates, mass, distance = operating_samples(
        t, speed, ax, ay, data["tyre_time"].values, data["tyre_wear_rate"].values)
    chunk = 0.004
    np.testing.assert_allclose(mass.sum(axis=0),
                               data["tyre_wear_rate"].values.sum(axis=1) * chunk, rtol=1e-12)
    assert distance.sum() == pytest.approx(np.trapezoid(speed, t), rel=1e-3)
    assert coordinates.shape == (data["tyre_time"].size, 3)
