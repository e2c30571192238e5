# SYNTHETIC sample (hrl emulate-hardware), not a real robot: one emulated
# run replayed as two segments, the second "virtually moved down the path"
# by 0.4 m as in the paper's hardware validation.
policy: policy.json
path: ../../../../paths/bend_left.yaml
high_level_rate_hz: 10
latency_s: 0.05
sim_runs: 3
seed: 0
segments:
  - name: origin
    runs:
      - {robot_log: robot_log.pb, mocap: mocap.csv, layout: layout.yaml}
  - name: shifted
    offset_m: [0.4, 0.0]
    runs:
      - {robot_log: robot_log.pb, mocap: mocap.csv, layout: layout.yaml}
