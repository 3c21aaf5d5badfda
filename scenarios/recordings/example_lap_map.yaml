# Column map of example_lap.csv, a logger export (docs/recordings.md, CSV with a column map).
attributes: {steering_ratio: 16.0, vehicle: "saloon, loaded (example)"}
time: {column: "Time", unit: "s"}
position_x: {column: "X", unit: "m"}
position_y: {column: "Y", unit: "m"}
vx: {column: "Speed", unit: "km/h"}
ax: {column: "G long", unit: "g"}
ay: {column: "G lat", unit: "g"}
yaw_rate: {column: "Yaw rate", unit: "deg/s"}
steer_hand: {column: "Steer", unit: "deg"}
throttle: {column: "Throttle", unit: "%"}
brake: {column: "Brake", unit: "%"}
wheel_speed:
  - {column: "WS FL", wheel: LF, unit: "rpm"}
  - {column: "WS FR", wheel: RF, unit: "rpm"}
  - {column: "WS RL", wheel: LR, unit: "rpm"}
  - {column: "WS RR", wheel: RR, unit: "rpm"}
