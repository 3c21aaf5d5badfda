# `parrt run` scenario: the 160 km of ideal_track_mileage.yaml with the car driven anew every
# interval on a table per wheel, characterised from each front tyre's worn profile (seed 002,
# section 5: "several iterations of vehicle model and tyre model simulations").
#
#   parrt run scenarios/ideal_track_mileage_refreshed.yaml -o out/mileage_refreshed
#
# Everything else as in ideal_track_mileage.yaml (the front tyres on a 10 mm x 12-row grid,
# updated every 16 km). Each of the 9 updates characterises the two worn front tyres on the test
# rig at every camber and slip angle (a worn tyre is not its own mirror image), about 80 s each
# on the two-core machine (cached by the worn profile: a re-run takes the 6 min of the
# replays), so the run takes about 35 min. docs/wear.md, Long mileage, gives the result.
# Paths are relative to this file.
name: ideal track, 160 km, footprint feedback, car re-driven on the worn tyres
drive: vehicles/ideal_track_drive.yaml   # car, track, tyre and driver (the `parrt drive` scenario)
wheels: [LF, RF]
chunk: 0.002   # s: hub inputs are held over chunks of this length (the vehicle records at 200 Hz)
contact: transient   # every brush step: the figures of docs/wear.md were measured so (quasi_steady: docs/tyre.md)
grid:
  pitch: 0.01  # m, twice the reference pitch
  rows: 12     # across the tread (reference 20)
mileage:
  distance: 160000       # m
  interval: 16000        # m, 10.8 laps of 1486 m between updates of the worn profile
  feedback: footprint    # the worn rows' shorter blocks and lower pressure act on the next lap
  compare_without_feedback: true
  refresh_tables: true   # each interval: worn tyres characterised, the car driven anew on them
