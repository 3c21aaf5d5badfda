"""``parrt diagnose`` on a recording of wear per wheel and cycle: the files it writes, the
concealed factor named, cycles given as track files driven by the car, and bad wear input
refused with exit 2 naming the file and key."""

from __future__ import annotations

import json
import warnings
from pathlib import Path

import numpy as np
import pytest

from scenarios.cli import main
from tests.diagnose import wear_cases as wc
from tests.vehicle.synthetic_table import make_table

ROOT = Path(__file__).resolve().parents[2]
CYCLES = ["town", "rural", "motorway", "hills", "sport", "calm"]


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    folder = tmp_path_factory.mktemp("wear")
    make_table().to_netcdf(folder / "table.nc")
    drive = (ROOT / "scenarios" / "diagnose_example.yaml").read_text(encoding="utf-8")
    drive = drive.replace("vehicle: vehicles/", f"vehicle: {ROOT}/scenarios/vehicles/")
    drive = drive.replace("tyre: tyres/reference_195_65_R15.yaml", "tyre_table: table.nc")
    (folder / "car.yaml").write_text(drive, encoding="utf-8")
    wc.write_map(folder / "map.nc")
    return folder


def _run(folder, csv, cmap, out, *extra):
    return main(["diagnose", str(csv), "--column-map", str(cmap), "--scenario",
                 str(folder / "car.yaml"), "--wear-map", str(folder / "map.nc"), "-o", str(out),
                 *extra])


def test_a_worn_wheel_is_named_from_the_command_line(folder, capsys):
    csv, cmap = wc.write_wear_csv(folder, CYCLES, lambda i, n, w: 1.4 if w == "RR" else 1.0,
                                  rng=np.random.default_rng(7), noise=0.05)
    out = folder / "out"
    assert _run(folder, csv, cmap, out, "--wear-noise", "0.05") == 0
    info = json.loads((out / "diagnosis.json").read_text())
    for key in ("verdict", "mechanism", "locations", "parameters", "heldout_error_before",
                "heldout_error_after"):
        assert key in info
    assert info["mechanism"] == "wheel_factor"
    value = info["parameters"]["wheel_factor.factor[RR]"]
    assert abs(value["value"] - 1.4) < max(3 * value["error"], 0.07)
    assert abs(info["calibration"]["abrasion_factor_with_mechanism"]["value"] / 1.7 - 1) < 0.05
    assert {loc["wheel"] for loc in info["locations"]} == {"RR"}
    assert info["heldout_error_after"] < info["heldout_error_before"]
    import xarray as xr

    with xr.open_dataset(out / "diagnosis.nc") as ds:
        assert {"measured", "predicted_before", "predicted_after"} <= set(ds)
        assert ds["measured"].dims == ("cycle", "wheel")
        # the map is sampled from the law: its prediction over each route is the law's
        # integral (the map interpolates log-linearly between grid points)
        law = np.stack([wc.true_rate(name) for name in CYCLES])
        assert np.allclose(ds["predicted_model"].values, law, rtol=0.03)
    page = (out / "report.html").read_text()
    assert page.count("data:image/png;base64,") == 3 and "Left out of the model" in page
    assert "wheel factor" in capsys.readouterr().out


TRACK = """name: {name}
transition_length: 20.0
sections:
  - {{label: A, kind: straight, length: 60, initial_speed: "{v} km/h", final_speed: "{v} km/h"}}
  - {{label: B, kind: curve, length: 120, initial_speed: "{v} km/h", final_speed: "{v} km/h",
      radius: {r}, direction: left}}
  - {{label: C, kind: straight, length: 60, initial_speed: "{v} km/h", final_speed: "0 km/h"}}
"""


def test_cycles_on_track_files_are_driven_by_the_car(folder):
    """Null case on tracks the car drives: measured = the model's own prediction over them
    times the abrasion factor and noise, so the verdict is 'consistent'."""
    from diagnose import load_recording
    from diagnose.wear_prediction import predict, read_cycles
    from scenarios.drive_command import load_drive_scenario

    tracks = {"slow": (40, 60), "mid": (60, 90), "fast": (70, 70)}
    for name, (v, r) in tracks.items():
        (folder / f"{name}.yaml").write_text(TRACK.format(name=name, v=v, r=r),
                                             encoding="utf-8")
    names = ["slow", "mid", "fast", "slow"]
    lines = ["cycle,track,km,LF,RF,LR,RR"] + [f"c{i},{n}.yaml,3000,1,1,1,1"
                                                for i, n in enumerate(names)]
    csv = folder / "tracks.csv"
    csv.write_text("\n".join(lines) + "\n", encoding="utf-8")
    cmap = folder / "tracks_map.yaml"
    cmap.write_text((folder / "wear_map.yaml").read_text(encoding="utf-8")
                    if (folder / "wear_map.yaml").exists() else _map_text(), encoding="utf-8")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        rec = load_recording(csv, cmap)
        drive = load_drive_scenario(folder / "car.yaml", track=False)
        prediction = predict(read_cycles(rec), drive, wear_map=wc.wear_map(),
                             scenario=folder / "car.yaml")
    # the curves are taken at v^2 / r: the severer track predicts more wear on every wheel
    assert np.all(prediction.rate[1] > prediction.rate[0])
    rng = np.random.default_rng(8)
    measured = prediction.rate * 1.3 * np.exp(rng.normal(0.0, 0.05, prediction.rate.shape))
    lines = ["cycle,track,km,LF,RF,LR,RR"] + [
        f"c{i},{n}.yaml,3000," + ",".join(f"{x * 1e9:.4f}" for x in measured[i])
        for i, n in enumerate(names)]
    csv.write_text("\n".join(lines) + "\n", encoding="utf-8")
    out = folder / "out_tracks"
    assert _run(folder, csv, cmap, out, "--wear-noise", "0.05") == 0
    info = json.loads((out / "diagnosis.json").read_text())
    assert info["outcome"] == "consistent" and info["mechanism"] is None
    assert abs(info["calibration"]["abrasion_factor"]["value"] / 1.3 - 1) < 0.1


def _map_text() -> str:
    return ('cycle: {column: "cycle"}\ncycle_track: {column: "track"}\n'
            'cycle_distance: {column: "km", unit: "km"}\nmass_loss_rate:\n' + "".join(
                f'  - {{column: "{w}", wheel: {w}, unit: "mg/km"}}\n' for w in wc.WHEELS))


@pytest.mark.parametrize("case, expected", [
    ("no_track_column", ["wear.csv", "key 'cycle_track'", "missing cycle_track"]),
    ("missing_track", ["wear.csv:3", "key 'cycle_track'", "nowhere.csv", "not found"]),
    ("empty_track", ["wear.csv:2", "key 'cycle_track'", "names no track"]),
    ("negative_distance", ["wear.csv:4", "key 'cycle_distance'", "outside the plausible range"]),
    ("unknown_hypothesis", ["key '--effects'", "wheel_factr", "wheel_factor"]),
    ("missing_map", ["key '--map'", "no such file"]),
])
def test_bad_wear_input_is_refused_with_exit_2(folder, tmp_path, capsys, case, expected):
    csv, cmap = wc.write_wear_csv(tmp_path, CYCLES[:3], lambda i, n, w: 1.0,
                                  rng=np.random.default_rng(9), noise=0.05)
    text = csv.read_text().splitlines()
    args = []
    if case == "no_track_column":
        cmap.write_text(cmap.read_text().replace('cycle_track: {column: "track"}\n', ""))
    elif case == "missing_track":
        text[2] = text[2].replace("rural.csv", "nowhere.csv")
    elif case == "empty_track":
        text[1] = text[1].replace("town.csv", "")
    elif case == "negative_distance":
        text[3] = text[3].replace(",5000,", ",-5000,")
    elif case == "unknown_hypothesis":
        args = ["--effects", "wheel_factr"]
    csv.write_text("\n".join(text) + "\n")
    map_file = folder / "map.nc" if case != "missing_map" else tmp_path / "no_map.nc"
    code = main(["diagnose", str(csv), "--column-map", str(cmap), "--scenario",
                 str(folder / "car.yaml"), "--wear-map", str(map_file),
                 "-o", str(tmp_path / "out"), *args])
    assert code == 2
    err = " ".join(capsys.readouterr().err.split())
    for piece in expected:
        assert piece in err, (piece, err)
    assert not (tmp_path / "out" / "diagnosis.json").exists()


def test_the_shipped_example_reads_with_its_tracks_and_map():
    from diagnose import load_recording
    from diagnose.wear_prediction import given_map, read_cycles

    folder = ROOT / "scenarios" / "recordings"
    cycles = read_cycles(load_recording(folder / "example_wear.csv",
                                        folder / "example_wear_map.yaml"))
    assert len(cycles.labels) == 8 and all(t.is_file() for t in cycles.tracks)
    assert cycles.wheels == ("LF", "RF", "LR", "RR")
    # 10-200 mg/km per tyre: the order of a car's tyre abrasion on the road
    assert np.all((cycles.rate > 10e-9) & (cycles.rate < 200e-9))
    assert given_map(folder / "example_wear_map.nc").wheels == ("LF", "RF", "LR", "RR")


def test_a_speed_trace_is_a_route_on_a_straight_road(tmp_path):
    """A dynamometer cycle logged as time and speed alone: ax is the rate of change of the
    speed after a running mean of 11 samples (1.1 s at 10 Hz), which scales a sine of
    angular frequency w by sin(w T / 2) / (w T / 2); ay is 0."""
    from diagnose.wear_prediction import logged_route

    t = np.arange(0.0, 60.0, 0.1)
    w, amplitude = 0.5, 2.0
    v = 10.0 + amplitude * np.sin(w * t)
    path = tmp_path / "trace.csv"
    path.write_text("time [s],v [km/h]\n" + "".join(
        f"{a:.2f},{b * 3.6:.6f}\n" for a, b in zip(t, v, strict=True)), encoding="utf-8")
    route = logged_route(path)
    window = 1.1
    gain = np.sin(w * window / 2) / (w * window / 2)
    inner = slice(20, -20)
    expected = gain * amplitude * w * np.cos(w * t)
    assert np.allclose(route["ax"][inner], expected[inner], atol=0.01 * amplitude * w)
    assert np.all(route["ay"] == 0.0) and np.allclose(route["v"], v, atol=1e-5)
