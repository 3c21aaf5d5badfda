# `parrt run` scenario: long mileage on the ideal track of Braghin et al. (2006), Table 2, the
# default car on the reference 195/65 R15 tyre, with the worn profile fed back into the
# footprint every interval and compared with the paper's new-tyre extrapolation (no feedback).
#
#   parrt run scenarios/ideal_track_mileage.yaml -o out/mileage
#
# 160 km, not the 4000 km of the paper's first wear measurement (seed 002, section 5): that was
# the CISA road course (scenarios/calm_route_mileage.yaml drives 4000 km of calm roads); the
# ideal track is a lap near the car's limits (5.5-6.7 m/s^2), on which a front tyre loses
# about 2 g/km, some 50 times what it loses on calm roads. 160 km wear its deepest row well
# over a millimetre, where the feedback has something to show.
#
# Each interval after the first replays the lap's 74 s hub history on every wheel's worn tyre:
# at the reference 5 mm x 20-row grid that is about a minute of a core per wheel and lap, so
# the brush grid is coarsened to 10 mm x 12 rows, and only the front tyres, which wear most,
# are mapped. With a 16 km interval the run simulates 10 laps per wheel (about 6 min on the
# two-core machine; docs/wear.md, Long mileage).
# Paths are relative to this file.
name: ideal track, 160 km, footprint feedback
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
