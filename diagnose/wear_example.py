"""The example wear recording shipped in ``scenarios/recordings/``: a table of tyre abrasion
per wheel and drive cycle, made here from a generated run.

The default car on the reference tyre (``scenarios/diagnose_example.yaml``) drives four
example cycles (``scenarios/recordings/wear_cycles/*.yaml``), each twice; its wear per wheel
is the wear-rate map of that car and tyre (``example_wear_map.nc``: ``parrt run
scenarios/wear_manoeuvres.yaml`` then ``parrt wear-map``) integrated over the car's motion,
times what the model does not know and the diagnosis should find, times a weighing noise.
What was concealed is said in ``docs/diagnose.md``, not in the files. The table names the
wheels and columns as a test lab might (FL, FR, RL, RR in mg/km), read through
``example_wear_map.yaml``.

    python -m diagnose.wear_example scenarios/recordings
"""

from __future__ import annotations

import sys
import warnings
from pathlib import Path

import numpy as np

from toolbox.files import atomic_output

ROOT = Path(__file__).resolve().parent.parent
#: (cycle label, track, distance [km]): each track driven twice, as repeats.
CYCLES = (("A1 town", "town", 820), ("A2 country", "country", 1450),
          ("A3 motorway", "motorway", 2300), ("A4 winding", "mountain", 960),
          ("B1 town", "town", 780), ("B2 country", "country", 1520),
          ("B3 motorway", "motorway", 2150), ("B4 winding", "mountain", 1010))
LAB_WHEELS = {"LF": "FL", "RF": "FR", "LR": "RL", "RR": "RR"}
#: What is concealed: the compound's abrasion against the model's wear law, a wheel worn more.
ABRASION = 1.45
WORN_WHEEL, WORN_FACTOR = "LR", 1.35
#: Lognormal noise of a wear rate [-] and the balance's resolution [kg].
NOISE = 0.04
RESOLUTION = 1e-3

COLUMN_MAP = """\
# Column map of example_wear.csv, a tyre-abrasion table (docs/recordings.md, CSV with a column
# map; docs/diagnose.md, wear measurements). Tracks are relative to the recording.
attributes: {vehicle: "saloon, loaded (example)", weighing_resolution_kg: 0.001}
cycle: {column: "Cycle"}
cycle_track: {column: "Route file"}
cycle_distance: {column: "Distance", unit: "km"}
mass_loss_rate:
  - {column: "FL", wheel: LF, unit: "mg/km"}
  - {column: "FR", wheel: RF, unit: "mg/km"}
  - {column: "RL", wheel: LR, unit: "mg/km"}
  - {column: "RR", wheel: RR, unit: "mg/km"}
"""


def write_example(folder: Path, seed: int = 16) -> tuple[Path, Path]:
    """Write ``example_wear.csv`` and ``example_wear_map.yaml`` into ``folder`` (which holds
    ``wear_cycles/`` and ``example_wear_map.nc``)."""
    from diagnose.wear_prediction import Cycles, given_map, predict
    from scenarios.drive_command import load_drive_scenario

    folder = Path(folder)
    scenario = ROOT / "scenarios" / "diagnose_example.yaml"
    tracks = tuple(folder / "wear_cycles" / f"{track}.yaml" for _, track, _ in CYCLES)
    distance = np.array([km * 1e3 for *_, km in CYCLES])
    wheels = tuple(LAB_WHEELS)
    cycles = Cycles(tuple(c for c, *_ in CYCLES), tracks, distance, wheels,
                    np.ones((len(CYCLES), 4)), np.ones((len(CYCLES), 4)), None)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        drive = load_drive_scenario(scenario, track=False)
        model = predict(cycles, drive, wear_map=given_map(folder / "example_wear_map.nc"),
                        scenario=scenario)
    truth = np.array([WORN_FACTOR if w == WORN_WHEEL else 1.0 for w in wheels])
    rng = np.random.default_rng(seed)
    measured = model.rate * ABRASION * truth * np.exp(rng.normal(0.0, NOISE, model.rate.shape))
    # the balance reads to its resolution: the mass lost, then per km
    mass = np.round(measured * distance[:, None] / RESOLUTION) * RESOLUTION
    rate = mass / distance[:, None]
    lines = ["Cycle,Route file,Distance,FL,FR,RL,RR"]
    for i, (label, track, km) in enumerate(CYCLES):
        lines.append(f"{label},wear_cycles/{track}.yaml,{km}," + ",".join(
            f"{r * 1e9:.1f}" for r in rate[i]))
    csv = folder / "example_wear.csv"
    with atomic_output(csv) as temporary:
        temporary.write_text("\n".join(lines) + "\n", encoding="utf-8")
    cmap = folder / "example_wear_map.yaml"
    with atomic_output(cmap) as temporary:
        temporary.write_text(COLUMN_MAP, encoding="utf-8")
    return csv, cmap


if __name__ == "__main__":
    for path in write_example(Path(sys.argv[1] if len(sys.argv) > 1 else
                                   ROOT / "scenarios" / "recordings")):
        print(f"wrote {path}")
