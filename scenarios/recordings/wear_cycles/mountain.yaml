# Example drive cycle (docs/diagnose.md, wear measurements): a winding road at 55-65 km/h,
# curve after curve (nominal |ay| 1.7-2.0 m/s^2). Format: docs/tracks.md.
name: example cycle, winding road
transition_length: 30.0
sections:
  - {label: W1, kind: straight, length: 100, initial_speed: "50 km/h", final_speed: "60 km/h"}
  - {label: W2, kind: curve, length: 150, initial_speed: "60 km/h", final_speed: "60 km/h", radius: 145, direction: left}
  - {label: W3, kind: curve, length: 150, initial_speed: "60 km/h", final_speed: "60 km/h", radius: 150, direction: right}
  - {label: W4, kind: straight, length: 80, initial_speed: "60 km/h", final_speed: "65 km/h"}
  - {label: W5, kind: curve, length: 150, initial_speed: "65 km/h", final_speed: "65 km/h", radius: 170, direction: left}
  - {label: W6, kind: curve, length: 150, initial_speed: "65 km/h", final_speed: "55 km/h", radius: 140, direction: right}
  - {label: W7, kind: curve, length: 150, initial_speed: "55 km/h", final_speed: "55 km/h", radius: 125, direction: left}
  - {label: W8, kind: straight, length: 150, initial_speed: "55 km/h", final_speed: "0 km/h"}
