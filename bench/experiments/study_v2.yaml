# ARS V2 against V2-t (the learning-budget levers; bench/studies/study_v2.md, "ARS V2 against
# V2-t"): the quick's path-1 runs on the sweep seeds with one change, every
# direction in the update (use_top_directions: false, i.e. b = N = 8, V2)
# instead of the top 4 of 8 (V2-t, the quick's). Everything else is the
# quick's: paper's pose input, reward, termination, step 0.015, noise 0.03,
# 2 M env steps, stop at the goal, the expert over the quick's pre-trained
# low levels (one per seed), latent k = 4 (the quick's selection). The V2-t
# side of the comparison is the quick's own runs (results/reference/quick/).
#
# Run from the repository root:   hrl batch bench/experiments/study_v2.yaml
experiment: study_v2
description: the quick's path-1 runs under ARS V2 (all 8 directions) instead of V2-t (top 4), sweep seeds 1 and 2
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
    use_top_directions: false # THE CHANGE: V2, every direction (b = N)
    num_directions: 8
    top_directions: 4
    step_size: 0.015
    noise_std: 0.03
    eval_episodes: 1
stages:
  - name: flat_path1
    method: flat
    path: paths/path1_v1.yaml
  - name: latent_path1
    method: latent
    path: paths/path1_v1.yaml
    latent_dim: 4             # the quick's selection
  - name: expert_path1
    method: expert
    path: paths/path1_v1.yaml
    init_policy: results/reference/quick/expert_pretrain/N8_b8_lr0.015_nu0.03/seed{seed}/policy.json
    freeze: [low_level]
