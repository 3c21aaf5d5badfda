"""Coupled mode (issue 4, deliver 3, acceptance 5): the brush tyres inside the vehicle loop.

A coarse brush grid (10 mm pitch, 6 rows) of the reference tyre, characterised on a small
test-rig grid (7 x 7 x 3 x 5 points) so that the two-stage chain's table is that tyre's; a
short track at 50 km/h with a curve and a braking, cut before the car slows below 30 km/h (the
two-stage chain's hub history carries no usable slip ratio near standstill; the stop is tested
on its own below).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from parrt.parameters import load_tyre
from parrt.testrig import TableGrid, characterise
from scenarios.coupled import BrushTyres, WheelTyre, run_coupled
from scenarios.coupling_comparison import agreement, run_two_stage
from scenarios.drive_command import load_drive_scenario
from tests.integration.short_run import REFERENCE_TYRE, TINY_TRACK, write_run
from vehicle import kernels as vk
from vehicle.driver import SimulationSettings
from vehicle.simulation import WHEELS, RunError

CRUISE_TRACK = """name: cruise test track
transition_length: 10.0
sections:
  - {label: A, kind: straight, length: 25, initial_speed: "50 km/h", final_speed: "50 km/h"}
  - {label: B, kind: curve, length: 40, initial_speed: "50 km/h", final_speed: "50 km/h",
     radius: 50, direction: right}
  - {label: C, kind: straight, length: 40, initial_speed: "50 km/h", final_speed: "0 km/h"}
"""
UNTIL = 6.0  # s: the curve at about 3.9 m/s^2 and a second of braking at 2.4 m/s^2
CHUNK = 0.004  # s
# the inner wheels lean out of the curve by up to 3 deg: the table covers 4 deg (at 2 deg it
# clamps their camber thrust, and the two-stage car puts 7-14 % too much force on them)
SMALL_GRID = TableGrid(slip_ratio=(-0.1, -0.03, -0.01, 0.0, 0.01, 0.03, 0.1),
                       slip_angle_deg=(-6.0, -2.0, -1.0, 0.0, 1.0, 2.0, 6.0),
                       fz=(2500.0, 4500.0, 6500.0), camber_deg=(-4.0, -2.0, 0.0, 2.0, 4.0))


@pytest.fixture(scope="module")
def coarse_tyre():
    return load_tyre(REFERENCE_TYRE).replace(circumferential_pitch=0.01, lateral_rows=6)


@pytest.fixture(scope="module")
def drive_files(tmp_path_factory, coarse_tyre):
    """Drive scenarios on the coarse tyre's own table (about 5 s of characterisation)."""
    base = tmp_path_factory.mktemp("coupled")
    table = characterise(coarse_tyre, SMALL_GRID, workers=2)
    files = {}
    for name, track in (("cruise", CRUISE_TRACK), ("tiny", TINY_TRACK)):
        write_run(base / name, track)
        table.to_netcdf(base / name / "table.nc")
        files[name] = base / name / "drive.yaml"
    return files


@pytest.fixture(scope="module")
def runs(drive_files, coarse_tyre):
    drive = load_drive_scenario(drive_files["cruise"])
    coupled = run_coupled(drive, coarse_tyre, WHEELS, CHUNK, until=UNTIL, echo=print)
    two_stage = run_two_stage(drive, coarse_tyre, WHEELS, CHUNK, until=UNTIL, echo=print)
    return coupled, two_stage


def test_coupled_and_two_stage_runs_agree(runs):
    """Acceptance 5: mass per wheel within 10 %, RMS hub forces (the brush tyre's Fx, Fy)
    within 5 %."""
    coupled, two_stage = runs
    figures = agreement(coupled, two_stage, WHEELS)
    for wheel, f in figures.items():
        assert abs(f["mass"] - 1.0) < 0.10, (wheel, f)
        assert abs(f["rms_fx"] - 1.0) < 0.05, (wheel, f)
        assert abs(f["rms_fy"] - 1.0) < 0.05, (wheel, f)
        # the two cars, on brush and on table tyres, need the same forces of their tyres
        assert abs(f["vehicle_rms_fx"] - 1.0) < 0.05, (wheel, f)
        assert abs(f["vehicle_rms_fy"] - 1.0) < 0.06, (wheel, f)
    # a right-hand curve: the outer (left) tyres carry more and wear more, on both routes
    for run in runs:
        mass = {w: float(s.wear_mass.sum()) for w, s in zip(WHEELS, run.states, strict=True)}
        assert mass["LF"] > mass["RF"] and mass["LR"] > mass["RR"]


# coupled / two-stage per wheel as documented (docs/vehicle.md, coupled mode: the test), with
# the tolerance a regression would cross: mass ratio, RMS Fx and Fy ratios of the brush tyres
DOCUMENTED_AGREEMENT = {"LF": (0.971, 0.997, 0.990), "RF": (1.022, 0.998, 1.011),
                        "LR": (0.969, 0.997, 0.989), "RR": (1.057, 0.999, 1.020)}
MASS_TOLERANCE = 0.015
FORCE_TOLERANCE = 0.004


def test_coupled_and_two_stage_runs_agree_as_documented(runs):
    """The agreement itself, pinned: a change of either route moves these ratios well before
    it reaches the acceptance limits above."""
    figures = agreement(*runs, WHEELS)
    for wheel, (mass, rms_fx, rms_fy) in DOCUMENTED_AGREEMENT.items():
        f = figures[wheel]
        assert f["mass"] == pytest.approx(mass, abs=MASS_TOLERANCE), (wheel, f)
        assert f["rms_fx"] == pytest.approx(rms_fx, abs=FORCE_TOLERANCE), (wheel, f)
        assert f["rms_fy"] == pytest.approx(rms_fy, abs=FORCE_TOLERANCE), (wheel, f)


def test_the_car_drives_on_the_brush_tyres(runs, drive_files):
    """The vehicle's recorded tyre forces are the brush tyres' (sampled at the end of each
    step, against their means over the chunks); in the steady curve they balance the car,
    at the slip angles of the chassis motion."""
    coupled, _ = runs
    vehicle_run = coupled.vehicle_run
    time = vehicle_run["time"].values
    for k, wheel in enumerate(WHEELS):
        tyre = coupled.tyre_runs[k]
        recorded = vehicle_run["Fy"].sel(wheel=wheel).values
        means = np.interp(time, tyre["time"].values, tyre["Fy"].values)
        scale = np.sqrt(np.mean(means ** 2))
        assert np.sqrt(np.mean((recorded - means) ** 2)) < 0.05 * scale
    curve = (vehicle_run["section"].values == "B") & (time > 3.0)
    assert curve.sum() > 100
    mass = load_drive_scenario(drive_files["cruise"]).vehicle["mass"]
    ay = vehicle_run["ay"].values[curve].mean()
    assert ay < -3.0  # right-hand curve
    lateral = vehicle_run["Fy"].sum("wheel").values[curve].mean()
    assert lateral == pytest.approx(mass * ay, rel=0.03)
    # turning right, the tyres' contact moves left of their heading: positive slip angles
    alpha = vehicle_run["slip_angle"].values[curve].mean(axis=0)
    assert np.all(alpha > 0.005)


def test_tyres_blind_to_the_chassis_motion_are_caught(drive_files, coarse_tyre, monkeypatch):
    """The coupling is what steers the car: tyres that do not see the wheels' lateral velocity
    give no cornering force, and the car leaves the path in the curve."""
    original = BrushTyres.step

    def blind(self, time, dt, hub, forces, spin_slope):
        hub = hub.copy()
        hub[:, vk.H_VY] = 0.0
        original(self, time, dt, hub, forces, spin_slope)

    monkeypatch.setattr(BrushTyres, "step", blind)
    with pytest.raises(RunError, match="left the path") as caught:
        run_coupled(load_drive_scenario(drive_files["cruise"]), coarse_tyre, WHEELS, CHUNK,
                    until=UNTIL, echo=print)
    assert caught.value.section == "B"


def test_outputs_have_the_two_stage_layout_and_conserve_mass(runs):
    coupled, two_stage = runs
    assert set(coupled.vehicle_run.data_vars) == set(two_stage.vehicle_run.data_vars)
    assert coupled.vehicle_run.attrs["coupling"] == "coupled"
    assert two_stage.vehicle_run.attrs["coupling"] == "table"
    expected = {v for v in two_stage.tyre_runs[0].data_vars if not v.endswith("_difference")}
    for tyre_run, state in zip(coupled.tyre_runs, coupled.states, strict=True):
        assert set(tyre_run.data_vars) == expected
        for name in expected:
            assert tyre_run[name].attrs["units"]
        chunk = float(np.diff(tyre_run["time"].values).mean())
        assert chunk == pytest.approx(CHUNK, rel=1e-9)
        # rate times chunk is the mass lost, to round-off (the pipeline's conservation check)
        total = tyre_run["wear_rate"].values.sum() * chunk
        assert total == pytest.approx(state.wear_mass.sum(), rel=1e-9)
    assert coupled.summary["real_time_factor"] > 0.0
    assert 0.0 < coupled.summary["overhead_share"] < 1.0


def test_start_stop_and_hold_on_brush_tyres_is_stable(drive_files, coarse_tyre):
    """From rest, a curve, a stop and a second's hold with the brakes on: the brush tyres'
    Fx against the wheel spin stays stable down to standstill and at rest (no division by
    speed anywhere), and the car stays where it stopped.

    At rest the car rocks fore and aft on the tyres' shear springs (about 3.7 Hz, a few
    centimetres per second): the brush damping is set at 100 Hz and the carcass's is light, so
    it decays slowly (the same at half the vehicle step: the tyre's physics, not the
    coupling's); it must not grow.
    """
    drive = load_drive_scenario(drive_files["tiny"])
    drive = dataclasses.replace(drive, settings=SimulationSettings(
        {**drive.settings.values, "hold_time": 1.0}))
    run = run_coupled(drive, coarse_tyre, WHEELS, CHUNK, echo=print)
    ds = run.vehicle_run
    t = ds["time"].values
    assert all(np.isfinite(ds[v].values).all() for v in ("Fx", "Fy", "vx", "wheel_speed"))
    lap = run.summary["lap_time_s"]
    assert lap > 0.0
    hold = t > lap + 0.05
    assert hold.sum() > 150
    # the brakes hold the wheels exactly (the projection of the Coulomb brake torque)
    assert np.abs(ds["wheel_speed"].values[hold]).max() == 0.0
    vx = ds["vx"].values
    assert np.abs(vx[hold]).max() < 0.1
    distance = ds["distance"].values[hold]
    assert distance.max() - distance.min() < 0.01
    early = hold & (t < lap + 0.45)
    late = t > t[-1] - 0.4
    assert np.ptp(vx[late]) <= np.ptp(vx[early])
    fx = ds["Fx"].values
    assert np.ptp(fx[late], axis=0).max() <= np.ptp(fx[early], axis=0).max()
    # the car stands on its wheels: loads sum to the weight, shear well inside friction
    fz = ds["Fz"].values
    assert fz[late].sum(axis=1).mean() == pytest.approx(fz[0].sum(), rel=0.01)
    assert np.all(np.abs(fx[hold]) < 0.5 * fz[hold])
    # start and stop without spikes: the drive and brake force build up through the driver's
    # pedal lag, the tyres' Fx with them
    assert np.abs(np.diff(fx[t < 1.0], axis=0)).max() < 250.0  # N per 5 ms, as on the table
    assert np.abs(ds["ax"].values).max() < 4.0


def test_a_tyre_blow_up_names_the_wheel_time_and_section(drive_files, coarse_tyre,
                                                         monkeypatch):
    """A tyre whose state stops being finite ends the run with where and when."""
    first_calls: list[int] = []
    original = WheelTyre.advance

    def poisoned(self, vx, vy, spin, camber, fz, dt):
        if id(self) not in first_calls:
            first_calls.append(id(self))
        if first_calls.index(id(self)) == 2 and self.times.brush > 0.0 and vx > 3.0:
            self.state.velocity[:] = np.nan  # the left rear tyre's carcass
        return original(self, vx, vy, spin, camber, fz, dt)

    monkeypatch.setattr(WheelTyre, "advance", poisoned)
    drive = load_drive_scenario(drive_files["tiny"])
    with pytest.raises(RunError) as caught:
        run_coupled(drive, coarse_tyre, WHEELS, CHUNK, echo=print)
    error = caught.value
    assert error.wheel == "LR"
    assert error.section in ("A", "B", "C") and 0.5 < error.time < 5.0
    message = str(error)
    assert "wheel LR" in message and f"section {error.section}" in message and "t = " in message


def test_tyres_on_two_threads_give_the_one_thread_run_to_the_bit(drive_files, coarse_tyre,
                                                                 runs):
    """Each tyre's step reads and writes only its own state: sharing the four tyres of a
    vehicle step between two threads changes no bit of the car's or the tyres' run."""
    drive = load_drive_scenario(drive_files["cruise"])
    threaded = run_coupled(drive, coarse_tyre, WHEELS, CHUNK, until=UNTIL, echo=print,
                           threads=2)
    single = runs[0]
    for name in single.vehicle_run.data_vars:
        np.testing.assert_array_equal(threaded.vehicle_run[name].values,
                                      single.vehicle_run[name].values, err_msg=name)
    for one, two in zip(single.tyre_runs, threaded.tyre_runs, strict=True):
        for name in one.data_vars:
            np.testing.assert_array_equal(two[name].values, one[name].values, err_msg=name)
    for one, two in zip(single.states, threaded.states, strict=True):
        np.testing.assert_array_equal(two.wear_mass, one.wear_mass)
        np.testing.assert_array_equal(two.kinematics, one.kinematics)


def test_quasi_steady_tyres_on_two_threads_give_the_one_thread_run_to_the_bit(drive_files,
                                                                              coarse_tyre):
    """With the quasi-steady contact the held steps run on the calling thread and only the
    transient ones are shared: still no bit of the run changes, and the steady cruise is
    held most of the time."""
    drive = load_drive_scenario(drive_files["cruise"])
    one, two = (run_coupled(drive, coarse_tyre, WHEELS, CHUNK, until=UNTIL, echo=print,
                            threads=threads, contact="quasi_steady") for threads in (1, 2))
    assert one.summary["transient_share"] < 0.8
    for name in one.vehicle_run.data_vars:
        np.testing.assert_array_equal(two.vehicle_run[name].values,
                                      one.vehicle_run[name].values, err_msg=name)
    for a, b in zip(one.states, two.states, strict=True):
        np.testing.assert_array_equal(b.wear_mass, a.wear_mass)
        np.testing.assert_array_equal(b.kinematics, a.kinematics)


def test_a_tyre_blow_up_on_a_thread_names_the_wheel(drive_files, coarse_tyre, monkeypatch):
    """The blow-up of a tyre on the second thread ends the run as on one thread."""
    from scenarios.coupled import BrushTyres

    original, original_init = WheelTyre.advance, BrushTyres.__post_init__

    def tagged(self):
        original_init(self)
        for index, wheel in enumerate(self.wheels):
            wheel.index = index

    def poisoned(self, vx, vy, spin, camber, fz, dt):
        if self.index == 3 and self.times.brush > 0.0 and vx > 3.0:
            self.state.velocity[:] = np.nan  # the right rear tyre's carcass (thread 1)
        return original(self, vx, vy, spin, camber, fz, dt)

    monkeypatch.setattr(BrushTyres, "__post_init__", tagged)
    monkeypatch.setattr(WheelTyre, "advance", poisoned)
    with pytest.raises(RunError) as caught:
        run_coupled(load_drive_scenario(drive_files["tiny"]), coarse_tyre, WHEELS, CHUNK,
                    echo=print, threads=2)
    assert caught.value.wheel == "RR"
