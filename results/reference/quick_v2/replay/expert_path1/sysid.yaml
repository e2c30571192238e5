parameters:
  strength: {nominal: 1, fitted: 0.873973, std: 0.00354, std_iid: 0.000809}
  latency: {nominal: 0.003, fitted: 0.00686901, std: 6.9e-05, std_iid: 3.62e-05}
  friction: {nominal: 1, fitted: 0.613204, std: 0.00565, std_iid: 0.00169}
motor_angle_rms_rad:
  fit: {nominal: 0.09724, fitted: 0.01838}
  held_out: {nominal: 0.16203, fitted: 0.03232}
bootstrap_block_steps: 58
fit_steps: 235
ceres: {iterations: 7, termination: NO_CONVERGENCE}
