# The gait's phase offsets (the learning-budget study's "PMTG's initial parameters";
# bench/studies/study_walkgait.md, "The walk gait"): the quick's path-1 runs on the sweep
# seeds with one change, the trajectory generator's leg phase offsets
# [0, 0.25, 0.5, 0.75] (the four-beat walk of the public Minitaur
# environment's trajectory generator) instead of the trot [0, 0.5, 0.5, 0]
# (the quick's). Everything else is the quick's: the paper's pose input,
# reward, termination, ARS (V2-t, N 8, b 4, step 0.015, noise 0.03), 2 M env
# steps, stop at the goal, one frequency for all legs, latent k = 4; the
# expert's low level is pre-trained again under this gait with the quick's
# pre-training (alpha 40, 0.3 rad/s, b = N, 3 M). The trot side of the
# comparison is the quick's own runs (results/reference/quick/).
#
# Run from the repository root:   hrl batch bench/experiments/study_walkgait.yaml
experiment: study_walkgait
description: the quick's path-1 runs with the walk gait's phase offsets instead of the trot's, sweep seeds 1 and 2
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
  pmtg:
    frequency_coupling: 1
    leg_phase_offsets: [0, 0.25, 0.5, 0.75]   # THE CHANGE: walk, not trot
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
    path: paths/path1_v1.yaml
    latent_dim: 4             # the quick's selection
  - name: flat_path1
    method: flat
    path: paths/path1_v1.yaml
  - name: expert_pretrain
    method: expert
    task: expert_pretrain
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
