# Path 2: the transfer task, another sequence of turns: 60 degrees right, then
# 80 degrees left (not a mirror of path 1, which is 90 left then 50 right).
# The path-1 low levels are reused here under a new high level.
# The region begins 0.3 m behind the start pose, so that the robot settling
# or stepping back a little at the start does not end the episode.
# Control points every 0.2 m of arc along a curve of given curvature k(s):
# straight for 0.3 m; 60 degrees right over 1.7 m (k ramps over 0.4 m as a
# half cosine, holds -0.81 /m); straight 0.2 m; 80 degrees left over 2.2 m
# (ramps 0.5 m, holds 0.82 /m); straight 0.2 m.
# Smallest radius about 1.2 m; 4.6 m of centreline ahead of the start.
name: path2
description: 4.6 m ahead of the start, 60 degrees right then 80 degrees left
width_m: 0.55
centreline:
  control_points:
    - [-0.300, 0.000]
    - [-0.150, 0.000]
    - [0.000, 0.000]
    - [0.200, 0.000]
    - [0.400, -0.000]
    - [0.600, -0.007]
    - [0.797, -0.039]
    - [0.987, -0.102]
    - [1.163, -0.195]
    - [1.323, -0.315]
    - [1.462, -0.459]
    - [1.576, -0.623]
    - [1.678, -0.795]
    - [1.778, -0.969]
    - [1.879, -1.141]
    - [1.989, -1.308]
    - [2.123, -1.456]
    - [2.278, -1.582]
    - [2.452, -1.680]
    - [2.640, -1.748]
    - [2.836, -1.785]
    - [3.036, -1.789]
    - [3.234, -1.760]
    - [3.426, -1.704]
    - [3.614, -1.637]
    - [3.802, -1.569]
  resolution_m: 0.02
start: {x: 0, y: 0, yaw_deg: 0}
goal_radius_m: 0.275
time_limit_s: 20
