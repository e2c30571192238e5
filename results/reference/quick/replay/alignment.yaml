# Clock and frame alignment per real run (analysis/replay/align.h)
- segment: origin
  run: robot_log.pb
  pose_source: motion capture
  clock_offset_s: 12.345924  # +- 0.000387 (1 sigma)
  clock_drift: 0  # held: the log is too short to observe it
  frame_yaw_rad: 0.500253  # +- 0.000587
  frame_shift_m: [0.80161, -0.39875]  # +- [0.01012, 0.01012]
  samples: 298
  tilt_rms_rad: 0.00685
  yaw_rms_rad: 0.00388
  position_rms_m: 0.00938
  anchor: robot log base position
  ceres: {iterations: 5, initial_cost: 144.948, final_cost: 144.866, termination: CONVERGENCE, CONVERGENCE}
  marker_frames: {frames: 378, solved: 378, too_few_markers: 0, outlier_markers: 0, mean_rms_m: 0.00217}
- segment: shifted
  run: robot_log.pb
  pose_source: motion capture
  clock_offset_s: 12.345924  # +- 0.000387 (1 sigma)
  clock_drift: 0  # held: the log is too short to observe it
  frame_yaw_rad: 0.500253  # +- 0.000587
  frame_shift_m: [0.80161, -0.39875]  # +- [0.01012, 0.01012]
  samples: 298
  tilt_rms_rad: 0.00685
  yaw_rms_rad: 0.00388
  position_rms_m: 0.00938
  anchor: robot log base position
  ceres: {iterations: 5, initial_cost: 144.948, final_cost: 144.866, termination: CONVERGENCE, CONVERGENCE}
  marker_frames: {frames: 378, solved: 378, too_few_markers: 0, outlier_markers: 0, mean_rms_m: 0.00217}
