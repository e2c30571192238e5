# Learning-budget study, part 5: a path 1 whose right turn cannot
# be skipped. The path-1 low levels of study_long.yaml reach path 1's goal
# but learn no right turn (their latent sweeps: every command turns left or
# goes straight), because the tautest curve through path 1's region turns
# right by 0 degrees; paths 2 and 3 need 33 and 38 degrees of it.
# paths/path1_lr.yaml (110 left, then 90 right; tautest curve: 80 left, 31
# right) is the candidate. Same settings as study_long.yaml: the latent
# method (k = 4) for 3 M env steps on it, then its low level frozen under a
# new high level on paths 2 and 3 for 1 M; then seed 2 for 6 M, and k = 2
# for 3 M. Results: bench/studies/study_turns.md, "A path 1 whose right turn cannot be
# skipped".
#
# Run from the repository root:   hrl batch bench/experiments/study_turns.yaml
experiment: study_turns
description: latent k 4 on a path 1 that needs right turns (3 M), transfer to paths 2 and 3 (1 M), sweep seeds
seeds: [1, 2]
sweep_seeds: [1, 2]
select: {by: final_eval_return, last_evals: 5}
defaults:
  pmtg: {generator: per_leg}  # the TG these results used (the default before tg_simple)
  sim: {preset: v1}   # the physics its results were made with (bench/studies/turning_fidelity.md)
  max_iterations: 0
  max_env_steps: 3000000      # BUDGET: path-1 runs
  checkpoint_every: 5
  no_progress_s: 2
  no_progress_m: 0.1
  ars:
    version: V2
    num_directions: 8
    top_directions: 4
    step_size: 0.015
    noise_std: 0.03
    eval_episodes: 1
stages:
  - name: latent_path1lr
    method: latent
    path: paths/path1_lr.yaml
    latent_dim: 4
  - name: latent_path2
    max_env_steps: 1000000    # BUDGET: transfer runs
    method: latent
    path: paths/path2.yaml
    init_from: latent_path1lr
    freeze: [low_level]
    inherit: [latent_dim, low_level_bias]
  - name: latent_path3
    max_env_steps: 1000000    # BUDGET: transfer runs
    method: latent
    path: paths/path3.yaml
    init_from: latent_path1lr
    freeze: [low_level]
    inherit: [latent_dim, low_level_bias]
  # Is it the budget? Seed 2 (whose last 5 evaluations were still rising at
  # 3 M) for 6 M env steps; its first 3 M are latent_path1lr's seed 2.
  - name: latent_path1lr_6m
    method: latent
    path: paths/path1_lr.yaml
    latent_dim: 4
    max_env_steps: 6000000    # BUDGET
    seeds: [2]
    sweep_seeds: [2]
  # k = 2 (better than 4 on path 1 at 0.5 M in quick.yaml), 3 M env steps.
  - name: latent2_path1lr
    method: latent
    path: paths/path1_lr.yaml
    latent_dim: 2
  # More exploration against the plateau at the right turn: noise 0.05
  # instead of 0.03, k = 4, 3 M env steps.
  - name: latent_path1lr_nu05
    method: latent
    path: paths/path1_lr.yaml
    latent_dim: 4
    ars: {noise_std: 0.05}
