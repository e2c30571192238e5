# A random initial command map (2026-12-18): can a latent low level
# trained on a mostly-left path keep a right turn?
#
# Every latent path-1 low level so far learnt its path's first turn under
# every command (bench/studies/study_gait.md, "What the low levels can steer"): with the
# low level's command weights at zero (ARS's start) a command changes nothing
# until ARS has grown them, and by then the command-independent part carries
# the first bend. A random initial high level (high_level_init_std 0.3) did
# not change that on path1_lr. Here the low level's command columns start
# from N(0, 0.3^2) too (low_level_command_init_std 0.3, its other weights at
# zero): from the first update different commands walk different curves, so
# the high level can pick a right-turning command where the path turns right
# and ARS shapes a repertoire instead of growing one from none.
#
#   latent_path1_ll03     quick.yaml's latent_path1 (k 4, coupled, 3 M) with
#                         both random inits
#   latent_path2_ll03     its frozen low level under a new high level on
#                         path 2 (0.5 M, stop at goal), as quick's transfers
#   latent_path3_ll03     the same on path 3
#   latent_path1lr_ll03   on path1_lr, whose right turn cannot be skipped
#   latent_path{2,3}_lr_ll03  its low level transferred to paths 2 and 3
#   pre_ll03              quick's expert pre-training with a random initial
#                         steering column, 5 seeds (seed 3 first: its
#                         pre-training turns only right at 3 M without it)
#
# Run from the repository root:   hrl batch bench/experiments/study_init.yaml
experiment: study_init
description: random initial command columns of the low level (low_level_command_init_std 0.3), latent on path 1 and path1_lr, its transfers, the expert pre-training of seed 3
seeds: [1, 2]
sweep_seeds: [1, 2]
select: {by: final_eval_return, last_evals: 5}
defaults:
  sim: {preset: v1}   # the physics its results were made with (bench/studies/turning_fidelity.md)
  max_iterations: 0
  max_env_steps: 3000000      # BUDGET: path-1 runs
  checkpoint_every: 5
  no_progress_s: 2
  no_progress_m: 0.1
  stop_at_goal: false
  pmtg: {frequency_coupling: 1}
  ars:
    version: V2
    num_directions: 8
    top_directions: 4
    step_size: 0.015
    noise_std: 0.03
    eval_episodes: 1
stages:
  - name: latent_path1_ll03
    method: latent
    path: paths/path1_v1.yaml
    latent_dim: 4
    high_level_init_std: 0.3
    low_level_command_init_std: 0.3
  - name: latent_path2_ll03
    max_env_steps: 500000     # BUDGET: transfer runs
    stop_at_goal: true
    method: latent
    path: paths/path2.yaml
    init_from: latent_path1_ll03
    freeze: [low_level]
    inherit: [latent_dim, low_level_bias]
  - name: latent_path3_ll03
    max_env_steps: 500000     # BUDGET: transfer runs
    stop_at_goal: true
    method: latent
    path: paths/path3.yaml
    init_from: latent_path1_ll03
    freeze: [low_level]
    inherit: [latent_dim, low_level_bias]
  - name: pre_ll03
    method: expert
    task: expert_pretrain
    seeds: [3, 1, 2, 4, 5]    # seed 3 first: the one that turns only right without it
    sweep_seeds: [3]
    no_progress_s: 0
    ars: {top_directions: 8}
    expert: {max_turn_rate_radps: 0.3, alpha: 40}
    low_level_command_init_std: 0.3
  - name: latent_path1lr_ll03
    method: latent
    path: paths/path1_lr.yaml
    latent_dim: 4
    high_level_init_std: 0.3
    low_level_command_init_std: 0.3
  # The path1_lr low level under a new high level on paths 2 and 3, as the
  # path-1 transfers above (its seed 1 is the first latent low level with a
  # steady route on both: bench/studies/study_init.md, "A random initial command map").
  - name: latent_path2_lr_ll03
    max_env_steps: 500000     # BUDGET: transfer runs
    stop_at_goal: true
    method: latent
    path: paths/path2.yaml
    init_from: latent_path1lr_ll03
    freeze: [low_level]
    inherit: [latent_dim, low_level_bias]
  - name: latent_path3_lr_ll03
    max_env_steps: 500000     # BUDGET: transfer runs
    stop_at_goal: true
    method: latent
    path: paths/path3.yaml
    init_from: latent_path1lr_ll03
    freeze: [low_level]
    inherit: [latent_dim, low_level_bias]
