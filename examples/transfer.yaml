# A transfer: a committed latent low level (trained on path 1 by the quick
# experiment, seed 1), frozen, under a new high level trained on the example
# path. Run it from the repository root:
#
#   build/hrl train examples/transfer.yaml        # -> results/train/transfer
#
# The low level's shapes and PMTG come with it: a config that asks for other
# ones (latent_dim, low_level_bias, a pmtg section) is refused before anything
# runs, naming the field. `hrl policy show FILE` prints what a policy holds.
method: latent
latent_dim: 4                      # the low level's (k = 4)
path: examples/right_left.yaml
init_policy: results/reference/quick/latent_path1/N8_b4_lr0.015_nu0.03_k4/seed1/policy.json
freeze: [low_level]                # only the high level learns
ars:
  num_directions: 8
  top_directions: 4
  step_size: 0.015
  noise_std: 0.03
  seed: 1
max_iterations: 10
checkpoint_every: 5
stop_at_goal: true                 # stop at the first evaluation that reaches the goal
