# The levers of the learning-budget study that were measured only in
# part (bench/LEVERS.md, last section; bench/studies/study_rest.md, "The levers measured
# last"): the quick's path-1 runs on the sweep seeds, each stage with one
# change. Everything else is the quick's: the paper's pose input, reward and
# termination, ARS V2-t (N 8, b 4, step 0.015, noise 0.03), 2 M env steps,
# stop at the goal, one frequency for all legs, latent k = 4, the expert over
# the quick's pre-trained low levels (one per seed). The baseline of every
# comparison is the quick's own runs on seeds 1 and 2
# (results/reference/quick/).
#
#   *_t15        training episodes of 15 s instead of the path's 20 s; the
#                evaluation episodes (the learning curve, the goal) keep 20 s
#   *_np0        no early end for an episode without progress (the paper's
#                rule; the quick ends one after 2 s without 0.1 m)
#   expert_*     the expert's high level on the robot: N 16 and b 8; step
#                0.03; noise 0.015
#   *_wh02       the TG's walking height 0.2 instead of 0.3 (a taller stance)
#   *_int07      the TG's default intensity 0.7 instead of 0.5 (range 0-1.5)
#
# The PMTG changes are run for flat and latent only: the expert's low level
# would need its pre-training again under the new TG (3 M per seed), which is
# worth its time only if flat or latent gain.
#
# Run from the repository root:   hrl batch bench/experiments/study_rest.yaml
experiment: study_rest
description: the quick's path-1 runs with one change each (shorter episodes, no-progress rule off, expert N/b/step/noise, walking height, intensity), sweep seeds 1 and 2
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
  - name: flat_path1_t15
    method: flat
    path: paths/path1_v1.yaml
    episode_time_limit_s: 15  # THE CHANGE
    eval_time_limit_s: 20
  - name: latent_path1_t15
    method: latent
    path: paths/path1_v1.yaml
    latent_dim: 4
    episode_time_limit_s: 15  # THE CHANGE
    eval_time_limit_s: 20
  - name: expert_path1_t15
    method: expert
    path: paths/path1_v1.yaml
    init_policy: results/reference/quick/expert_pretrain/N8_b8_lr0.015_nu0.03/seed{seed}/policy.json
    freeze: [low_level]
    episode_time_limit_s: 15  # THE CHANGE
    eval_time_limit_s: 20
  - name: flat_path1_np0
    method: flat
    path: paths/path1_v1.yaml
    no_progress_s: 0          # THE CHANGE
  - name: expert_path1_np0
    method: expert
    path: paths/path1_v1.yaml
    init_policy: results/reference/quick/expert_pretrain/N8_b8_lr0.015_nu0.03/seed{seed}/policy.json
    freeze: [low_level]
    no_progress_s: 0          # THE CHANGE
  - name: expert_path1_n16b8
    method: expert
    seeds: [1, 2, 3, 4, 5]    # seed 2 reached the goal (2026-12-18): all five
    path: paths/path1_v1.yaml
    init_policy: results/reference/quick/expert_pretrain/N8_b8_lr0.015_nu0.03/seed{seed}/policy.json
    freeze: [low_level]
    ars: {num_directions: 16, top_directions: 8}   # THE CHANGE
  - name: expert_path1_step03
    method: expert
    seeds: [1, 2, 3, 4, 5]    # seed 2 reached the goal (2026-12-18): all five
    path: paths/path1_v1.yaml
    init_policy: results/reference/quick/expert_pretrain/N8_b8_lr0.015_nu0.03/seed{seed}/policy.json
    freeze: [low_level]
    ars: {step_size: 0.03}    # THE CHANGE
  - name: expert_path1_noise015
    method: expert
    path: paths/path1_v1.yaml
    init_policy: results/reference/quick/expert_pretrain/N8_b8_lr0.015_nu0.03/seed{seed}/policy.json
    freeze: [low_level]
    ars: {noise_std: 0.015}   # THE CHANGE
  - name: flat_path1_wh02
    method: flat
    path: paths/path1_v1.yaml
    pmtg: {walking_height: 0.2}   # THE CHANGE
  - name: latent_path1_wh02
    method: latent
    path: paths/path1_v1.yaml
    latent_dim: 4
    pmtg: {walking_height: 0.2}   # THE CHANGE
  - name: flat_path1_int07
    method: flat
    path: paths/path1_v1.yaml
    pmtg: {intensity: {default: 0.7}}   # THE CHANGE
  - name: latent_path1_int07
    method: latent
    path: paths/path1_v1.yaml
    latent_dim: 4
    pmtg: {intensity: {default: 0.7}}   # THE CHANGE
