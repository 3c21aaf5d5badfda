# Default vehicle: a fully loaded Peugeot 406 2.0 HDi saloon on 195/65 R15 tyres, in the manner of
# the test cars of Braghin, Cheli, Melzi, Resta (2006) (seed 002, section 5: "Peugeot 406 HDi",
# front-wheel drive, centre of gravity slightly ahead of mid-wheelbase).
#
# The paper gives no vehicle data. Each figure below is either a published specification of the
# car (rounded; marked "spec"), a figure derived from others (marked "derived", with the sum), or
# an engineering estimate typical of a European D-segment saloon of the late 1990s (marked
# "estimate", with the reasoning). docs/vehicle.md discusses them. SI units throughout; angles in
# rad. Sign conventions: camber negative when the top of the wheel leans in; toe positive for
# toe-in; gains per metre of bump travel.
name: Peugeot 406 2.0 HDi saloon, fully loaded
description: >-
  Fully loaded D-segment diesel saloon (5 occupants and luggage), front-wheel drive, open
  differential, 195/65 R15 tyres; the default car of the ideal-track runs.

mass:
  mass: 1890.0              # kg, derived: kerb about 1400 kg (spec, 2.0 HDi saloon) + 5 x 75 kg occupants + 115 kg luggage; close to the gross vehicle mass
  cg_to_front_axle: 1.30    # m, derived: kerb 62 % front (estimate, FWD diesel) at 1.03 m, front occupants at 1.25 m, rear occupants at 2.10 m, luggage at 3.20 m -> 1.30 m, 52 % front: slightly ahead of mid-wheelbase as the paper says
  cg_height: 0.55           # m, estimate: kerb about 0.53 m for a 1.40 m tall saloon, occupants and luggage at 0.55-0.60 m
  yaw_inertia: 3050.0       # kg m2, estimate: kerb about 2500 kg m2 (radius of gyration 1.34 m) + occupants and luggage m d^2 about 560 kg m2
  roll_inertia: 600.0       # kg m2, estimate: sprung mass 1732 kg with a radius of gyration of 0.59 m about x
  pitch_inertia: 2800.0     # kg m2, estimate: about 0.9 of the yaw inertia, typical of saloons
  unsprung_mass_front: 42.0 # kg, estimate: wheel 7.5 kg + tyre 8.5 kg + hub, brake, McPherson strut and driveshaft shares
  unsprung_mass_rear: 37.0  # kg, estimate: wheel, tyre, hub, brake and the share of the rear arms

geometry:
  wheelbase: 2.70           # m, spec (406 saloon 2700 mm)
  track_front: 1.51         # m, spec (about 1510 mm)
  track_rear: 1.53          # m, spec (about 1525 mm), rounded

suspension:
  wheel_rate_front: 32000.0     # N/m, derived: loaded ride frequency 1.25 Hz on 448 kg of sprung corner mass with the 200 kN/m tyre in series
  wheel_rate_rear: 42000.0      # N/m, derived: loaded ride frequency 1.45 Hz on 418 kg (rear stiffer than front, as usual for flat ride)
  roll_stiffness_front: 60000.0 # N m/rad, estimate: springs give 36.5 kN m/rad, the front anti-roll bar the rest; roll gradient 4.5 deg/g on the suspension, 6.0 deg/g body to road with the tyres
  roll_stiffness_rear: 50000.0  # N m/rad, estimate: springs give 49.2 kN m/rad plus a light rear bar; 55 % of the roll stiffness at the front
  damping_front: 2300.0         # N s/m, derived: 0.3 of critical damping of the front corner
  damping_rear: 2500.0          # N s/m, derived: 0.3 of critical damping of the rear corner
  roll_centre_height_front: 0.08 # m, estimate: typical McPherson strut front at ride height
  roll_centre_height_rear: 0.12  # m, estimate: typical multi-link rear
  camber_front: -0.0087         # rad, estimate: -0.5 deg static, laden (workshop figure at the reference height 0 +- 30'; docs/wear.md, Which wheel wears most)
  camber_rear: -0.0175          # rad, estimate: -1.0 deg static, laden (workshop figure at the reference height -1 deg 50' +- 30')
  camber_gain_front: -0.17      # rad/m, estimate: McPherson, about -1 deg per 100 mm of bump
  camber_gain_rear: -0.35       # rad/m, estimate: multi-link, about -2 deg per 100 mm of bump
  toe_front: 0.0009             # rad, estimate: 0.05 deg toe-in per wheel (workshop figure 0 +- 0.5 mm for the axle)
  toe_rear: 0.0026              # rad, estimate: 0.15 deg toe-in per wheel (workshop figure 1.5 +- 0.5 mm for the axle, 0.11 deg per wheel on a 15 in rim)
  toe_gain_front: -0.05         # rad/m, estimate: 0.3 deg toe-out per 100 mm of bump (roll understeer)
  toe_gain_rear: 0.06           # rad/m, estimate: 0.35 deg toe-in per 100 mm of bump (passive rear steer, roll understeer)

wheels:
  loaded_radius: 0.294          # m, derived: unloaded radius 0.317 m (ETRTO 195/65 R15) minus 23 mm static deflection at 4.6 kN on 200 kN/m
  rolling_radius: 0.309         # m, derived: dynamic rolling circumference about 1.94 m of a 195/65 R15 (unloaded radius minus a third of the deflection)
  tyre_vertical_stiffness: 200000.0 # N/m, estimate: 195/65 R15 at 2.3 bar; inside the 180-250 kN/m of DESIGN.md section 5.1
  tyre_vertical_damping: 100.0  # N s/m, estimate: small radial damping of a passenger tyre
  spin_inertia_front: 1.3       # kg m2, estimate: wheel and tyre 0.9 kg m2 + driveshaft, differential and an average share of the engine inertia (no gearbox modelled)
  spin_inertia_rear: 0.9        # kg m2, estimate: steel wheel and 195/65 R15 tyre with brake disc
  rolling_resistance: 0.011     # -, estimate: passenger tyre on dry asphalt at 50-130 km/h
  low_speed_damping_time: 0.015 # s, estimate: critically damps no mode but keeps a car at rest on its tyre springs from ringing (docs/vehicle.md)
  low_speed_damping_fade: 3.0   # m/s, estimate: above about 10 km/h the relaxation itself damps the tyre

driveline:
  front_drive_share: 1.0        # -, spec: front-wheel drive, open differential
  max_axle_torque: 3100.0       # N m, derived: 250 N m (spec, 2.0 HDi 110 PS) x about 13.5 first-gear overall ratio x 0.92
  max_power: 80000.0            # W, spec: 2.0 HDi, 110 PS (80 kW) at 4000 rpm
  driveline_efficiency: 0.90    # -, estimate: manual transaxle

brakes:
  max_brake_torque: 9000.0      # N m, estimate: enough to lock all wheels of the loaded car on dry road (1 g needs about 5.5 kN m)
  brake_front_share: 0.72       # -, estimate: fixed front/rear split; the ideal split of the loaded car at 0.35 g is 0.60, so the front locks first (stable)

environment:
  drag_area: 0.65               # m2, spec: Cd 0.31 x frontal area about 2.1 m2
  air_density: 1.20             # kg/m3, standard air at 20 degC
  gravity: 9.81                 # m/s2, standard
