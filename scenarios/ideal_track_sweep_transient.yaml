# `parrt sweep` scenario: does the quasi-steady contact hide a structural effect on wear?
# The hub-belt lateral and torsion stiffnesses at -25 %, each virtual brush tyre on the nominal
# car's hub histories with the transient contact update on every chunk (docs/sensitivity.md,
# The full sweep of Table 1; about 5 minutes on two cores).
#
#   parrt sweep scenarios/ideal_track_sweep_transient.yaml -o out/sweep_transient
name: ideal track, hub-belt stiffnesses at -25 % on the transient contact
drive: vehicles/ideal_track_drive.yaml
contact: transient
wheels: [LF, RF, LR, RR]
chunk: 0.002
sweep:
  parameters: [K_sy, K_st]
  factors: [0.75]
  modes: [fixed_hubs]
