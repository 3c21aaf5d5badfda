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
