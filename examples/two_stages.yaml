# A two-stage experiment for `hrl batch`: latent on path 1 over two step
# sizes (the winner chosen on the sweep seed), then its low level, frozen,
# under a new high level on the example path. Run it from the repository root:
#
#   build/hrl batch examples/two_stages.yaml --dry-run   # the plan, and every check
#   build/hrl batch examples/two_stages.yaml             # -> results/two_stages
#
# The format is bench/EXPERIMENTS.md's. `hrl batch --adopt results/train`
# takes a finished `hrl train` run of the same config instead of training it
# again.
experiment: two_stages
seeds: [1, 2]                      # the winner is run on these
sweep_seeds: [1]                   # the settings are compared on these
defaults:                          # every stage's config starts from these
  episode_time_limit_s: 0
  max_iterations: 10
  checkpoint_every: 5
  ars: {num_directions: 8, top_directions: 4, noise_std: 0.03}
stages:
  - name: latent_path1
    method: latent
    path: paths/path1.yaml
    grid:
      ars.step_size: [0.015, 0.03]
  - name: latent_right_left
    method: latent
    path: examples/right_left.yaml
    init_from: latent_path1        # each seed starts from that seed's policy of the winner
    freeze: [low_level]
    stop_at_goal: true
