# Path 1, left and right (a candidate redesign of path 1, 2026-12-17): mostly
# left, as the paper's first path, but its right turn cannot be skipped.
# Why: on paths/path1.yaml (90 left, then 50 right) the tautest curve through
# the region (the shortest one from the start to the goal disc) turns 64
# degrees left and 0 degrees right: the 0.55 m region absorbs the right bend
# when the left bend is under-turned, so a policy never has to turn right,
# and the path-1 low levels learn no right turn (bench/studies/study_long.md, "Budgets
# above 1 M env steps"), which paths 2 and 3 need (the tautest curves there
# turn 33 and 38 degrees right). Here the tautest curve turns 80 degrees left
# and 31 degrees right.
# The region begins 0.3 m behind the start pose, so that the robot settling
# or stepping back a little at the start does not end the episode.
# Control points every 0.2 m of arc along a curve of given curvature k(s):
# straight for 0.3 m; 110 degrees left over 2.6 m (k ramps up over 0.5 m as a
# half cosine, holds 0.91 /m, ramps down over 0.5 m); straight 0.1 m; 90
# degrees right over 2.1 m (ramps 0.4 m, holds -0.92 /m); straight 0.1 m.
# Smallest radius about 1.1 m; 5.2 m of centreline ahead of the start.
name: path1_lr
description: 5.2 m ahead of the start, 110 degrees left then 90 degrees right
width_m: 0.55
centreline:
  control_points:
    - [-0.300, 0.000]
    - [-0.150, 0.000]
    - [0.000, 0.000]
    - [0.200, 0.000]
    - [0.400, 0.000]
    - [0.600, 0.005]
    - [0.798, 0.034]
    - [0.987, 0.097]
    - [1.162, 0.193]
    - [1.317, 0.319]
    - [1.446, 0.472]
    - [1.545, 0.645]
    - [1.611, 0.834]
    - [1.642, 1.031]
    - [1.636, 1.231]
    - [1.595, 1.426]
    - [1.531, 1.616]
    - [1.463, 1.804]
    - [1.396, 1.992]
    - [1.347, 2.186]
    - [1.333, 2.385]
    - [1.355, 2.584]
    - [1.414, 2.775]
    - [1.507, 2.952]
    - [1.630, 3.108]
    - [1.781, 3.240]
    - [1.953, 3.342]
    - [2.138, 3.417]
    - [2.325, 3.486]
  resolution_m: 0.02
start: {x: 0, y: 0, yaw_deg: 0}
goal_radius_m: 0.275
time_limit_s: 20
