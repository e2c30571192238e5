# Path 1: one long bend to the left (like the first path of the paper).
# Control points every 0.4 m along a curve whose curvature ramps from 0 to
# 0.6 /m over the first 1.5 m, holds for 1.5 m, and eases to 0.2 /m at the
# end: about 100 degrees of left turn, smallest radius about 1.4 m.
name: path1
description: 4 m, a left bend of about 100 degrees
width_m: 0.55
centreline:
  control_points:
    - [0.000, 0.000]
    - [0.400, 0.004]
    - [0.799, 0.034]
    - [1.190, 0.115]
    - [1.559, 0.268]
    - [1.881, 0.503]
    - [2.138, 0.808]
    - [2.316, 1.165]
    - [2.404, 1.555]
    - [2.410, 1.954]
    - [2.359, 2.351]
  resolution_m: 0.02
start: {x: 0, y: 0, yaw_deg: 0}
goal_radius_m: 0.275
time_limit_s: 20
