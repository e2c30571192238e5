# The candidate path 1 that forces a right turn (paths/path1_l75.yaml: 75
# degrees left, then 65 right that the region does not absorb) under the
# path-frame high-level input (bench/studies/study_l75_pathframe.md, "A path-frame
# input, beyond the paper"). Everything else is study_pathframe.yaml's: the
# quick's reward, termination, ARS settings, budgets and the expert's
# pre-trained low levels (one per seed through {seed}), 5 seeds.
#
# Why: over the paper's pose input (study_l75.yaml) flat and latent reached
# path1_l75's goal on 0 of 5 seeds, leaving on the outside of the right turn
# where it starts, and 4 of the 5 latent low levels still turned only left.
# Over the path frame the turn back is a feedback on the offset and the
# heading error, which a linear high level can express wherever the path
# heads. So this asks whether a path 1 that forces the right turn, under
# that input, gives latent low levels that turn both ways, and whether they
# then transfer to paths 2 and 3. Flat's and expert's transfers do not
# depend on path 1: they are study_pathframe.yaml's.
#
# Stages in the order they run: latent on path1_l75 and its transfers first
# (claim 2), then flat and expert on path1_l75 (claim 1). Run so far: only
# latent_l75 (2026-12-18). Its five low levels turn only left, so the route
# test decides the transfers before they run, and a path 1 on which latent
# reaches no goal cannot carry claim 1: the batch was stopped there
# (results/reference/study_l75_pathframe/; `hrl batch` of this file resumes).
#
# Run from the repository root:   hrl batch bench/experiments/study_l75_pathframe.yaml
experiment: study_l75_pathframe
description: flat, expert, latent on path1_l75 with a path-frame high-level input (a variant beyond the paper), 5 seeds; latent transfers to paths 2 and 3
seeds: [1, 2, 3, 4, 5]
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
  high_level_input: path      # the variant of study_pathframe.yaml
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
    method: latent
    path: paths/path1_l75.yaml
    latent_dim: 4             # the quick's selection
    stop_at_goal: false       # its low level is reused: train to the budget
  - name: latent_l75_path2
    max_env_steps: 500000     # BUDGET: transfer runs
    method: latent
    path: paths/path2.yaml
    init_from: latent_l75
    freeze: [low_level]
    inherit: [latent_dim, low_level_bias]
  - name: latent_l75_path3
    max_env_steps: 500000     # BUDGET: transfer runs
    method: latent
    path: paths/path3.yaml
    init_from: latent_l75
    freeze: [low_level]
    inherit: [latent_dim, low_level_bias]
  - name: flat_l75
    method: flat
    path: paths/path1_l75.yaml
  - name: expert_l75
    method: expert
    path: paths/path1_l75.yaml
    init_policy: results/reference/quick/expert_pretrain/N8_b8_lr0.015_nu0.03/seed{seed}/policy.json
    freeze: [low_level]
