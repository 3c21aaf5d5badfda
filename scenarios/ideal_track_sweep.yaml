# `parrt sweep` scenario: the +-25 % sensitivity of the front tyres' wear to the 20 parameters
# of Table 1 of seed 002 (section 6, Tables 3-4), over the ideal track with the default car.
#
#   parrt sweep scenarios/ideal_track_sweep.yaml -o out/sweep
#
# Each virtual tyre is characterised on the test rig, the car is driven anew on its table and
# the brush tyre runs on the new hub histories (redrive: the paper's chain); fixed_hubs runs the
# virtual brush tyre on the nominal car's hub histories, to show how much the re-drive matters.
# Friction and wear laws are held fixed, as in the paper. Finished cases are kept in
# out/sweep/cases/, so an interrupted sweep goes on where it stopped.
name: ideal track, +-25 % sweep of Table 1
drive: vehicles/ideal_track_drive.yaml
wheels: [LF, RF, LR, RR]
chunk: 0.002
sweep:
  parameters: table_1
  factors: [0.75, 1.25]
  modes: [redrive, fixed_hubs]
