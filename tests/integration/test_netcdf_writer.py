"""The one netCDF writer of every output (toolbox.files.write_netcdf): compressed, and every value
read back as it was written, to the last bit."""

from __future__ import annotations

import warnings

import netCDF4
import numpy as np
import pytest
import xarray as xr

from toolbox.files import LONG_TEXT, exact_step_packing, write_netcdf
from wearmaps.datasets import results_dataset


def _same_bits(back: np.ndarray, written: np.ndarray) -> bool:
    """Equal element by element; floats to the bit (signed zeros and subnormals told apart),
    NaN at the same places (a NaN's payload is not a value)."""
    if written.dtype.kind != "f":
        return np.array_equal(back, written)
    if back.dtype != written.dtype or back.shape != written.shape:
        return False
    nan = np.isnan(written)
    if not np.array_equal(np.isnan(back), nan):
        return False
    bits = np.dtype(f"u{written.dtype.itemsize}")
    return np.array_equal(back[~nan].view(bits), written[~nan].view(bits))


def _assert_identical(path, data: xr.Dataset) -> None:
    with xr.open_dataset(path) as back:
        back = back.load()
    assert set(back.variables) == set(data.variables)
    for name, variable in data.variables.items():
        assert back[name].dims == variable.dims, name
        if variable.dtype.kind not in "OUS":
            assert back[name].dtype == variable.dtype, name
        assert _same_bits(back[name].values, variable.values), name
        assert back[name].attrs == variable.attrs, name
    assert back.attrs == data.attrs


def _awkward_dataset() -> xr.Dataset:
    """Every kind of value an output holds, with the floats a compressor could get wrong."""
    rng = np.random.default_rng(19)
    n = 5000
    time = np.arange(n) * 0.005
    # a simulated force: smooth, with full-precision noise in the low bits
    force = 3000.0 * np.sin(2.0 * np.pi * 0.3 * time) + rng.normal(0.0, 1.0, n)
    awkward = rng.normal(size=n)
    awkward[::97] = np.nan
    awkward[1::89] = np.inf
    awkward[2::83] = -np.inf
    awkward[3::79] = -0.0
    awkward[4::73] = 5e-324  # the smallest subnormal
    awkward[5::71] = np.finfo(float).max
    labels = np.array([f"S{1 + k // 700}" for k in range(n)])  # one per sample, long
    return xr.Dataset(
        {"force": (("wheel", "time"), np.stack([force, -force]), {"units": "N"}),
         "awkward": ("time", awkward, {"units": "1", "long_name": "NaN, inf, -0, subnormals"}),
         "single": ("time", force.astype(np.float32), {"units": "N"}),
         "index": ("time", np.arange(n, dtype=np.int64) // 700, {"units": "1"}),
         "small": ("time", (np.arange(n) % 7).astype(np.int8), {"units": "1"}),
         "flag": ("time", force > 0.0, {"long_name": "pushing"}),
         "section": ("time", labels, {"long_name": "section at each sample"}),
         "accented": ("wheel", np.array(["gauche µ", "droite °"]), {}),
         "map": (("wheel", "theta", "y"), rng.random((2, 40, 6)) * 1e-7, {"units": "kg"})},
        coords={"time": ("time", time, {"units": "s", "standard_name": "time"}),
                "wheel": ("wheel", ["LF", "RF"]),
                "theta": ("theta", np.linspace(0.0, 2.0 * np.pi, 40, endpoint=False)),
                "y": ("y", np.linspace(-0.08, 0.08, 6))},
        attrs={"Conventions": "CF-1.10", "distance_m": 1486.0, "note": "a, b; c"},
    )


def test_every_kind_of_value_reads_back_to_the_bit(tmp_path):
    data = _awkward_dataset()
    path = write_netcdf(data, tmp_path / "awkward.nc")
    _assert_identical(path, data)
    # what the compressor is for: the file is smaller than the raw values
    raw = sum(v.values.nbytes for v in data.variables.values() if v.dtype.kind in "fiub")
    assert path.stat().st_size < raw


def test_long_labels_are_deflated_short_ones_stay_strings(tmp_path):
    data = _awkward_dataset()
    assert data["section"].size > LONG_TEXT >= data["wheel"].size
    path = write_netcdf(data, tmp_path / "labels.nc")
    with xr.open_dataset(path) as back:
        assert back["section"].encoding["zlib"]
        assert back["wheel"].dtype.kind in "OU"
    plain = tmp_path / "plain.nc"
    data[["section"]].to_netcdf(plain, engine="netcdf4")
    packed = write_netcdf(data[["section"]], tmp_path / "packed.nc")
    # a label per sample as variable-length strings costs tens of bytes each; deflated, less
    assert packed.stat().st_size < plain.stat().st_size / 4


def test_a_file_read_back_and_written_again_is_unchanged(tmp_path):
    data = _awkward_dataset()
    first = write_netcdf(data, tmp_path / "first.nc")
    with xr.open_dataset(first) as read:
        second = write_netcdf(read.load(), tmp_path / "second.nc")
    _assert_identical(second, data)


@pytest.fixture
def results() -> xr.Dataset:
    """A results.nc as the pipeline builds it (wearmaps.datasets.results_dataset), on
    synthetic histories."""
    rng = np.random.default_rng(4)
    wheels = ["LF", "RF", "LR", "RR"]
    n_hub, n_tyre, n_theta, n_y = 600, 1500, 50, 8
    hub_time = np.arange(n_hub) * 0.005
    tyre_time = 0.001 + np.arange(n_tyre) * 0.002
    hub = xr.Dataset(
        {name: (("time", "wheel"), rng.normal(size=(n_hub, 4)), {"units": "1"})
         for name in ("Fx", "Fy", "Fz", "Mz", "slip_angle", "slip_ratio", "camber",
                      "wheel_speed", "hub_speed", "drive_torque")}
        | {name: ("time", rng.normal(size=n_hub), {"units": "1"})
           for name in ("speed", "ax", "ay")}
        | {"distance": ("time", np.cumsum(rng.random(n_hub)), {"units": "m"})},
        coords={"time": hub_time, "wheel": wheels})
    tyre_runs = xr.Dataset(
        {name: (("wheel", "time"), rng.normal(size=(4, n_tyre)), {"units": "1"})
         for name in ("Fx", "Fy", "Mz", "friction_power", "wear_rate")},
        coords={"time": tyre_time, "wheel": wheels})
    mass = rng.random((4, n_theta, n_y)) * 1e-7
    return results_dataset(
        wheels, np.linspace(0.0, 2.0 * np.pi, n_theta, endpoint=False),
        np.linspace(-0.07, 0.07, n_y), mass, mass / 1.2e-4, (mass / 1.2e-4).mean(axis=1),
        [f"S{k}" for k in range(1, 12)], rng.random((4, 11)) * 1e-6, rng.random(4),
        rng.random(4), 1486.0, tyre_runs, hub, "name: test\n", "abc123",
        {"tyre": "reference", "tread_density_kg_m3": 1200.0})


def test_results_dataset_reads_back_to_the_bit(results, tmp_path):
    path = write_netcdf(results, tmp_path / "results.nc")
    _assert_identical(path, results)


def _stored(path, name: str) -> tuple[np.dtype, dict]:
    """The dtype a variable has on disk and its attributes, as netCDF-C gives them."""
    with netCDF4.Dataset(path) as handle:
        variable = handle[name]
        return variable.dtype, {key: variable.getncattr(key) for key in variable.ncattrs()}


def _series() -> dict[str, np.ndarray]:
    """Series that are exact multiples of a step, and look-alikes that are not."""
    k = np.arange(4000)
    # dt added up: integer-like, but the running sum drifts off k dt by a few ulps
    summed = np.cumsum(np.full(k.size, 0.005)) - 0.005
    assert not np.array_equal(summed, k * 0.005)  # the look-alike this test is about
    one_ulp_off = k * 0.005
    one_ulp_off[1234] = np.nextafter(one_ulp_off[1234], np.inf)
    signed_zero = k * 0.005
    signed_zero[0] = -0.0
    with_nan = k * 0.005
    with_nan[7] = np.nan
    with_inf = k * 0.005
    with_inf[-1] = np.inf
    # every value k 5 ms, but the last k beyond int32: stays float64
    too_many_steps = k * 0.005
    too_many_steps[-1] = 2.0 ** 33 * 0.005
    assert np.array_equal(np.rint(too_many_steps / 0.005) * 0.005, too_many_steps)
    return {
        "k_dt": k * 0.005,                          # exact: k times 5 ms
        "offset_k_dt": 0.001 + k * 0.002,           # exact: chunk centres, 1 ms + k 2 ms
        "large_step": 12.5 + k * 1e6,               # exact, an offset that is not a multiple
        "summed": summed,
        "one_ulp_off": one_ulp_off,
        "signed_zero": signed_zero,
        "with_nan": with_nan,
        "with_inf": with_inf,
        "too_many_steps": too_many_steps,
        "angle": np.linspace(0.0, 2.0 * np.pi, k.size, endpoint=False),  # not k times a step
        "noise": np.random.default_rng(7).normal(size=k.size),
    }


PACKED = ("k_dt", "offset_k_dt", "large_step")


def test_a_series_of_exact_steps_is_stored_as_integers_and_read_back_to_the_bit(tmp_path):
    series = _series()
    data = xr.Dataset({name: ("sample", values, {"units": "s"})
                       for name, values in series.items()},
                      coords={"time": ("time", series["k_dt"], {"units": "s"})})
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no SerializationWarning about a missing _FillValue
        path = write_netcdf(data, tmp_path / "series.nc")
    _assert_identical(path, data)
    for name in (*series, "time"):
        dtype, attrs = _stored(path, name)
        packed = name in (*PACKED, "time")
        assert (dtype == np.int32) == packed, name
        assert ("scale_factor" in attrs) == packed, name
        if packed and name != "time":
            # packed data that is not a coordinate declares its missing value (CF 8.1)
            assert attrs["_FillValue"] == np.iinfo(np.int32).min + 1, name
    # a reader without xarray (netCDF4 scales the integers itself) gets the same bits
    with netCDF4.Dataset(path) as handle:
        for name in (*PACKED, "time"):
            back = np.ma.getdata(handle[name][:])
            expected = data[name].values
            assert back.dtype == np.float64 and not np.ma.is_masked(handle[name][:]), name
            assert np.array_equal(back.view(np.uint64), expected.view(np.uint64)), name


def test_a_packing_is_offered_only_when_it_is_lossless():
    series = _series()
    for name, values in series.items():
        packing = exact_step_packing(xr.Variable("sample", values), name)
        assert (packing is not None) == (name in PACKED), name
        if packing is not None:
            # decoded by hand as CF defines it: k scale_factor + add_offset, in float64
            counts = np.rint((values - packing.get("add_offset", 0.0)) / packing["scale_factor"])
            decoded = counts * packing["scale_factor"] + packing.get("add_offset", 0.0)
            assert np.array_equal(decoded.view(np.uint64), values.view(np.uint64)), name
    # only one-dimensional float64 series are considered
    k = np.arange(100)
    assert exact_step_packing(xr.Variable(("a", "b"), np.stack([k * 0.5, k * 0.5])), "x") is None
    assert exact_step_packing(xr.Variable("a", (k * 0.5).astype(np.float32)), "a") is None
    assert exact_step_packing(xr.Variable("a", np.full(100, 3.0)), "a") is None  # no step
    assert exact_step_packing(xr.Variable("a", k[:2] * 0.5), "a") is None  # too short
