# Clock and frame alignment per real run (analysis/replay/align.h)
# results/quick/replay/latent_path1/emulated/robot_log.pb: SYNTHETIC: made by hrl emulate-hardware (a perturbed simulation), not a real robot
- segment: run
  run: results/quick/replay/latent_path1/emulated/robot_log.pb
  pose_source: motion capture
  clock_offset_s: 12.344946  # +- 0.000176 (1 sigma, block bootstrap; 0.000137 for independent residuals)
  clock_drift: 2.032e-04  # +- 1.656e-05
  frame_yaw_rad: 0.500020  # +- 0.000089 (0.000257 for independent residuals)
  bootstrap_block_frames: 3
  frame_shift_m: [0.80067, -0.40010]  # +- [0.01144, 0.01144]
  samples: 1998
  tilt_rms_rad: 0.00706
  yaw_rms_rad: 0.00411
  position_rms_m: 0.05362
  anchor: robot log base position
  ceres: {iterations: 20, initial_cost: 1070.26, final_cost: 1030.73, termination: CONVERGENCE, CONVERGENCE}
  marker_frames: {frames: 2129, solved: 2100, too_few_markers: 29, outlier_markers: 0, mean_rms_m: 0.00219}
