# Clock and frame alignment per real run (analysis/replay/align.h)
# results/quick/replay/expert_path1/emulated/robot_log.pb: SYNTHETIC: made by hrl emulate-hardware (a perturbed simulation), not a real robot
- segment: run
  run: results/quick/replay/expert_path1/emulated/robot_log.pb
  pose_source: motion capture
  clock_offset_s: 12.345002  # +- 0.000278 (1 sigma, block bootstrap; 0.000220 for independent residuals)
  clock_drift: 1.746e-04  # +- 4.723e-05
  frame_yaw_rad: 0.500099  # +- 0.000139 (0.000344 for independent residuals)
  bootstrap_block_frames: 3
  frame_shift_m: [0.80168, -0.39990]  # +- [0.01124, 0.01124]
  samples: 1073
  tilt_rms_rad: 0.00708
  yaw_rms_rad: 0.00409
  position_rms_m: 0.03073
  anchor: robot log base position
  ceres: {iterations: 4, initial_cost: 559.458, final_cost: 556.555, termination: CONVERGENCE, CONVERGENCE}
  marker_frames: {frames: 1185, solved: 1175, too_few_markers: 10, outlier_markers: 0, mean_rms_m: 0.00220}
