# Path 1, 75 left then 65 right (a candidate redesign of path 1, 2026-12-18):
# mostly left, as the paper's first path, with a right turn that cannot be
# skipped, and a first turn the paper's high level can learn.
# Why: the paper's high level is linear in (x, y, cos yaw, sin yaw). Over an
# ideal steering low level (`hrl path unicycle`, 5 seeds) it reaches the goal
# of paths/path1.yaml (90 left first) only after 3.5-4.3 M env steps and of
# paths/path1_lr.yaml (110 left first) after 4.8 M, against 0.37 M on path 2
# and 0.29 M on path 3, whose first turns are 60 and 45 degrees. Measured on
# generated L-then-R paths, the cost follows the first turn: 0.36-0.38 M at
# 60 degrees, 0.84-0.95 M at 75 (curvature 0.75 /m), 3.8 M or never at 90,
# whatever the second turn (bench/studies/path_grid.md, "A path 1 the paper's high level
# can learn"). Here: 0.67 M. And paths/path1.yaml's right bend can be
# skipped (its tautest curve turns 0 degrees right), so its low levels learn
# no right turn; here the tautest curve turns 52 degrees left and 30 right.
# The region begins 0.3 m behind the start pose, so that the robot settling
# or stepping back a little at the start does not end the episode.
# Control points every 0.2 m of arc along a curve of given curvature k(s):
# straight for 0.3 m; 75 degrees left (k ramps up over 0.4 m as a half
# cosine, holds 0.9 /m, ramps down over 0.4 m); straight 0.6 m; 65 degrees
# right (ramps 0.4 m, holds -1.2 /m); straight 1.2 m.
# Smallest radius 0.68 m (`hrl path check`); 5.2 m of centreline ahead of the
# start.
name: path1_l75
description: 5.2 m ahead of the start, 75 degrees left then 65 degrees right
width_m: 0.55
centreline:
  control_points:
    - [-0.300, 0.000]
    - [-0.150, 0.000]
    - [0.000, 0.000]
    - [0.200, 0.000]
    - [0.400, 0.000]
    - [0.600, 0.008]
    - [0.796, 0.044]
    - [0.983, 0.114]
    - [1.154, 0.217]
    - [1.305, 0.349]
    - [1.429, 0.505]
    - [1.523, 0.681]
    - [1.587, 0.871]
    - [1.640, 1.064]
    - [1.692, 1.257]
    - [1.743, 1.450]
    - [1.795, 1.643]
    - [1.852, 1.835]
    - [1.937, 2.015]
    - [2.062, 2.171]
    - [2.221, 2.292]
    - [2.404, 2.372]
    - [2.598, 2.417]
    - [2.795, 2.452]
    - [2.992, 2.486]
    - [3.189, 2.521]
    - [3.386, 2.556]
    - [3.583, 2.590]
    - [3.780, 2.625]
  resolution_m: 0.02
start: {x: 0, y: 0, yaw_deg: 0}
goal_radius_m: 0.275
time_limit_s: 20
