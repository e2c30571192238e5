# SYNTHETIC: made by hrl emulate-hardware (a perturbed simulation), not a real robot
synthetic: "SYNTHETIC: made by hrl emulate-hardware (a perturbed simulation), not a real robot"
clock_offset_s: 12.345000000000001
clock_drift: 0.00020000000000000001
frame_yaw_rad: 0.5
frame_shift_m: [0.80000000000000004, -0.40000000000000002]
ground_friction: 0.59999999999999998
motor_strength_ratio: 0.90000000000000002
extra_latency_s: 0.0040000000000000001
pd_latency_s: 0.0070000000000000001
payload_kg: 0.25
payload_position_m: [0.029999999999999999, -0.014999999999999999, 0]
mocap_format: c3d
arena_margin_m: 0.29999999999999999
capture_rate_hz: 120
marker_noise_m: 0.0015
seed: 1
