"""The example recording shipped in ``scenarios/recordings/``: a logger export made here.

The default car (``scenarios/vehicles/peugeot_406_hdi_loaded.yaml`` on the reference tyre)
with its load and tyres a few per cent off its file and a misaligned right rear wheel (toe-in
0.004 rad, a knocked wheel) drives a generated handling route; a logger records it at 50 Hz
with 1 % noise and writes a CSV in its own units (km/h, g, deg/s, hand-wheel degrees, pedal
per cent, wheel speeds in rpm), read through ``example_lap_map.yaml``. What was concealed is
said in ``docs/diagnose.md``, not in the files.

    python -m diagnose.example scenarios/recordings
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from diagnose.synthetic import generate, random_track
from toolbox.files import atomic_output

#: Hand-wheel over road-wheel angle of the logged car.
STEERING_RATIO = 16.0

COLUMN_MAP = f"""\
# Column map of example_lap.csv, a logger export (docs/recordings.md, CSV with a column map).
attributes: {{steering_ratio: {STEERING_RATIO}, vehicle: "saloon, loaded (example)"}}
time: {{column: "Time", unit: "s"}}
position_x: {{column: "X", unit: "m"}}
position_y: {{column: "Y", unit: "m"}}
vx: {{column: "Speed", unit: "km/h"}}
ax: {{column: "G long", unit: "g"}}
ay: {{column: "G lat", unit: "g"}}
yaw_rate: {{column: "Yaw rate", unit: "deg/s"}}
steer_hand: {{column: "Steer", unit: "deg"}}
throttle: {{column: "Throttle", unit: "%"}}
brake: {{column: "Brake", unit: "%"}}
wheel_speed:
  - {{column: "WS FL", wheel: LF, unit: "rpm"}}
  - {{column: "WS FR", wheel: RF, unit: "rpm"}}
  - {{column: "WS RL", wheel: LR, unit: "rpm"}}
  - {{column: "WS RR", wheel: RR, unit: "rpm"}}
"""


def write_example(folder: Path, car=None) -> tuple[Path, Path]:
    """Write ``example_lap.csv`` and ``example_lap_map.yaml`` into ``folder``."""
    import pandas as pd

    from diagnose.replay import Car
    from scenarios.drive_command import load_drive_scenario
    from vehicle.effects import AppliedEffect

    if car is None:
        root = Path(__file__).resolve().parents[1]
        drive = load_drive_scenario(root / "scenarios" / "diagnose_example.yaml", track=False)
        car = Car(drive.vehicle, drive.table_tyre, drive.driver, drive.settings)
    rng = np.random.default_rng(2026)
    track = random_track(rng, "example handling route")
    concealed = AppliedEffect("toe_misalignment", {"toe_offset": 0.004}, option="RR")
    rec, _ = generate(car, rng, None, noise=0.01, track=track, with_vy=False,
                      concealed=concealed)
    ds = rec.dataset
    rpm = 60.0 / (2.0 * np.pi)
    table = pd.DataFrame({
        "Time": ds["time"].values, "X": ds["position_x"].values, "Y": ds["position_y"].values,
        "Speed": ds["vx"].values * 3.6, "G long": ds["ax"].values / 9.80665,
        "G lat": ds["ay"].values / 9.80665, "Yaw rate": np.degrees(ds["yaw_rate"].values),
        "Steer": np.degrees(ds["steer"].values) * STEERING_RATIO,
        "Throttle": ds["throttle"].values * 100.0, "Brake": ds["brake"].values * 100.0,
        **{f"WS {name}": ds["wheel_speed"].sel(wheel=wheel).values * rpm
           for name, wheel in (("FL", "LF"), ("FR", "RF"), ("RL", "LR"), ("RR", "RR"))}})
    folder.mkdir(parents=True, exist_ok=True)
    csv = folder / "example_lap.csv"
    with atomic_output(csv) as temporary:
        table.to_csv(temporary, index=False, float_format="%.6g")
    column_map = folder / "example_lap_map.yaml"
    with atomic_output(column_map) as temporary:
        temporary.write_text(COLUMN_MAP, encoding="utf-8")
    return csv, column_map


if __name__ == "__main__":
    for path in write_example(Path(sys.argv[1] if len(sys.argv) > 1 else "scenarios/recordings")):
        print(f"wrote {path}")
