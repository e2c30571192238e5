# The quick experiment (issue 13; the quick scale of `make reproduce-all`):
# the paper's comparison at one setting per method, 5 seeds, with path 3 as a
# check of generalisation. Hyper-parameters come from the learning-budget
# study (bench/README.md, "Learning budget"); the full sweeps stay in
# bench/experiments/paper.yaml.
#
#   expert_pretrain            the expert's steering low level (5 seeds)
#   {flat,expert,latent}_path1 every method on path 1 (expert: high level over
#                              the frozen pre-trained low level); the latent
#                              dimension chosen on sweep seeds 1, 2 from 2, 4
#   {flat,expert,latent}_path2 transfer: flat from scratch, expert and latent
#                              with their path-1 low levels frozen
#   {flat,expert,latent}_path3 the same on path 3 (never used to choose)
#
# 52 runs, 19.5 M env steps: 1 M per expert pre-training, 0.5 M per path-1
# run, 0.2 M per transfer run. Within the issue's 2.5 hours on the AMD EPYC
# of 2026-12-17 (5,000-6,000 training env steps/s on 2 threads: 69 minutes
# measured, with builds sharing the cores part of the time), not on the slowest 2-core machine this suite has run on (an Intel
# Xeon at 2.0 GHz, 1,500-2,000 env steps/s: 2.7-3.6 h). 0.5 M per path-1 run is half
# of what the study found not enough: at 1 M env steps no latent setting
# reached the goal of the new path 1 on either sweep seed, so at this scale
# the claims are expected to fail; bench/experiments/paper.yaml has the
# budgets of a cluster. Hyper-parameters: the study's best (N 8, b 4, step
# 0.015, noise 0.03, V2-t, the no-progress rule at 2 s); the expert's low
# level on the paper's reward with b = N (bench/README.md, "A fair expert
# baseline").
#
# Run from the repository root:   hrl batch bench/experiments/quick.yaml
experiment: quick
description: flat vs expert vs latent on path 1, transfer to paths 2 and 3, 5 seeds, one setting each
seeds: [1, 2, 3, 4, 5]
sweep_seeds: [1, 2]
select: {by: final_eval_return, last_evals: 5}
defaults:
  max_iterations: 0
  max_env_steps: 500000       # BUDGET: path-1 runs
  checkpoint_every: 5
  no_progress_s: 2            # the study: fewer steps per update, same goal criterion
  no_progress_m: 0.1
  ars:
    version: V2
    num_directions: 8
    top_directions: 4
    step_size: 0.015
    noise_std: 0.03
    eval_episodes: 1
stages:
  - name: expert_pretrain
    method: expert
    task: expert_pretrain
    max_env_steps: 1000000    # BUDGET: expert pre-training
    no_progress_s: 0          # no path: the rule does not apply
    # The paper's reward (alpha 80, one command per episode) with every
    # direction in the update (b = N): the top-b rule ranks directions by how
    # easy their episode's command is, and under it one of two seeds learnt
    # no left turn; with b = N both sweep seeds steer both ways
    # (bench/README.md, "A fair expert baseline").
    ars: {top_directions: 8}
  - name: flat_path1
    method: flat
    path: paths/path1.yaml
  - name: expert_path1
    method: expert
    path: paths/path1.yaml
    init_from: expert_pretrain
    freeze: [low_level]
  - name: latent_path1
    method: latent
    path: paths/path1.yaml
    grid:
      latent_dim: [2, 4]
  - name: flat_path2
    max_env_steps: 200000     # BUDGET: transfer runs
    method: flat
    path: paths/path2.yaml
  - name: expert_path2
    max_env_steps: 200000     # BUDGET: transfer runs
    method: expert
    path: paths/path2.yaml
    init_from: expert_pretrain
    freeze: [low_level]
  - name: latent_path2
    max_env_steps: 200000     # BUDGET: transfer runs
    method: latent
    path: paths/path2.yaml
    init_from: latent_path1
    freeze: [low_level]
    inherit: [latent_dim, low_level_bias]
  - name: flat_path3
    max_env_steps: 200000     # BUDGET: transfer runs
    method: flat
    path: paths/path3.yaml
  - name: expert_path3
    max_env_steps: 200000     # BUDGET: transfer runs
    method: expert
    path: paths/path3.yaml
    init_from: expert_pretrain
    freeze: [low_level]
  - name: latent_path3
    max_env_steps: 200000     # BUDGET: transfer runs
    method: latent
    path: paths/path3.yaml
    init_from: latent_path1
    freeze: [low_level]
    inherit: [latent_dim, low_level_bias]
