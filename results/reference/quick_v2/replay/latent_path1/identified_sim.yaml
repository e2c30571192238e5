# hrl sysid: preset default with strength, latency, friction fitted to results/quick/replay/latent_path1/emulated/robot_log.pb
#   strength: 0.870639 (nominal 1, std 0.00582)
#   latency: 0.00731093 (nominal 0.003, std 0.000159)
#   friction: 0.600956 (nominal 1, std 0.00488)
model:
  merge_fixed_links: true
  inertia: collision_shapes
  ground_contact: legs_and_body
  urdf_file: ""
  payload_kg: 0
  payload_position_m: [0, 0, 0]
physics:
  time_step_s: 0.002
  solver_iterations: 20
  residual_threshold: 9.9999999999999995e-08
  erp2: 0.080000000000000002
  friction_erp: 0.20000000000000001
  linear_slop: 1.0000000000000001e-05
  warmstarting_factor: 0.10000000000000001
  warmstarting: true
  articulated_warmstarting_factor: 0.84999999999999998
  friction_anchors: true
  loop_erp: 0.20000000000000001
  loop_inner_iterations: 1
  gravity_mps2: 10
  body_damping: 0
  planar_loops: true
  loop_max_impulse: 500
  ground_friction: 0.60095560047868668
  ground_restitution: 0
  soft_contact: true
  ground_shape: plane
  self_collision: false
  cone_friction: false
motor:
  kp: 1
  kd: 0.014999999999999999
  voltage_v: 16
  resistance_ohm: 0.186
  torque_constant_nm_per_a: 0.095399999999999999
  viscous_damping: 0
  voltage_clip_v: 50
  observed_torque_limit_nm: 5.7000000000000002
  current_table_a: [0, 10, 20, 30, 40, 50, 60]
  torque_table_nm: [0, 1, 1.8999999999999999, 2.4500000000000002, 3, 3.25, 3.5]
  strength_ratio: 0.870638578640622
sensors:
  pd_latency_s: 0.0073109309315251185
  control_latency_s: 0.02
  noise_motor_angle_rad: 0
  noise_motor_velocity_radps: 0
  noise_rpy_rad: 0
  noise_rate_radps: 0
control_period_s: 0.0060000000000000001
settle_s: 0.5
