# A path 1 the paper's high level can learn (bench/studies/study_l75.md, "A
# path 1 the paper's high level can learn"): the three methods on the
# candidate paths/path1_l75.yaml (75 degrees left, then a right turn of 65
# that cannot be skipped) at the quick's settings and path-1 budget, on the
# sweep seeds 1 and 2, and the latent low levels under a new high level on
# paths 2 and 3, as the quick's transfers.
#
# Why: over an ideal steering low level the paper's high level (linear in
# x, y, cos yaw, sin yaw) needs 3.5-4.3 M env steps on paths/path1_v1.yaml (90
# degrees left first) and 0.67 M on path1_l75 (`hrl path unicycle`), 0.37 M
# and 0.29 M on paths 2 and 3; and paths/path1_v1.yaml's right bend can be
# skipped, so its latent low levels learnt no right turn, which paths 2 and
# 3 need.
#
# The expert runs start from the quick's pre-trained low levels (committed:
# results/reference/quick/expert_pretrain/), one stage per seed, since a
# hand-written init_policy is one file for all of a stage's seeds. Seeds 3-5
# of every method on path1_l75 were added after the first ten runs; the
# transfers stay on seeds 1 and 2.
#
# Run from the repository root:   hrl batch bench/experiments/study_l75.yaml
experiment: study_l75
description: flat, expert, latent on the candidate path 1 (75 left, 65 right), sweep seeds 1 and 2; latent transfers to paths 2 and 3
seeds: [1, 2]
sweep_seeds: [1, 2]
select: {by: final_eval_return, last_evals: 5}
defaults:
  sim: {preset: v1}   # the physics its results were made with (bench/studies/turning_fidelity.md)
  max_iterations: 0
  max_env_steps: 2000000      # BUDGET: path-1 runs (the quick's)
  checkpoint_every: 5
  no_progress_s: 2
  no_progress_m: 0.1
  stop_at_goal: true
  pmtg: {frequency_coupling: 1}
  ars:
    version: V2
    num_directions: 8
    top_directions: 4
    step_size: 0.015
    noise_std: 0.03
    eval_episodes: 1
stages:
  - name: latent_l75
    seeds: [1, 2, 3, 4, 5]
    method: latent
    path: paths/path1_l75.yaml
    latent_dim: 4
    stop_at_goal: false       # its low level is reused: train to the budget
  - name: latent_l75_path2
    seeds: [1, 2]             # the transfers of the sweep seeds only
    max_env_steps: 500000     # BUDGET: transfer runs
    method: latent
    path: paths/path2.yaml
    init_from: latent_l75
    freeze: [low_level]
    inherit: [latent_dim, low_level_bias]
  - name: latent_l75_path3
    seeds: [1, 2]             # the transfers of the sweep seeds only
    max_env_steps: 500000     # BUDGET: transfer runs
    method: latent
    path: paths/path3.yaml
    init_from: latent_l75
    freeze: [low_level]
    inherit: [latent_dim, low_level_bias]
  - name: flat_l75
    seeds: [1, 2, 3, 4, 5]
    method: flat
    path: paths/path1_l75.yaml
  - name: expert_l75_seed1
    seeds: [1]
    sweep_seeds: [1]
    method: expert
    path: paths/path1_l75.yaml
    init_policy: results/reference/quick/expert_pretrain/N8_b8_lr0.015_nu0.03/seed1/policy.json
    freeze: [low_level]
  - name: expert_l75_seed2
    seeds: [2]
    sweep_seeds: [2]
    method: expert
    path: paths/path1_l75.yaml
    init_policy: results/reference/quick/expert_pretrain/N8_b8_lr0.015_nu0.03/seed2/policy.json
    freeze: [low_level]
  - name: expert_l75_seed3
    seeds: [3]
    sweep_seeds: [3]
    method: expert
    path: paths/path1_l75.yaml
    init_policy: results/reference/quick/expert_pretrain/N8_b8_lr0.015_nu0.03/seed3/policy.json
    freeze: [low_level]
  - name: expert_l75_seed4
    seeds: [4]
    sweep_seeds: [4]
    method: expert
    path: paths/path1_l75.yaml
    init_policy: results/reference/quick/expert_pretrain/N8_b8_lr0.015_nu0.03/seed4/policy.json
    freeze: [low_level]
  - name: expert_l75_seed5
    seeds: [5]
    sweep_seeds: [5]
    method: expert
    path: paths/path1_l75.yaml
    init_policy: results/reference/quick/expert_pretrain/N8_b8_lr0.015_nu0.03/seed5/policy.json
    freeze: [low_level]
