parameters:
  strength: {nominal: 1, fitted: 0.870639, std: 0.00582, std_iid: 0.00211}
  latency: {nominal: 0.003, fitted: 0.00731093, std: 0.000159, std_iid: 5.2e-05}
  friction: {nominal: 1, fitted: 0.600956, std: 0.00488, std_iid: 0.00184}
motor_angle_rms_rad:
  fit: {nominal: 0.14069, fitted: 0.02662}
  held_out: {nominal: 0.13166, fitted: 0.02582}
bootstrap_block_steps: 30
fit_steps: 235
ceres: {iterations: 7, termination: NO_CONVERGENCE}
