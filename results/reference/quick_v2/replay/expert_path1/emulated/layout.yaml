# SYNTHETIC: made by hrl emulate-hardware (a perturbed simulation), not a real robot
synthetic: "SYNTHETIC: made by hrl emulate-hardware (a perturbed simulation), not a real robot"
# Marker layout: positions in the robot's body frame (x forward, y left, z up), m.
min_markers: 3
markers:
  - {id: 101, position: [0.15, 0.05, 0.05]}
  - {id: 102, position: [0.15, -0.05, 0.05]}
  - {id: 103, position: [-0.15, 0.05, 0.05]}
  - {id: 104, position: [-0.15, -0.05, 0.05]}
  - {id: 105, position: [0, 0, 0.08]}
  - {id: 106, position: [0.05, 0.1, 0.01]}
  - {id: 107, position: [-0.05, -0.1, 0.01]}
  - {id: 108, position: [0.2, 0, 0.02]}
