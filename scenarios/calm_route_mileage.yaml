# `parrt run` scenario: 4000 km of calm driving (the calm route of scenarios/calm_route.yaml
# repeated: 50-100 km/h, |ay| <= 1.7 m/s^2) with the worn profile fed back into the footprint
# every interval, against the new-tyre extrapolation of seed 002 (no feedback). 4000 km is the
# distance of the paper's first wear measurement (Braghin et al. 2006, section 5).
#
#   parrt run scenarios/calm_route_mileage.yaml -o out/calm_mileage
#
# The front tyres, which wear most, on a 10 mm x 12-row brush grid (the lap's 2.5 km take
# under a minute of a core per wheel there); an update every 500 km, 8 laps per wheel in all
# (5 min on the two-core machine). Halving the interval to 250 km changes the final
# masses by under 0.1 % and the profiles by 0.2 % of the deepest row at most (docs/wear.md,
# Long mileage).
# Paths are relative to this file.
name: calm route, 4000 km, footprint feedback
drive: vehicles/calm_route_drive.yaml   # car, track, tyre and driver (the `parrt drive` scenario)
wheels: [LF, RF]
chunk: 0.002   # s: hub inputs are held over chunks of this length (the vehicle records at 200 Hz)
contact: transient   # every brush step: the figures of docs/wear.md were measured so (quasi_steady: docs/tyre.md)
grid:
  pitch: 0.01  # m, twice the reference pitch
  rows: 12     # across the tread (reference 20)
mileage:
  distance: 4000000      # m
  interval: 500000       # m, 200 laps of the 2.5 km route between updates of the worn profile
  feedback: footprint    # the worn rows' shorter blocks and lower pressure act on the next lap
  compare_without_feedback: true
