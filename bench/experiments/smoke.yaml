# A tiny version of bench/experiments/paper.yaml, with the same stages and dependencies:
# 2 seeds, 2 ARS iterations of N = 2 directions, 1 s episodes. It checks
# that the whole pipeline runs (tests and CI); its numbers mean nothing.
# Run from the repository root:  hrl batch bench/experiments/smoke.yaml
experiment: smoke
description: pipeline check; every stage of paper.yaml at a tiny budget
seeds: [1, 2]
sweep_seeds: [1]
select: {by: final_eval_return}
defaults:
  sim: {preset: v1}   # the physics its results were made with (bench/studies/turning_fidelity.md)
  episode_time_limit_s: 1
  max_iterations: 2
  checkpoint_every: 1
  ars: {num_directions: 2, top_directions: 1, eval_episodes: 1}
  expert: {episode_steps: 167}   # 1 s at 6 ms
stages:
  - name: expert_pretrain
    method: expert
    task: expert_pretrain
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
