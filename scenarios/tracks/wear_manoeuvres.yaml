# Manoeuvres for a wear-rate map over (ax, ay, v) (seed 002, section 5.2; `parrt wear-map`).
#
# They cover the envelope of calm driving, 50-100 km/h, |ay| <= 2 m/s^2, -0.9 <= ax <= 0.8 m/s^2,
# in both curve directions: steady curves at about 1 and 1.9 m/s^2 at low (55 km/h), middle
# (75-80 km/h) and high (100 km/h) speed, whose transitions sweep ay from 0 to their level;
# curves taken while speeding up and while slowing down, each way; straights speeding up
# (0.7-0.8 m/s^2), cruising and braking (0.8-0.9 m/s^2) across the speed range. Wear grows
# faster than the forces, so a map interpolates well only between manoeuvres of similar
# severity: a cruising straight and a 1.6 m/s^2 curve differ sixfold on the outer front
# (docs/wear.md). None of the sections is one of scenarios/tracks/calm_route.yaml, which
# checks a map built from these (benchmarks/route_extrapolation.py).
#
# Each line ends with the nominal longitudinal and lateral accelerations [m/s^2]
# (ax = (v1^2 - v0^2) / 2L, ay = v^2 / R). Format: docs/tracks.md.
name: wear-map manoeuvres (calm-driving envelope, both directions, 50-100 km/h)
transition_length: 40.0  # m
sections:
  - {label: M1, kind: straight, length: 250, initial_speed: "50 km/h", final_speed: "85 km/h"}                              # 0.73, 0
  - {label: M2, kind: curve, length: 250, initial_speed: "85 km/h", final_speed: "80 km/h", radius: 490, direction: left}   # -0.23, 1.14-1.01
  - {label: M3, kind: curve, length: 250, initial_speed: "80 km/h", final_speed: "80 km/h", radius: 490, direction: right}  # 0, 1.01
  - {label: M4, kind: straight, length: 180, initial_speed: "80 km/h", final_speed: "100 km/h"}                             # 0.77, 0
  - {label: M5, kind: straight, length: 150, initial_speed: "100 km/h", final_speed: "100 km/h"}                            # 0, 0
  - {label: M6, kind: curve, length: 300, initial_speed: "100 km/h", final_speed: "100 km/h", radius: 390, direction: left}  # 0, 1.98
  - {label: M7, kind: curve, length: 250, initial_speed: "100 km/h", final_speed: "100 km/h", radius: 760, direction: right} # 0, 1.02
  - {label: M8, kind: curve, length: 250, initial_speed: "100 km/h", final_speed: "100 km/h", radius: 400, direction: right} # 0, 1.93
  - {label: M9, kind: straight, length: 300, initial_speed: "100 km/h", final_speed: "55 km/h"}                             # -0.90, 0
  - {label: M10, kind: curve, length: 200, initial_speed: "55 km/h", final_speed: "55 km/h", radius: 130, direction: left}   # 0, 1.80
  - {label: M11, kind: curve, length: 200, initial_speed: "55 km/h", final_speed: "55 km/h", radius: 130, direction: right}  # 0, 1.80
  - {label: M12, kind: curve, length: 200, initial_speed: "55 km/h", final_speed: "70 km/h", radius: 240, direction: left}   # 0.36, 0.97-1.58
  - {label: M13, kind: curve, length: 200, initial_speed: "70 km/h", final_speed: "55 km/h", radius: 250, direction: right}  # -0.36, 1.51-0.93
  - {label: M14, kind: straight, length: 150, initial_speed: "55 km/h", final_speed: "78 km/h"}                             # 0.79, 0
  - {label: M15, kind: curve, length: 250, initial_speed: "78 km/h", final_speed: "75 km/h", radius: 220, direction: right}  # -0.09, 2.13-1.97
  - {label: M16, kind: curve, length: 200, initial_speed: "75 km/h", final_speed: "90 km/h", radius: 700, direction: left}   # 0.48, 0.62-0.89
  - {label: M17, kind: curve, length: 200, initial_speed: "90 km/h", final_speed: "80 km/h", radius: 330, direction: left}   # -0.33, 1.89-1.50
  - {label: M18, kind: straight, length: 300, initial_speed: "80 km/h", final_speed: "0 km/h"}                              # -0.82, 0
