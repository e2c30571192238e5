# The quick experiment (the quick scale of `make reproduce-all`): the paper's
# comparison at one setting per method, 5 seeds, path 3 as a check of
# generalisation, on the project's current defaults: the trajectory
# generator as the paper's authors published it (tg_simple: 4 decoupled
# integrators, 1 intensity, 2 walking heights, a modulated swing/stance
# ratio, the 3 Hz action filter; control/pmtg.h) and path 1 whose tautest
# curve turns both ways (paths/path1.yaml: 52 degrees left, 30 right), and
# the default physics (no friction cone, as the public environment).
# Results (2026-12-23, 1 h 34 min of training on 2 cores):
# results/reference/quick_v2/; verdict in bench/studies/quick.md, "The quick on the
# published TG".
#
#   expert_pretrain            the expert's steering low level (5 seeds)
#   {flat,expert,latent}_path1 every method on path 1 (expert: high level over
#                              the frozen pre-trained low level; the latent
#                              dimension chosen on sweep seeds 1, 2 from 2, 4)
#   {flat,expert,latent}_path2 transfer: flat from scratch, expert and latent
#                              with their path-1 low levels frozen
#   {flat,expert,latent}_path3 the same on path 3 (never used to choose)
#
# Planned on 2026-12-23 for at most 3 hours on a 2-core machine (the earlier
# quick, bench/experiments/quick_v1.yaml, needed up to 64 M env steps):
# 1.5 M env steps per pre-training and per path-1 run, 0.5 M per transfer;
# the ARS settings, the latent grid, the expert's reward and the rules
# (no-progress, stop_at_goal where nothing reuses the policy) are quick_v1's.
# 47 runs, at most 48 M env steps (stop_at_goal makes it less).
#
# Run from the repository root:   hrl batch bench/experiments/quick.yaml
experiment: quick
description: flat vs expert vs latent on path 1, transfer to paths 2 and 3, 5 seeds, one setting each, tg_simple
seeds: [1, 2, 3, 4, 5]
sweep_seeds: [1, 2]
select: {by: final_eval_return, last_evals: 5}
defaults:
  max_iterations: 0
  max_env_steps: 1500000      # BUDGET: path-1 runs
  checkpoint_every: 5
  no_progress_s: 2
  no_progress_m: 0.1
  stop_at_goal: true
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
    max_env_steps: 1500000    # BUDGET: expert pre-training
    no_progress_s: 0          # no path: the rule does not apply
    stop_at_goal: false       # no path, no goal
    ars: {top_directions: 8}
    expert: {max_turn_rate_radps: 0.3, alpha: 40}
  - name: flat_path1
    method: flat
    path: paths/path1.yaml
  - name: expert_path1
    method: expert
    path: paths/path1.yaml
    init_from: expert_pretrain
    freeze: [low_level]
    ars: {step_size: 0.03}
  - name: latent_path1
    method: latent
    path: paths/path1.yaml
    stop_at_goal: false       # its low level is reused: train to the budget
    grid:
      latent_dim: [2, 4]      # chosen on sweep seeds 1, 2 by `select`
  - name: flat_path2
    max_env_steps: 500000     # BUDGET: transfer runs
    method: flat
    path: paths/path2.yaml
  - name: expert_path2
    max_env_steps: 500000
    method: expert
    path: paths/path2.yaml
    init_from: expert_pretrain
    freeze: [low_level]
    ars: {step_size: 0.03}
  - name: latent_path2
    max_env_steps: 500000
    method: latent
    path: paths/path2.yaml
    init_from: latent_path1
    freeze: [low_level]
    inherit: [latent_dim, low_level_bias]
  - name: flat_path3
    max_env_steps: 500000
    method: flat
    path: paths/path3.yaml
  - name: expert_path3
    max_env_steps: 500000
    method: expert
    path: paths/path3.yaml
    init_from: expert_pretrain
    freeze: [low_level]
    ars: {step_size: 0.03}
  - name: latent_path3
    max_env_steps: 500000
    method: latent
    path: paths/path3.yaml
    init_from: latent_path1
    freeze: [low_level]
    inherit: [latent_dim, low_level_bias]
