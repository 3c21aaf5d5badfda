"""Short `parrt run` set-ups for the integration tests: a tiny track, the default car on an
analytic tyre table, the reference brush tyre."""

from __future__ import annotations

from pathlib import Path

from tests.vehicle.synthetic_table import make_table
from toolbox.inputs import load_yaml

ROOT = Path(__file__).resolve().parents[2]
REFERENCE_TYRE = ROOT / "scenarios" / "tyres" / "reference_195_65_R15.yaml"
VEHICLE = ROOT / "scenarios" / "vehicles" / "peugeot_406_hdi_loaded.yaml"

# a few seconds of driving: off from rest, a right-hand curve, a stop
SHORT_TRACK = """name: short test track
transition_length: 10.0
sections:
  - {label: A, kind: straight, length: 12, initial_speed: "0 km/h", final_speed: "25 km/h"}
  - {label: B, kind: curve, length: 25, initial_speed: "25 km/h", final_speed: "25 km/h",
     radius: 30, direction: right}
  - {label: C, kind: straight, length: 10, initial_speed: "25 km/h", final_speed: "0 km/h"}
"""

# about two seconds of driving, for tests that run the whole chain more than once
TINY_TRACK = """name: tiny test track
transition_length: 4.0
sections:
  - {label: A, kind: straight, length: 4, initial_speed: "0 km/h", final_speed: "15 km/h"}
  - {label: B, kind: curve, length: 6, initial_speed: "15 km/h", final_speed: "15 km/h",
     radius: 15, direction: right}
  - {label: C, kind: straight, length: 3, initial_speed: "15 km/h", final_speed: "0 km/h"}
"""


def write_run(base: Path, track: str = SHORT_TRACK, *, wheels: str = "[LF, RF, LR, RR]",
              chunk: float = 0.004, tyre: str = "table") -> Path:
    """Write a track, a drive scenario and a wear-run scenario into ``base``.

    ``tyre="table"`` gives the car the analytic table of ``tests.vehicle.synthetic_table``;
    ``tyre="parameters"`` gives it the reference tyre's parameter file, so the drive goes
    through the test rig's cached table. Returns the run scenario file.
    """
    base.mkdir(parents=True, exist_ok=True)
    (base / "track.yaml").write_text(track)
    default = load_yaml(ROOT / "scenarios" / "vehicles" / "ideal_track_drive.yaml")
    if tyre == "table":
        make_table().to_netcdf(base / "table.nc")
        tyre_line = "tyre_table: table.nc"
    else:
        tyre_line = f"tyre: {REFERENCE_TYRE}"
    lines = [
        "name: short drive",
        f"vehicle: {VEHICLE}",
        "track: track.yaml",
        tyre_line,
        "driver:",
        *[f"  {k}: {v}" for k, v in default["driver"].items()],
        "simulation:",
        *[f"  {k}: {v}" for k, v in default["simulation"].items() if k != "hold_time"],
        "  hold_time: 0.2",
    ]
    (base / "drive.yaml").write_text("\n".join(lines) + "\n")
    (base / "run.yaml").write_text(
        "name: short wear run\ndrive: drive.yaml\n"
        f"tyre: {REFERENCE_TYRE}\n"
        f"wheels: {wheels}\nchunk: {chunk}\n")
    return base / "run.yaml"


def mirrored(track: str) -> str:
    """The same track with every curve and lane change to the other side."""
    swapped = track.replace("direction: right", "direction: @").replace("direction: left",
                                                                         "direction: right")
    return swapped.replace("direction: @", "direction: left")
