# `parrt diagnose` scenario of the example recording (scenarios/recordings/example_lap.csv):
# the car it was logged on, as its file says it is. No track: the recording gives the path.
#
#   parrt diagnose scenarios/recordings/example_lap.csv \
#       --column-map scenarios/recordings/example_lap_map.yaml \
#       --scenario scenarios/diagnose_example.yaml -o out/diagnose
#
# Paths are relative to this file; driver and simulation keys as in a `parrt drive` scenario
# (docs/vehicle.md). In a replay on recorded inputs the driver's steering gains are unused;
# its pedal lag still shapes the speed correction.
name: default car, diagnosed against a logged handling route
vehicle: vehicles/peugeot_406_hdi_loaded.yaml
tyre: tyres/reference_195_65_R15.yaml

driver:
  preview_time: 0.6
  preview_distance: 4.0
  handling_knowledge: 1.0
  path_integral_gain: 0.0
  curvature_preview_time: 0.2
  yaw_damping: 0.15
  steering_lag: 0.05
  max_steer: 0.6
  speed_gain: 2.0
  speed_integral_gain: 1.0
  longitudinal_lag: 0.1
  speed_preview_time: 0.0
  path_error_limit: 2.0
  planning_margin: 0.95
  hold_brake: 0.3

simulation:
  time_step: 0.001
  output_step: 0.005
  hold_time: 2.0
  time_margin: 1.5
