# Learning-budget study, part 1: does ending an episode that has
# made no progress for a while (no_progress_s) buy more ARS updates per env
# step without changing what is learned? One lever at a time, on the sweep
# seeds only, new path 1, each method at bench/experiments/paper.yaml's
# hyper-parameters. Results: bench/studies/study_stall.md, "Learning budget".
#
# Run from the repository root:   hrl batch bench/experiments/study_stall.yaml
experiment: study_stall
description: no-progress termination on and off, path 1, sweep seeds
seeds: [1, 2]
sweep_seeds: [1, 2]
select: {by: final_eval_return, last_evals: 5}
defaults:
  pmtg: {generator: per_leg}  # the TG these results used (the default before tg_simple)
  sim: {preset: v1}   # the physics its results were made with (bench/studies/turning_fidelity.md)
  max_iterations: 0
  max_env_steps: 1000000     # BUDGET (part 1 ran to 600000; raised to 1 M, its runs continued)
  checkpoint_every: 10
  ars:
    version: V2
    num_directions: 8
    top_directions: 4
    step_size: 0.015
    noise_std: 0.03
    eval_episodes: 1
stages:
  - name: latent_path1
    method: latent
    latent_dim: 4
    path: paths/path1_v1.yaml
    grid:
      no_progress_s: [2, 0]
  # The expert's low level with the steering term weighted twice as much as
  # in paper.yaml (alpha 40 against 80): at 80, the seed-2 low level of
  # bench/figures.yaml (1 M steps) turns right for every input (bench/studies/study_expert.md).
  - name: expert_pretrain
    method: expert
    task: expert_pretrain
    max_env_steps: 1000000    # BUDGET: as paper.yaml
    expert: {alpha: 40}
  - name: flat_path1
    method: flat
    path: paths/path1_v1.yaml
    grid:
      no_progress_s: [0, 2]
  - name: expert_path1
    method: expert
    path: paths/path1_v1.yaml
    init_from: expert_pretrain
    freeze: [low_level]
    grid:
      no_progress_s: [0, 2]
