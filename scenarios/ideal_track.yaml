# `parrt run` scenario: the default car (fully loaded Peugeot 406 HDi) on the reference
# 195/65 R15 tyre over the ideal track of Braghin et al. (2006), Table 2.
#
#   parrt run scenarios/ideal_track.yaml -o out
#
# Two-stage chain (seed 002, section 6.1): the tyre is characterised on the test rig (cached),
# the car is driven on table tyres, and each wheel's hub history drives the brush tyre, whose
# per-brush wear gives the worn profiles. Paths are relative to this file.
name: ideal track, reference tyre
drive: vehicles/ideal_track_drive.yaml   # car, track, tyre and driver (the `parrt drive` scenario)
wheels: [LF, RF, LR, RR]
chunk: 0.002   # s: hub inputs are held over chunks of this length (the vehicle records at 200 Hz)
