# Example drive cycle (docs/diagnose.md, wear measurements): a country road at 70-90 km/h
# (nominal |ay| 1.3-1.9 m/s^2). Format: docs/tracks.md.
name: example cycle, country road
transition_length: 40.0
sections:
  - {label: R1, kind: straight, length: 150, initial_speed: "70 km/h", final_speed: "85 km/h"}
  - {label: R2, kind: curve, length: 250, initial_speed: "85 km/h", final_speed: "85 km/h", radius: 330, direction: right}
  - {label: R3, kind: straight, length: 150, initial_speed: "85 km/h", final_speed: "85 km/h"}
  - {label: R4, kind: curve, length: 250, initial_speed: "85 km/h", final_speed: "80 km/h", radius: 300, direction: left}
  - {label: R5, kind: straight, length: 150, initial_speed: "80 km/h", final_speed: "90 km/h"}
  - {label: R6, kind: curve, length: 200, initial_speed: "90 km/h", final_speed: "90 km/h", radius: 480, direction: right}
  - {label: R7, kind: straight, length: 200, initial_speed: "90 km/h", final_speed: "0 km/h"}
