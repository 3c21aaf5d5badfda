"""Long mileage: conservation, the no-feedback limit, interval convergence, feedback physics."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from toolbox.inputs import InputError
from wearmaps.mileage import PROFILE_FEEDBACK, MileagePlan, long_mileage

RHO = 1150.0
N_THETA, N_Y = 12, 9
CELL_AREA = np.full(N_Y, 2.5e-5)
Y = np.linspace(-1.0, 1.0, N_Y)


def lap_model(wear_per_lap: float = 2e-6, stiffness: float = 4e3):
    """A footprint in miniature: each row's pressure falls as it wears (a Winkler foundation
    of ``stiffness`` per metre of depth, load shared to stay constant), and its lap wear grows as
    pressure to the power 1.25, rounded shoulders carrying more (crown) on the left wheel."""

    def simulate_lap(worn):
        out = {}
        for wheel, crown in (("LF", 0.4), ("RF", -0.2)):
            base = 1.0 + crown * Y ** 2
            depth = np.zeros(N_Y) if worn is None else worn[wheel]
            pressure = np.maximum(base - stiffness * depth, 0.05)
            pressure *= base.sum() / pressure.sum()
            row = wear_per_lap * pressure ** 1.25
            out[wheel] = np.tile(row / N_THETA, (N_THETA, 1))
        return out

    return simulate_lap


def test_mass_is_conserved_and_profiles_follow_it():
    plan = MileagePlan(lap_length=3000.0, distance=4.0e6, interval=5.0e5)
    result = long_mileage(lap_model(), plan, "footprint", RHO, CELL_AREA)
    total = result["wear_mass"].sum(dim=("theta_index", "y_index")).values
    np.testing.assert_allclose(result["mass"].values[-1], total, rtol=1e-12)
    from_profile = (result["rubber_depth_profile"].values[-1] * RHO * CELL_AREA).sum(axis=-1) \
        * N_THETA
    np.testing.assert_allclose(from_profile, total, rtol=1e-12)
    np.testing.assert_allclose(result["distance"].values[-1], plan.distance)
    assert np.all(np.diff(result["mass"].values, axis=0) > 0.0)


def test_without_feedback_a_lap_is_scaled_to_the_distance():
    plan = MileagePlan(lap_length=3000.0, distance=1.0e6, interval=3.0e5)
    model = lap_model()
    result = long_mileage(model, plan, "none", RHO, CELL_AREA)
    lap = model(None)
    for wheel in ("LF", "RF"):
        np.testing.assert_allclose(result["wear_mass"].sel(wheel=wheel).values,
                                   lap[wheel] * plan.distance / plan.lap_length, rtol=1e-12)
    np.testing.assert_allclose(result["extrapolation_factor"].values,
                               np.array([100.0, 100.0, 100.0, 100.0 / 3.0]), rtol=1e-12)


def test_halving_the_interval_converges():
    """The result of an interval and of half of it differ by less than 5 %, and the difference
    falls about as the interval (explicit updates are first order in it)."""
    model = lap_model()
    results = [long_mileage(model, MileagePlan(3000.0, 4.0e6, interval), "footprint", RHO,
                            CELL_AREA) for interval in (1.0e6, 5.0e5, 2.5e5)]
    mass = [r["mass"].values[-1] for r in results]
    profile = [r["rubber_depth_profile"].values[-1] for r in results]
    change = [np.abs(mass[k + 1] / mass[k] - 1.0).max() for k in range(2)]
    shape = [np.abs(profile[k + 1] - profile[k]).max() / profile[k].max() for k in range(2)]
    assert change[0] < 0.05 and shape[0] < 0.05
    assert change[1] < 0.7 * change[0] and shape[1] < 0.7 * shape[0]


def test_feedback_evens_out_the_profile():
    """Worn rows carry less pressure, so they wear less: with feedback the profile is flatter
    than the new tyre's lap scaled up."""
    plan = MileagePlan(3000.0, 4.0e6, 2.5e5)
    with_feedback = long_mileage(lap_model(), plan, "footprint", RHO, CELL_AREA)
    without = long_mileage(lap_model(), plan, "none", RHO, CELL_AREA)
    for wheel in ("LF", "RF"):
        fed = with_feedback["rubber_depth_profile"].sel(wheel=wheel).values[-1]
        new = without["rubber_depth_profile"].sel(wheel=wheel).values[-1]
        assert fed.max() - fed.min() < 0.8 * (new.max() - new.min())


def test_bad_plans_and_names_are_refused():
    with pytest.raises(InputError, match="mileage.interval"):
        MileagePlan(3000.0, 1e6, 1000.0)
    with pytest.raises(InputError, match="mileage.distance"):
        MileagePlan(3000.0, -1.0, 1e5)
    with pytest.raises(InputError, match="footprint"):
        long_mileage(lap_model(), MileagePlan(3000.0, 1e6, 1e5), "footprnt", RHO, CELL_AREA)
    assert PROFILE_FEEDBACK.names() == ["none", "footprint"]


def test_results_take_the_mileage_in_their_own_coordinates():
    """``with_mileage`` puts a mileage on the results' wheels, theta and y, with units."""
    from wearmaps.datasets import with_mileage

    plan = MileagePlan(3000.0, 1.0e6, 3.0e5)
    fed = long_mileage(lap_model(), plan, "footprint", RHO, CELL_AREA)
    base = long_mileage(lap_model(), plan, "none", RHO, CELL_AREA)
    results = xr.Dataset(
        {"wear_mass": (("wheel", "theta", "y"), np.ones((2, N_THETA, N_Y)), {"units": "kg"})},
        coords={"wheel": ["LF", "RF"], "theta": np.arange(N_THETA) * 0.5,
                "y": ("y", Y, {"units": "m"})})
    data = with_mileage(results, fed, base)
    np.testing.assert_array_equal(data["y"].values, Y)
    np.testing.assert_allclose(data["mileage_distance"].values, [3e5, 6e5, 9e5, 1e6])
    assert data["mileage_distance"].attrs["units"] == "m"
    np.testing.assert_array_equal(data["mileage_wear_mass"].values, fed["wear_mass"].values)
    np.testing.assert_array_equal(data["mileage_mass_no_feedback"].values, base["mass"].values)
    for name in ("mileage_rubber_depth_profile", "mileage_rubber_depth_profile_no_feedback"):
        assert data[name].dims == ("mileage_distance", "wheel", "y")
        assert data[name].attrs["units"] == "m"
    assert "without profile feedback" in data["mileage_mass_no_feedback"].attrs["long_name"]
    assert data.attrs["mileage_profile_feedback"] == "footprint"
    assert data.attrs["mileage_update_interval_m"] == 3e5
    with pytest.raises(ValueError, match="wheels"):
        with_mileage(results.sel(wheel=["RF", "LF"]), fed)
