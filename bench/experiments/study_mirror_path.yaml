# Path 1 mirrored (paths/path1_mirror.yaml: 90 degrees right, then 50 left),
# a probe of the simulated robot's left-right symmetry
# (bench/studies/study_mirror_path.md). Flat and the
# latent method (k 4) at the quick's settings on sweep seeds 1 and 2, against
# the quick's own runs on path 1. Over a symmetric robot they would learn it
# as they learn path 1, and the latent low levels would turn right only
# where path 1's turn left only.
#
# Run from the repository root:   hrl batch bench/experiments/study_mirror_path.yaml
experiment: study_mirror_path
description: flat and latent k 4 on path 1 mirrored, the quick's settings, seeds 1 and 2
seeds: [1, 2]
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
  - name: latent_path1_mirror
    method: latent
    latent_dim: 4
    path: paths/path1_mirror.yaml
    stop_at_goal: false       # as the quick's latent_path1: its low level is swept
  - name: flat_path1_mirror
    method: flat
    path: paths/path1_mirror.yaml
