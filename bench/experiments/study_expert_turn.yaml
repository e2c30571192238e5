# A tighter left turn for the expert's pre-training (bench/studies/study_expert_turn.md,
# "A path-frame input, beyond the paper"): over the path frame the expert
# reaches path 1's goal on exactly the seeds whose pre-trained low level has
# a steady route there, and seed 1's turns left at most +0.41 1/m, short of
# path 1's 0.46 1/m. Here the quick's pre-training asks for full steering at
# 0.45 rad/s instead of 0.3 (everything else the quick's), on the 5 seeds;
# then the path-frame expert of study_pathframe.yaml over those low levels
# on path 1 (its seed-1 run was trained first, by hand, and moved in here).
# Result: 0 of 5 reach path 1's goal (over the quick's low levels: 3 of 5).
#
# Run from the repository root:   hrl batch bench/experiments/study_expert_turn.yaml
experiment: study_expert_turn
description: the quick's expert pre-training with full steering at 0.45 rad/s, and the path-frame expert over it
seeds: [1, 2, 3, 4, 5]
sweep_seeds: [1]
select: {by: final_eval_return, last_evals: 5}
defaults:
  sim: {preset: v1}   # the physics its results were made with (bench/studies/turning_fidelity.md)
  max_iterations: 0
  checkpoint_every: 5
  pmtg: {frequency_coupling: 1}
  ars:
    version: V2
    num_directions: 8
    top_directions: 8
    step_size: 0.015
    noise_std: 0.03
    eval_episodes: 1
stages:
  - name: expert_pretrain
    method: expert
    task: expert_pretrain
    max_env_steps: 3000000    # BUDGET: the quick's pre-training
    expert: {max_turn_rate_radps: 0.45, alpha: 40}
  - name: expert_path1_pathframe
    method: expert
    path: paths/path1_v1.yaml
    init_from: expert_pretrain
    freeze: [low_level]
    high_level_input: path    # the variant of study_pathframe.yaml
    max_env_steps: 2000000    # BUDGET: path-1 runs (the quick's)
    no_progress_s: 2
    no_progress_m: 0.1
    stop_at_goal: true
    ars: {top_directions: 4}
