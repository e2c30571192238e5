# Path 2: an S, first to the right, then back to the left (the transfer task).
# Control points every 0.4 m along a curve that runs straight for 0.3 m, then
# has curvature -0.7 sin(2 pi (s - 0.3) / 3.7) /m: about 50 degrees each way,
# 1.4 m of lateral shift, smallest radius about 1.1 m.
name: path2
description: 4 m, an S-bend to the right then the left
width_m: 0.55
centreline:
  control_points:
    - [0.000, 0.000]
    - [0.400, 0.000]
    - [0.799, -0.024]
    - [1.184, -0.127]
    - [1.528, -0.329]
    - [1.821, -0.600]
    - [2.096, -0.891]
    - [2.400, -1.150]
    - [2.757, -1.328]
    - [3.148, -1.408]
    - [3.548, -1.420]
  resolution_m: 0.02
start: {x: 0, y: 0, yaw_deg: 0}
goal_radius_m: 0.275
time_limit_s: 20
