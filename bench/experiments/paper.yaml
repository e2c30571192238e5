# The paper's comparison (Jain, Iscen, Caluwaerts 2019, "Hierarchical
# Reinforcement Learning for Quadruped Locomotion", Experiments section):
#
#   path 1, from scratch: flat, expert hierarchical (high level over the
#     pre-trained steering low level), latent hierarchical; each over a small
#     grid of ARS hyper-parameters (and the latent dimension), the best
#     setting picked on 2 sweep seeds and run on 5 seeds;
#   path 2: flat from scratch, expert reusing its pre-trained low level, latent
#     reusing its path-1 low level (frozen); each with its path-1 winner's
#     hyper-parameters, 5 seeds;
#   path 3 (not in the paper): as path 2, a check of generalisation that is
#     never used to choose anything.
#
# Run from the repository root:   hrl batch bench/experiments/paper.yaml
# Plan only:                      hrl batch bench/experiments/paper.yaml --dry-run
# Format: bench/EXPERIMENTS.md.
#
# Budgets (training env steps per run, marked BUDGET): about 88 M env steps
# in all (60 runs; path 3 added 30 M to the 58 M that ran in 2.7 hours at
# ~6,500 env steps per second on the first design's paths, bench/studies/paper.md).
# Path-2 and path-3 runs get twice the path-1 budget (on the first design,
# none of the methods completed path 2 reliably in 1 M steps). The results in
# results/reference/paper/ are of the first design (paths bend_left and
# s_right_left, no path 3). Raising a budget continues the finished runs from their last
# checkpoint (the result is the same as a run with that budget from the
# start); lowering one below what a run already did is refused (use another
# results_dir).
experiment: paper
description: flat vs expert vs latent HRL on path 1, then transfer to path 2
seeds: [1, 2, 3, 4, 5]      # the 5 statistical runs of the figures
sweep_seeds: [1, 2]         # hyper-parameters are compared on these
select: {by: final_eval_return, last_evals: 5}   # mean of the last 5 evaluations
defaults:
  sim: {preset: v1}   # the physics its results were made with (bench/studies/turning_fidelity.md)
  max_iterations: 0           # no iteration limit: the budget is in env steps
  max_env_steps: 1000000      # BUDGET: path-1 runs
  checkpoint_every: 10
  ars:
    version: V2
    num_directions: 8
    top_directions: 4
    step_size: 0.015
    noise_std: 0.03
    eval_episodes: 1
stages:
  # The expert baseline's low level, trained on the steering reward of the
  # paper's appendix; its policies initialise both expert stages.
  - name: expert_pretrain
    method: expert
    task: expert_pretrain
    max_env_steps: 1000000    # BUDGET: expert low-level pre-training
  # ---- path 1: every method from scratch (the expert's high level only) ----
  - name: flat_path1
    method: flat
    path: paths/path1.yaml
    grid:
      ars.num_directions: [8, 16]
  - name: expert_path1
    method: expert
    path: paths/path1.yaml
    init_from: expert_pretrain
    freeze: [low_level]
    grid:
      ars.num_directions: [8, 16]
  - name: latent_path1
    method: latent
    path: paths/path1.yaml
    grid:
      ars.num_directions: [8, 16]
      latent_dim: [2, 4]
  # ---- path 2: transfer of the low levels; path-1 hyper-parameters ----
  - name: flat_path2
    method: flat
    path: paths/path2.yaml
    max_env_steps: 2000000    # BUDGET: path-2 runs
    inherit_from: flat_path1
    inherit: [ars.num_directions, ars.top_directions]
  - name: expert_path2
    method: expert
    path: paths/path2.yaml
    max_env_steps: 2000000    # BUDGET: path-2 runs
    init_from: expert_pretrain
    freeze: [low_level]
    inherit_from: expert_path1
    inherit: [ars.num_directions, ars.top_directions]
  - name: latent_path2
    method: latent
    path: paths/path2.yaml
    max_env_steps: 2000000    # BUDGET: path-2 runs
    init_from: latent_path1
    freeze: [low_level]
    inherit: [latent_dim, low_level_bias, ars.num_directions, ars.top_directions]
  # ---- path 3: generalisation only (never used to choose anything) ----
  - name: flat_path3
    method: flat
    path: paths/path3.yaml
    max_env_steps: 2000000    # BUDGET: path-3 runs
    inherit_from: flat_path1
    inherit: [ars.num_directions, ars.top_directions]
  - name: expert_path3
    method: expert
    path: paths/path3.yaml
    max_env_steps: 2000000    # BUDGET: path-3 runs
    init_from: expert_pretrain
    freeze: [low_level]
    inherit_from: expert_path1
    inherit: [ars.num_directions, ars.top_directions]
  - name: latent_path3
    method: latent
    path: paths/path3.yaml
    max_env_steps: 2000000    # BUDGET: path-3 runs
    init_from: latent_path1
    freeze: [low_level]
    inherit: [latent_dim, low_level_bias, ars.num_directions, ars.top_directions]
