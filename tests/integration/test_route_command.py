"""`parrt wear-map` and `parrt route`: routes from CSV, netCDF and track files; bad input."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from scenarios.cli import main
from tests.wearmaps.test_route import exponential_wear, manoeuvre, synthetic_results
from wearmaps.route import map_from_results, route_wear

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def maps(tmp_path_factory):
    """Two results files of synthetic manoeuvres, and the map built from them."""
    base = tmp_path_factory.mktemp("maps")
    files = []
    for k, (v0, v1, ay) in enumerate(((8.0, 28.0, 2.5), (28.0, 8.0, -2.5), (10.0, 30.0, -1.0),
                                      (30.0, 10.0, 1.0))):
        path = base / f"results_{k}.nc"
        synthetic_results(*manoeuvre(30.0, v0, v1, ay), exponential_wear).to_netcdf(path)
        files.append(path)
    assert main(["wear-map", *map(str, files), "-o", str(base / "wear_map.nc")]) == 0
    return base, files


def route_samples():
    t, speed, ax, ay = manoeuvre(20.0, 12.0, 24.0, 1.5)
    return t, speed, ax, ay


def expected_mass(files):
    wear_map = map_from_results([xr.open_dataset(f) for f in files])
    return route_wear(wear_map, *route_samples()[:2], *route_samples()[2:])["mass"]


def write_csv(path: Path, header: str, t, speed, ax, ay, speed_factor=1.0) -> Path:
    rows = [header] + [f"{a:.6f},{b * speed_factor:.9f},{c:.9f},{d:.9f}"
                       for a, b, c, d in zip(t, speed, ax, ay, strict=True)]
    path.write_text("# a route\n" + "\n".join(rows) + "\n")
    return path


def test_a_csv_route_gives_the_map_integral_per_wheel(maps, tmp_path, capsys):
    base, files = maps
    route = write_csv(tmp_path / "route.csv", "time [s],speed [km/h],ax [m/s2],ay [m s-2]",
                      *route_samples(), speed_factor=3.6)
    out = tmp_path / "out"
    assert main(["route", str(route), "-o", str(out), "--map", str(base / "wear_map.nc"),
                 "--laps", "3"]) == 0
    result = xr.open_dataset(out / "route_wear.nc")
    np.testing.assert_allclose(result["mass"].values, 3 * expected_mass(files), rtol=1e-6)
    assert result["rubber_depth_rate"].attrs["units"] == "mm (1000 km)-1"
    assert result["band_depth_rate"].attrs["units"] == "mm (1000 km)-1"
    assert result.attrs["laps"] == 3
    printed = capsys.readouterr().out
    assert "LF" in printed and "route_wear.nc" in printed
    # the table's figures are the file's, in the table's units
    from scenarios.route_command import load_map, read_route, route_summary

    rows = route_summary(load_map([base / "wear_map.nc"]), read_route(route), 3)["rows"]
    for row, per_length, mass in zip(rows, result["mass_per_distance"].values,
                                     result["mass"].values, strict=True):
        assert float(row["per km [mg/km]"]) == pytest.approx(per_length * 1e9, abs=0.06)
        assert float(row["mass lost [g]"]) == pytest.approx(mass * 1e3, abs=6e-4)
    # the results files themselves serve as the map too
    again = tmp_path / "again"
    assert main(["route", str(route), "-o", str(again),
                 *[a for f in files for a in ("--map", str(f))]]) == 0
    np.testing.assert_allclose(xr.open_dataset(again / "route_wear.nc")["mass"].values,
                               expected_mass(files), rtol=1e-6)


def test_a_netcdf_route_with_units_is_read(maps, tmp_path):
    base, files = maps
    t, speed, ax, ay = route_samples()
    xr.Dataset({"speed": ("time", speed, {"units": "m s-1"}),
                "ax": ("time", ax, {"units": "m s-2"}),
                "ay": ("time", ay, {"units": "m s-2"})},
               coords={"time": ("time", t, {"units": "s"})}).to_netcdf(tmp_path / "route.nc")
    out = tmp_path / "out"
    assert main(["route", str(tmp_path / "route.nc"), "-o", str(out), "--map",
                 str(base / "wear_map.nc")]) == 0
    np.testing.assert_allclose(xr.open_dataset(out / "route_wear.nc")["mass"].values,
                               expected_mass(files), rtol=1e-6)


def test_a_track_file_is_driven_at_its_nominal_speeds(maps, tmp_path):
    base, _ = maps
    out = tmp_path / "out"
    track = ROOT / "scenarios" / "tracks" / "calm_route.yaml"
    assert main(["route", str(track), "-o", str(out), "--map", str(base / "wear_map.nc")]) == 0
    result = xr.open_dataset(out / "route_wear.nc")
    assert result.attrs["distance_m"] == pytest.approx(2530.0, rel=1e-3)
    assert np.all(result["mass"].values > 0.0)


@pytest.mark.parametrize(("header", "message"), [
    ("time [s],v [m/s],ax [m/s2]", "no column 'ay'"),
    ("time [s],v [m/s],ax [m/s2],ay [m/s2],yaw [rad/s]", "unknown column 'yaw'"),
    ("time [s],v [mph],ax [m/s2],ay [m/s2]", "unit 'mph'"),
    ("time [s],v,ax [m/s2],ay [m/s2]", "no unit given"),
])
def test_bad_csv_routes_are_input_errors(maps, tmp_path, capsys, header, message):
    base, _ = maps
    t, speed, ax, ay = route_samples()
    columns = header.count(",") + 1
    rows = [header] + [",".join(f"{x:.6f}" for x in (a, b, c, d, 0.0)[:columns])
                       for a, b, c, d in zip(t, speed, ax, ay, strict=True)]
    route = tmp_path / "route.csv"
    route.write_text("\n".join(rows) + "\n")
    out = tmp_path / "out"
    assert main(["route", str(route), "-o", str(out), "--map", str(base / "wear_map.nc")]) == 2
    error = capsys.readouterr().err
    assert message in error and str(route) in error
    assert not out.exists() or not list(out.iterdir())


def test_a_map_from_results_without_the_car_motion_is_an_input_error(maps, tmp_path, capsys):
    _, files = maps
    old = tmp_path / "old_results.nc"
    xr.open_dataset(files[0]).drop_vars("vehicle_ax").to_netcdf(old)
    assert main(["wear-map", str(old), "-o", str(tmp_path / "map.nc")]) == 2
    error = capsys.readouterr().err
    assert "vehicle_ax" in error and str(old) in error
    assert not (tmp_path / "map.nc").exists()


def test_a_route_with_falling_time_is_an_input_error(maps, tmp_path, capsys):
    base, _ = maps
    t, speed, ax, ay = route_samples()
    route = write_csv(tmp_path / "route.csv", "time [s],v [m/s],ax [m/s2],ay [m/s2]",
                      t[::-1], speed, ax, ay)
    assert main(["route", str(route), "-o", str(tmp_path / "out"), "--map",
                 str(base / "wear_map.nc")]) == 2
    assert "time does not increase" in capsys.readouterr().err
