# The quick experiment (issue 13; the quick scale of `make reproduce-all`):
# the paper's comparison at one setting per method, 5 seeds, with path 3 as a
# check of generalisation. Hyper-parameters come from the learning-budget
# study (bench/README.md, "Learning budget"); the full sweeps stay in
# bench/experiments/paper.yaml.
#
#   expert_pretrain            the expert's steering low level (5 seeds)
#   {flat,expert,latent}_path1 every method on path 1 (expert: high level over
#                              the frozen pre-trained low level); the latent
#                              dimension chosen on sweep seeds 1, 2 from 2, 4
#   {flat,expert,latent}_path2 transfer: flat from scratch, expert and latent
#                              with their path-1 low levels frozen
#   {flat,expert,latent}_path3 the same on path 3 (never used to choose)
#
# 52 runs, 52 M env steps: about 1.9 h on 2 cores at the ~4,000 env steps/s
# per core of the machine bench/README.md's training table was measured on;
# about 9.5 h on a machine 5 times slower (the one of 2026-12-16,
# bench/README.md). PROVISIONAL: the study has only measured the no-progress
# rule and the expert's steering weight so far; N, b, step size, noise and
# the evaluation episodes are still paper.yaml's.
#
# Run from the repository root:   hrl batch bench/experiments/quick.yaml
experiment: quick
description: flat vs expert vs latent on path 1, transfer to paths 2 and 3, 5 seeds, one setting each
seeds: [1, 2, 3, 4, 5]
sweep_seeds: [1, 2]
select: {by: final_eval_return, last_evals: 5}
defaults:
  max_iterations: 0
  max_env_steps: 1000000      # BUDGET: every run
  checkpoint_every: 5
  no_progress_s: 2            # the study: fewer steps per update, same goal criterion
  no_progress_m: 0.1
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
    no_progress_s: 0          # no path: the rule does not apply
    expert: {alpha: 40}
  - name: flat_path1
    method: flat
    path: paths/path1.yaml
  - name: expert_path1
    method: expert
    path: paths/path1.yaml
    init_from: expert_pretrain
    freeze: [low_level]
  - name: latent_path1
    method: latent
    path: paths/path1.yaml
    grid:
      latent_dim: [2, 4]
  - name: flat_path2
    method: flat
    path: paths/path2.yaml
  - name: expert_path2
    method: expert
    path: paths/path2.yaml
    init_from: expert_pretrain
    freeze: [low_level]
  - name: latent_path2
    method: latent
    path: paths/path2.yaml
    init_from: latent_path1
    freeze: [low_level]
    inherit: [latent_dim, low_level_bias]
  - name: flat_path3
    method: flat
    path: paths/path3.yaml
  - name: expert_path3
    method: expert
    path: paths/path3.yaml
    init_from: expert_pretrain
    freeze: [low_level]
  - name: latent_path3
    method: latent
    path: paths/path3.yaml
    init_from: latent_path1
    freeze: [low_level]
    inherit: [latent_dim, low_level_bias]
