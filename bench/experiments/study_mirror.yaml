# A mirror-symmetric expert low level ("A fair expert baseline";
# bench/studies/study_mirror.md, "A mirror-symmetric expert low level"). Under every
# pre-training measured, about one seed in five learnt to turn one way only
# (the quick's seed 3 turns right at every steering input); which seed it is
# changes with the setting. The robot is left-right symmetric, so the
# steering low level should be too: with `low_level_mirror: true` it acts as
# the average of its linear map and that map's mirror image (legs swapped,
# roll negated, command negated; control/hierarchical_policy.h), so that +l
# turns right exactly as -l turns left, whatever ARS finds. A declared
# variant, not the paper's (its low level is an unconstrained linear map).
# Everything else is the quick's expert: the same pre-training (coupled gait,
# alpha 40, full steering at 0.3 rad/s, b = N, 3 M env steps), the same high
# level on path 1 (2 M) and on the transfers to paths 2 and 3 (0.5 M), ARS
# step 0.03.
#
# Result (2026-12-22): all 5 low levels steer both ways (the quick's: 4); the
# expert over them reaches path 1's goal on 3 of 5 seeds (quick: 2), path 2's
# on 3 (quick: 2), path 3's on none at 0.5 M and on 1 at 1 M, exactly over
# the low levels with a route there.
#
# Run from the repository root:   hrl batch bench/experiments/study_mirror.yaml
experiment: study_mirror
description: the quick's expert with a mirror-symmetric low level (pre-training, path 1, paths 2 and 3)
seeds: [1, 2, 3, 4, 5]
sweep_seeds: [1]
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
  - name: expert_pretrain
    method: expert
    task: expert_pretrain
    low_level_mirror: true    # the variant
    max_env_steps: 3000000    # BUDGET: the quick's pre-training
    no_progress_s: 0
    stop_at_goal: false
    ars: {top_directions: 8}
    expert: {max_turn_rate_radps: 0.3, alpha: 40}
  - name: expert_path1
    method: expert
    path: paths/path1_v1.yaml
    init_from: expert_pretrain
    freeze: [low_level]
    ars: {step_size: 0.03}
  - name: expert_path2
    max_env_steps: 500000     # BUDGET: transfer runs (the quick's)
    method: expert
    path: paths/path2.yaml
    init_from: expert_pretrain
    freeze: [low_level]
    ars: {step_size: 0.03}
  - name: expert_path3
    max_env_steps: 500000     # BUDGET: transfer runs (the quick's)
    method: expert
    path: paths/path3.yaml
    init_from: expert_pretrain
    freeze: [low_level]
    ars: {step_size: 0.03}
  # Path 3 at twice the transfer budget: at 0.5 M the seeds with a route
  # there come to 0.87-0.93 of it in 22-28 updates.
  - name: expert_path3_1m
    max_env_steps: 1000000    # BUDGET: twice the quick's transfer
    method: expert
    path: paths/path3.yaml
    init_from: expert_pretrain
    freeze: [low_level]
    ars: {step_size: 0.03}
