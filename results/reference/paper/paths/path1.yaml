# The path this experiment was trained on, under the name it had then (now paths/bend_left.yaml).
# bend_left: one long bend to the left (path 1 until the paths were redesigned;
# the reference results in results/reference/paper and figures were trained on it).
# The region begins 0.3 m behind the start pose, so that the robot settling
# or stepping back a little at the start does not end the episode.
# Control points along a curve that runs straight for 0.4 m, then turns with
# a curvature ramping from 0 to 0.6 /m over 1.4 m, holding 0.6 /m for 1.4 m
# and easing to 0.2 /m over the last 0.8 m: about 90 degrees of left turn,
# smallest radius about 1.5 m. The first three points lie on the x axis, so
# the path leaves the start heading +x.
name: path1
description: 4 m ahead of the start (4.3 m in all), a left bend of about 90 degrees
width_m: 0.55
centreline:
  control_points:
    - [-0.300, 0.000]
    - [-0.150, 0.000]
    - [0.000, 0.000]
    - [0.200, 0.000]
    - [0.400, 0.000]
    - [0.800, 0.005]
    - [1.198, 0.037]
    - [1.589, 0.123]
    - [1.953, 0.286]
    - [2.268, 0.531]
    - [2.516, 0.843]
    - [2.683, 1.206]
    - [2.764, 1.597]
    - [2.781, 1.996]
  resolution_m: 0.02
start: {x: 0, y: 0, yaw_deg: 0}
goal_radius_m: 0.275
time_limit_s: 20
