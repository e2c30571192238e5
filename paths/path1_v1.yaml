# Path 1 as it was until 2026-12-23 (paths/path1.yaml then; every result
# before that date whose config names paths/path1.yaml ran on this geometry,
# path_hash 6a5aef4e2b5a079a in its manifest). Replaced because its right bend
# can be skipped: its tautest curve through the region turns 64 degrees left
# and 0 right, so one turning direction does the whole path.
# Mostly left, as the paper's first path: a long left bend of 90
# degrees, then a right bend of 50 degrees (the paper: the task "requires the
# robot to steer left and right at different angles"). Training path of all
# three methods; its low levels are reused on path 2 and path 3.
# The region begins 0.3 m behind the start pose, so that the robot settling
# or stepping back a little at the start does not end the episode.
# Control points every 0.2 m of arc along a curve of given curvature k(s):
# straight for 0.3 m; 90 degrees left over 2.6 m (k ramps up over 0.5 m as a
# half cosine, holds 0.75 /m, ramps down over 0.5 m); straight 0.1 m; 50
# degrees right over 1.5 m (ramps 0.4 m, holds -0.79 /m); straight 0.1 m.
# Smallest radius about 1.3 m; 4.6 m of centreline ahead of the start.
name: path1_v1
description: 4.6 m ahead of the start, 90 degrees left then 50 degrees right
width_m: 0.55
centreline:
  control_points:
    - [-0.300, 0.000]
    - [-0.150, 0.000]
    - [0.000, 0.000]
    - [0.200, 0.000]
    - [0.400, 0.000]
    - [0.600, 0.004]
    - [0.798, 0.028]
    - [0.991, 0.079]
    - [1.175, 0.159]
    - [1.344, 0.266]
    - [1.495, 0.396]
    - [1.626, 0.547]
    - [1.732, 0.717]
    - [1.812, 0.900]
    - [1.863, 1.093]
    - [1.887, 1.291]
    - [1.891, 1.491]
    - [1.891, 1.691]
    - [1.893, 1.891]
    - [1.910, 2.090]
    - [1.957, 2.284]
    - [2.034, 2.469]
    - [2.140, 2.638]
    - [2.270, 2.790]
    - [2.419, 2.923]
    - [2.572, 3.052]
  resolution_m: 0.02
start: {x: 0, y: 0, yaw_deg: 0}
goal_radius_m: 0.275
time_limit_s: 20
