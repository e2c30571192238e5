# Learning-budget study, part 4 (issue 13): budgets above 1 M env steps on
# path 1, every method, on the sweep seeds. At 0.5 M (quick.yaml) and 1 M
# (study_stall.yaml, study_budget.yaml) no method reached the goal of path 1;
# here each runs 3 M env steps at quick.yaml's settings, so its progress.csv
# also says what 1 M and 2 M would have given (a longer budget continues a run
# exactly). Results: bench/README.md, "Learning budget".
#
# Run from the repository root:   hrl batch bench/experiments/study_long.yaml
experiment: study_long
description: 3 M env steps on path 1 for every method at quick.yaml's settings, sweep seeds
seeds: [1, 2]
sweep_seeds: [1, 2]
select: {by: final_eval_return, last_evals: 5}
defaults:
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
    path: paths/path1.yaml
    grid:
      latent_dim: [4, 2]
  - name: flat_path1
    method: flat
    path: paths/path1.yaml
  # quick.yaml's fair expert: the paper's reward with b = N, 1 M env steps.
  - name: expert_pretrain
    method: expert
    task: expert_pretrain
    max_env_steps: 1000000    # BUDGET: expert pre-training
    no_progress_s: 0
    ars: {top_directions: 8}
  - name: expert_path1
    method: expert
    path: paths/path1.yaml
    init_from: expert_pretrain
    freeze: [low_level]
