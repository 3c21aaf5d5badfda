# `parrt run` scenario: the default car on the reference tyre over a set of manoeuvres from
# which a wear-rate map over (ax, ay, v) is built (seed 002, section 5.2):
#
#   parrt run scenarios/wear_manoeuvres.yaml -o out/manoeuvres
#   parrt wear-map out/manoeuvres/results.nc -o out/wear_map.nc
#   parrt route scenarios/vehicles/calm_route_drive.yaml --map out/wear_map.nc -o out/route
#
# Paths are relative to this file.
name: wear-map manoeuvres, reference tyre
drive: vehicles/wear_manoeuvres_drive.yaml
wheels: [LF, RF, LR, RR]
chunk: 0.002   # s
contact: transient   # every brush step: the figures of docs/wear.md were measured so (quasi_steady: docs/tyre.md)
