# Example drive cycle (docs/diagnose.md, wear measurements): a motorway stretch at 90-100 km/h
# with sweeping curves (nominal |ay| 0.8-1.0 m/s^2). Format: docs/tracks.md.
name: example cycle, motorway
transition_length: 60.0
sections:
  - {label: M1, kind: straight, length: 250, initial_speed: "90 km/h", final_speed: "100 km/h"}
  - {label: M2, kind: curve, length: 300, initial_speed: "100 km/h", final_speed: "100 km/h", radius: 1000, direction: left}
  - {label: M3, kind: straight, length: 300, initial_speed: "100 km/h", final_speed: "100 km/h"}
  - {label: M4, kind: curve, length: 300, initial_speed: "100 km/h", final_speed: "100 km/h", radius: 800, direction: right}
  - {label: M5, kind: straight, length: 300, initial_speed: "100 km/h", final_speed: "0 km/h"}
