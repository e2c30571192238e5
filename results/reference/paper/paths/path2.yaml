# The path this experiment was trained on, under the name it had then (now paths/s_right_left.yaml).
# s_right_left: an S, first to the right, then back to the left (path 2 until
# the paths were redesigned; the reference results in results/reference/paper
# and figures were trained on it).
# The region begins 0.3 m behind the start pose, so that the robot settling
# or stepping back a little at the start does not end the episode.
# Control points along a curve that runs straight for 0.4 m, then has a
# curvature of -0.7 sin(2 pi (s - 0.4) / 3.6) /m: about 45 degrees each way,
# 1.35 m of lateral shift, smallest radius about 1.3 m. The first three points
# lie on the x axis, so the path leaves the start heading +x.
name: path2
description: 4 m ahead of the start (4.3 m in all), an S-bend to the right then to the left
width_m: 0.55
centreline:
  control_points:
    - [-0.300, 0.000]
    - [-0.150, 0.000]
    - [0.000, 0.000]
    - [0.200, 0.000]
    - [0.400, 0.000]
    - [0.800, -0.013]
    - [1.190, -0.094]
    - [1.546, -0.274]
    - [1.851, -0.532]
    - [2.131, -0.817]
    - [2.436, -1.075]
    - [2.792, -1.256]
    - [3.183, -1.337]
    - [3.582, -1.350]
  resolution_m: 0.02
start: {x: 0, y: 0, yaw_deg: 0}
goal_radius_m: 0.275
time_limit_s: 20
