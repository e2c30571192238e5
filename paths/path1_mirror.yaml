# Path 1 mirrored (y -> -y): a long right bend of 90 degrees, then a left
# bend of 50 degrees. Not a training or transfer path of any claim: a probe
# of the simulated robot's left-right symmetry (bench/studies/study_mirror.md, "A
# mirror-symmetric expert low level"): over a symmetric robot every method
# would learn it as it learns path 1, with the turns swapped.
name: path1_mirror
description: path 1 mirrored, 4.6 m ahead of the start, 90 degrees right then 50 degrees left
width_m: 0.55
centreline:
  control_points:
    - [-0.300, 0.000]
    - [-0.150, 0.000]
    - [0.000, 0.000]
    - [0.200, 0.000]
    - [0.400, 0.000]
    - [0.600, -0.004]
    - [0.798, -0.028]
    - [0.991, -0.079]
    - [1.175, -0.159]
    - [1.344, -0.266]
    - [1.495, -0.396]
    - [1.626, -0.547]
    - [1.732, -0.717]
    - [1.812, -0.900]
    - [1.863, -1.093]
    - [1.887, -1.291]
    - [1.891, -1.491]
    - [1.891, -1.691]
    - [1.893, -1.891]
    - [1.910, -2.090]
    - [1.957, -2.284]
    - [2.034, -2.469]
    - [2.140, -2.638]
    - [2.270, -2.790]
    - [2.419, -2.923]
    - [2.572, -3.052]
  resolution_m: 0.02
start: {x: 0, y: 0, yaw_deg: 0}
goal_radius_m: 0.275
time_limit_s: 20
