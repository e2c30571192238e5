# The smoke scale of `make reproduce-all SCALE=smoke`: every stage of
# bench/experiments/quick.yaml (expert pre-training; flat, expert and latent on
# path 1 with the latent dimension chosen from 2 and 4; transfer to path 2 and
# to path 3) at bench/experiments/smoke.yaml's tiny budget: 2 seeds, 2 ARS
# iterations of N = 2 directions, 1 s episodes. Its numbers mean nothing; it
# checks that the whole pipeline runs, end to end, in minutes.
#
# The first seven stages are smoke.yaml's, field for field (same experiment
# name, same configs), so runs of either file in results/smoke are reused by
# the other; this one adds the path-3 stages smoke.yaml lacks.
#
# Run from the repository root:  hrl batch bench/experiments/smoke_all.yaml
experiment: smoke
description: pipeline check; every stage of quick.yaml (paths 1, 2, 3) at a tiny budget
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
