# Learning-budget study, part 6: the PMTG's gait. With one
# frequency output per leg (PmtgOptions::frequency_coupling 0, the default)
# a learnt low level's legs run at different frequencies under a fixed
# command, so the gait drifts: the path1_lr low level of study_turns.yaml
# (latent_path1lr_6m, seed 2) holds its legs' phase offsets under none of 25
# fixed commands of a 5 x 5 grid (the offsets slip by up to pi within 6 s,
# leg frequencies 1.0-2.6 Hz). frequency_coupling 1 runs the four TGs at the
# mean of the four frequency outputs, so the trot stays a trot. Same settings
# as study_turns.yaml otherwise. Results: bench/studies/study_gait.md, "The gait".
#
# Run from the repository root:   hrl batch bench/experiments/study_gait.yaml
experiment: study_gait
description: the PMTG's frequency coupling (one frequency for all legs) on path1_lr, latent k 4, 3 M, sweep seeds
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
  ars:
    version: V2
    num_directions: 8
    top_directions: 4
    step_size: 0.015
    noise_std: 0.03
    eval_episodes: 1
stages:
  - name: latent_path1lr_fc1
    method: latent
    path: paths/path1_lr.yaml
    latent_dim: 4
    pmtg: {frequency_coupling: 1}
  # Path 1, where without coupling the latent method reached the goal on
  # both sweep seeds within 3 M env steps (1.09 M and 2.67 M, study_long) and
  # flat and expert on neither: the same three runs with coupling 1.
  - name: latent_path1_fc1
    method: latent
    path: paths/path1_v1.yaml
    latent_dim: 4
    pmtg: {frequency_coupling: 1}
  # The expert's low level as study_long's pre_allb_turn03 (full steering at
  # 0.3 rad/s, b = N, 1 M env steps), with coupling 1; then its high level
  # on path 1 (the low level brings its PMTG).
  - name: pre_turn03_fc1
    method: expert
    task: expert_pretrain
    max_env_steps: 1000000    # BUDGET: expert pre-training
    no_progress_s: 0
    ars: {top_directions: 8}
    expert: {max_turn_rate_radps: 0.3}
    pmtg: {frequency_coupling: 1}
  - name: expert_path1_fc1
    method: expert
    path: paths/path1_v1.yaml
    init_from: pre_turn03_fc1
    freeze: [low_level]
  - name: flat_path1_fc1
    method: flat
    path: paths/path1_v1.yaml
    pmtg: {frequency_coupling: 1}
  # The latent channel's saddle: with both levels starting at zero every
  # command is 0, so the low level's command weights get no signal until the
  # high level's have grown, and the low level learns the first turn without
  # them (the sweeps of the coupled low levels: every command turns left by
  # 0.07-0.12 rad/s or more, none goes straight). A random initial high level
  # (N(0, 0.3^2) weights) gives commands that vary along the path from the
  # first iteration.
  - name: latent_path1lr_fc1_h03
    method: latent
    path: paths/path1_lr.yaml
    latent_dim: 4
    pmtg: {frequency_coupling: 1}
    high_level_init_std: 0.3
  # A coupled expert that turns: pre_turn03_fc1's seed 1 walks at the
  # forward cap (0.46-0.52 m/s) and turns left at 0.04 rad/s, so the forward
  # term outweighs steering; half the forward weight (alpha 40 instead of
  # 80), same otherwise; then its high level on path 1.
  - name: pre_turn03_a40_fc1
    method: expert
    task: expert_pretrain
    seeds: [1, 2, 3, 4, 5]    # does it steer both ways on every seed?
    max_env_steps: 1000000    # BUDGET: expert pre-training
    no_progress_s: 0
    ars: {top_directions: 8}
    expert: {max_turn_rate_radps: 0.3, alpha: 40}
    pmtg: {frequency_coupling: 1}
  - name: expert_path1_a40_fc1
    method: expert
    path: paths/path1_v1.yaml
    init_from: pre_turn03_a40_fc1
    freeze: [low_level]
  # A steadier success measure: IMU noise (roll and pitch 0.01 rad, their
  # rates 0.05 rad/s; the high level's pose stays exact) in training and
  # evaluation, and 3 evaluation episodes per iteration, so that the goal
  # counts when 2 of 3 differently-noised episodes reach it. Without noise an
  # episode is deterministic given the policy, and the final path-1 policies
  # of latent_path1 (study_long) reach the goal in 1 of 16 noisy episodes
  # (seeds 1, 2; 8 each), those of latent_path1_fc1 in 0 of 16 but
  # with a mean return of 3.5-3.6 against 2.4-2.8.
  - name: latent_path1_fc1_noise
    method: latent
    path: paths/path1_v1.yaml
    latent_dim: 4
    pmtg: {frequency_coupling: 1}
    sim: {sensors: {noise_rpy_rad: 0.01, noise_rate_radps: 0.05}}
    ars: {eval_episodes: 3}
  # Can the coupled gait take path 2's and path1_lr's right turns at all?
  # Flat from scratch has the same observations as a whole hierarchical
  # policy and no command bottleneck; the expert over the alpha-40 low level
  # (seed 2 of it steers both ways at 0.17-0.20 rad/s) has a right turn by
  # construction. If neither gets past a right turn, the obstacle is the
  # robot's turning, not the hierarchy.
  - name: flat_path2_fc1
    method: flat
    path: paths/path2.yaml
    pmtg: {frequency_coupling: 1}
  - name: flat_path1lr_fc1
    method: flat
    path: paths/path1_lr.yaml
    pmtg: {frequency_coupling: 1}
  - name: expert_path2_a40_fc1
    method: expert
    path: paths/path2.yaml
    init_from: pre_turn03_a40_fc1
    freeze: [low_level]
  # Can the latent method learn a path that turns both ways at all? From
  # scratch on path 2 (a right turn, then a left one): flat from scratch
  # gets through the right turn and stops in the left one (best progress
  # 0.85 and 0.89 in 3 M), as the latent method stops at path1_lr's second
  # turn. Not a transfer: a reference for what one training can learn.
  - name: latent_path2_fc1
    method: latent
    path: paths/path2.yaml
    latent_dim: 4
    pmtg: {frequency_coupling: 1}
  # The same pre-training for 2 M env steps (its first 1 M are the 1 M run's,
  # iteration for iteration): does a seed that learnt no right turn in 1 M
  # learn one with more?
  - name: pre_turn03_a40_fc1_2m
    method: expert
    task: expert_pretrain
    seeds: [1]
    sweep_seeds: [1]
    max_env_steps: 2000000    # BUDGET: expert pre-training
    no_progress_s: 0
    ars: {top_directions: 8}
    expert: {max_turn_rate_radps: 0.3, alpha: 40}
    pmtg: {frequency_coupling: 1}
  # Path 3 (generalisation) over the one low level that steers both ways
  # (seed 2 of pre_turn03_a40_fc1), until the goal.
  - name: expert_path3_a40_fc1
    method: expert
    path: paths/path3.yaml
    init_from: pre_turn03_a40_fc1
    freeze: [low_level]
    seeds: [2]
    sweep_seeds: [2]
    stop_at_goal: true
  # path1_lr (left, then right) over the same both-ways low level, until the goal.
  - name: expert_path1lr_a40_fc1
    method: expert
    path: paths/path1_lr.yaml
    init_from: pre_turn03_a40_fc1
    freeze: [low_level]
    seeds: [2]
    sweep_seeds: [2]
    stop_at_goal: true
  # Twice the budget for flat on path 2, on the seed that got furthest
  # (0.89; its final policy ran out of time at 0.86), until the goal.
  - name: flat_path2_fc1_6m
    method: flat
    path: paths/path2.yaml
    pmtg: {frequency_coupling: 1}
    seeds: [2]
    sweep_seeds: [2]
    max_env_steps: 6000000    # BUDGET
    stop_at_goal: true
  # More directions per update for flat on path 2 (seed 2), until the goal.
  - name: flat_path2_fc1_n16
    method: flat
    path: paths/path2.yaml
    pmtg: {frequency_coupling: 1}
    seeds: [2]
    sweep_seeds: [2]
    ars: {num_directions: 16, top_directions: 8}
    stop_at_goal: true
