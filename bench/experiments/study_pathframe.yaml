# A path-frame high-level input (bench/studies/study_pathframe.md, "A path-frame
# input, beyond the paper"): the quick's comparison with one change, declared
# as a variant and not the paper's: every method's o_h (the high level's
# input; flat: its first four inputs) is the robot's pose in the path's frame
# (lateral offset, arc length, cos and sin of the heading error) instead of
# the world pose (x, y, cos yaw, sin yaw). Everything else is the quick's:
# paths, reward, termination, ARS settings, budgets, the expert's pre-trained
# low levels (results/reference/quick/expert_pretrain/, one per seed through
# init_policy's {seed}), 5 seeds.
#
# Why: over an ideal steering low level the paper's high level needs 4.3 M
# env steps on path 1 and the path-frame one 0.52 M (`hrl path unicycle
# --input path`; bench/path_grid.sh). A linear map of the path frame is a
# feedback on the offset and the heading error plus a schedule along the
# path; a linear map of the world pose can be one only while the path heads
# roughly one way. So this asks whether path 1's failure of the expert (0/5
# at 2 M and 4 M in the quick) is the input's.
#
# Stages in the order they run: the path-1 runs of expert, flat and latent,
# then the transfers to path 3 and path 2 (the latent one over its own
# path-1 low level, frozen).
#
# Run from the repository root:   hrl batch bench/experiments/study_pathframe.yaml
experiment: study_pathframe
description: the quick's comparison with a path-frame high-level input (a variant beyond the paper), 5 seeds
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
  high_level_input: path      # THE CHANGE: the pose in the path's frame
  pmtg: {frequency_coupling: 1}
  ars:
    version: V2
    num_directions: 8
    top_directions: 4
    step_size: 0.015
    noise_std: 0.03
    eval_episodes: 1
stages:
  - name: expert_path1
    method: expert
    path: paths/path1_v1.yaml
    init_policy: results/reference/quick/expert_pretrain/N8_b8_lr0.015_nu0.03/seed{seed}/policy.json
    freeze: [low_level]
  - name: flat_path1
    method: flat
    path: paths/path1_v1.yaml
  - name: latent_path1
    method: latent
    path: paths/path1_v1.yaml
    latent_dim: 4             # the quick's selection
    stop_at_goal: false       # its low level is reused: train to the budget
  - name: expert_path3
    max_env_steps: 500000     # BUDGET: transfer runs
    method: expert
    path: paths/path3.yaml
    init_policy: results/reference/quick/expert_pretrain/N8_b8_lr0.015_nu0.03/seed{seed}/policy.json
    freeze: [low_level]
  - name: latent_path3
    max_env_steps: 500000     # BUDGET: transfer runs
    method: latent
    path: paths/path3.yaml
    init_from: latent_path1
    freeze: [low_level]
    inherit: [latent_dim, low_level_bias]
  - name: flat_path3
    max_env_steps: 500000     # BUDGET: transfer runs
    method: flat
    path: paths/path3.yaml
  - name: expert_path2
    max_env_steps: 500000     # BUDGET: transfer runs
    method: expert
    path: paths/path2.yaml
    init_policy: results/reference/quick/expert_pretrain/N8_b8_lr0.015_nu0.03/seed{seed}/policy.json
    freeze: [low_level]
  - name: latent_path2
    max_env_steps: 500000     # BUDGET: transfer runs
    method: latent
    path: paths/path2.yaml
    init_from: latent_path1
    freeze: [low_level]
    inherit: [latent_dim, low_level_bias]
  - name: flat_path2
    max_env_steps: 500000     # BUDGET: transfer runs
    method: flat
    path: paths/path2.yaml
