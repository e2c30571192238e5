# Path 3: only for checking generalisation (never used to tune anything): 45
# degrees left, then 90 degrees right, the turn the path-1 low levels see
# least of. The path-1 low levels are reused here under a new high level.
# The region begins 0.3 m behind the start pose, so that the robot settling
# or stepping back a little at the start does not end the episode.
# Control points every 0.2 m of arc along a curve of given curvature k(s):
# straight for 0.3 m; 45 degrees left over 1.3 m (k ramps over 0.35 m as a
# half cosine, holds 0.83 /m); straight 0.2 m; 90 degrees right over 2.6 m
# (ramps 0.5 m, holds -0.75 /m); straight 0.2 m.
# Smallest radius about 1.2 m; 4.6 m of centreline ahead of the start.
name: path3
description: 4.6 m ahead of the start, 45 degrees left then 90 degrees right (generalisation only)
width_m: 0.55
centreline:
  control_points:
    - [-0.300, 0.000]
    - [-0.150, 0.000]
    - [0.000, 0.000]
    - [0.200, 0.000]
    - [0.400, 0.000]
    - [0.600, 0.009]
    - [0.796, 0.046]
    - [0.984, 0.115]
    - [1.157, 0.213]
    - [1.313, 0.339]
    - [1.456, 0.479]
    - [1.597, 0.620]
    - [1.739, 0.761]
    - [1.889, 0.894]
    - [2.054, 1.006]
    - [2.234, 1.093]
    - [2.425, 1.152]
    - [2.622, 1.181]
    - [2.822, 1.181]
    - [3.020, 1.152]
    - [3.211, 1.093]
    - [3.391, 1.006]
    - [3.556, 0.894]
    - [3.705, 0.761]
    - [3.847, 0.620]
    - [3.989, 0.479]
  resolution_m: 0.02
start: {x: 0, y: 0, yaw_deg: 0}
goal_radius_m: 0.275
time_limit_s: 20
