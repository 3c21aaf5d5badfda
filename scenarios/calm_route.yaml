# `parrt run` scenario: the default car on the reference 195/65 R15 tyre over a calm route
# (2.5 km at 50-100 km/h, |ay| <= 1.7 m/s^2, gentle speed changes): the wear level of calm
# driving, and the route a wear-rate map built from other manoeuvres is checked against
# (benchmarks/route_extrapolation.py).
#
#   parrt run scenarios/calm_route.yaml -o out/calm
#
# Paths are relative to this file.
name: calm route, reference tyre
drive: vehicles/calm_route_drive.yaml   # car, track, tyre and driver (the `parrt drive` scenario)
wheels: [LF, RF, LR, RR]
chunk: 0.002   # s: hub inputs are held over chunks of this length (the vehicle records at 200 Hz)
contact: transient   # every brush step: the figures of docs/wear.md were measured so (quasi_steady: docs/tyre.md)
