# Example drive cycle (docs/diagnose.md, wear measurements): town streets at 30-50 km/h with
# tight corners (nominal |ay| 1.6-1.9 m/s^2). Format: docs/tracks.md.
name: example cycle, town
transition_length: 20.0
sections:
  - {label: T1, kind: straight, length: 120, initial_speed: "40 km/h", final_speed: "50 km/h"}
  - {label: T2, kind: curve, length: 120, initial_speed: "50 km/h", final_speed: "50 km/h", radius: 100, direction: left}
  - {label: T3, kind: straight, length: 150, initial_speed: "50 km/h", final_speed: "50 km/h"}
  - {label: T4, kind: curve, length: 100, initial_speed: "50 km/h", final_speed: "50 km/h", radius: 110, direction: right}
  - {label: T5, kind: straight, length: 100, initial_speed: "50 km/h", final_speed: "30 km/h"}
  - {label: T6, kind: curve, length: 60, initial_speed: "30 km/h", final_speed: "30 km/h", radius: 40, direction: left}
  - {label: T7, kind: straight, length: 120, initial_speed: "30 km/h", final_speed: "50 km/h"}
  - {label: T8, kind: curve, length: 100, initial_speed: "50 km/h", final_speed: "50 km/h", radius: 105, direction: right}
  - {label: T9, kind: straight, length: 120, initial_speed: "50 km/h", final_speed: "0 km/h"}
