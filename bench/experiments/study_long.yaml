# Learning-budget study, part 4: budgets above 1 M env steps on
# path 1, every method, on the sweep seeds. At 0.5 M (quick.yaml) and 1 M
# (study_stall.yaml, study_budget.yaml) no method reached the goal of path 1;
# here each runs 3 M env steps at quick.yaml's settings, so its progress.csv
# also says what 1 M and 2 M would have given (a longer budget continues a run
# exactly). Results: bench/studies/study_long.md, "Learning budget".
#
# Run from the repository root:   hrl batch bench/experiments/study_long.yaml
experiment: study_long
description: 3 M env steps on path 1 for every method at quick.yaml's settings, sweep seeds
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
  # The paper's best latent dimension first, then k = 2 (better at 0.5 M in
  # quick.yaml); the selection compares them at 3 M.
  - name: latent_path1
    method: latent
    path: paths/path1_v1.yaml
    grid:
      latent_dim: [4, 2]
  - name: flat_path1
    method: flat
    path: paths/path1_v1.yaml
  # quick.yaml's fair expert: the paper's reward with b = N, 1 M env steps.
  - name: expert_pretrain
    method: expert
    task: expert_pretrain
    max_env_steps: 1000000    # BUDGET: expert pre-training
    no_progress_s: 0
    ars: {top_directions: 8}
  - name: expert_path1
    method: expert
    path: paths/path1_v1.yaml
    init_from: expert_pretrain
    freeze: [low_level]
  # Transfer (the paper's claim 2), 1 M env steps per run: flat from scratch;
  # expert and latent with their low levels frozen (latent: the 3 M path-1
  # low level of the selected latent dimension). Path 3 is never used to
  # choose anything.
  - name: flat_path2
    max_env_steps: 1000000    # BUDGET: transfer runs
    method: flat
    path: paths/path2.yaml
  - name: expert_path2
    max_env_steps: 1000000    # BUDGET: transfer runs
    method: expert
    path: paths/path2.yaml
    init_from: expert_pretrain
    freeze: [low_level]
  - name: latent_path2
    max_env_steps: 1000000    # BUDGET: transfer runs
    method: latent
    path: paths/path2.yaml
    init_from: latent_path1
    freeze: [low_level]
    inherit: [latent_dim, low_level_bias]
  - name: flat_path3
    max_env_steps: 1000000    # BUDGET: transfer runs
    method: flat
    path: paths/path3.yaml
  - name: expert_path3
    max_env_steps: 1000000    # BUDGET: transfer runs
    method: expert
    path: paths/path3.yaml
    init_from: expert_pretrain
    freeze: [low_level]
  - name: latent_path3
    max_env_steps: 1000000    # BUDGET: transfer runs
    method: latent
    path: paths/path3.yaml
    init_from: latent_path1
    freeze: [low_level]
    inherit: [latent_dim, low_level_bias]
  # The expert over a sharper-turning low level (study_expert.yaml's
  # pre_allb_turn03: full steering at 0.3 rad/s instead of 0.6, b = N, 1 M
  # env steps; it turns left at 0.09-0.12 rad/s at input -0.5 and does not
  # fall at -1 on seed 1), 3 M env steps on path 1.
  - name: pre_allb_turn03
    method: expert
    task: expert_pretrain
    max_env_steps: 1000000    # BUDGET: expert pre-training
    no_progress_s: 0
    ars: {top_directions: 8}
    expert: {max_turn_rate_radps: 0.3}
  - name: expert_turn03_path1
    method: expert
    path: paths/path1_v1.yaml
    init_from: pre_allb_turn03
    freeze: [low_level]
