# Trained policies for the analysis figures (latent-space sweeps, rollout and
# timeline figures, the expert's steering figure, renders), at bench/experiments/paper.yaml's
# budgets and its selected settings, so that the figures can be drawn on a
# machine that never ran the 2.5-hour paper experiment. Their final
# policy.json files are committed under results/reference/figures/.
#
#   latent_path1     k = 4, N = 16 (paper.yaml's selection), 5 seeds: the
#                    latent-space sweep over the seeds of a stage (claim 3)
#   latent2_path1    k = 2, N = 16, 3 seeds: the whole 2-D latent square
#   expert_pretrain  the expert's steering low level, 2 seeds
#   latent_path2     path 2 under latent_path1's frozen low level, 2 seeds at
#                    half paper.yaml's path-2 budget: both paths with one
#                    shared low level
#
# Run from the repository root:  hrl batch bench/experiments/figures.yaml   (about 12 M env steps)
experiment: figures
description: trained policies for the analysis figures
seeds: [1, 2, 3, 4, 5]
defaults:
  pmtg: {generator: per_leg}  # the TG these results used (the default before tg_simple)
  sim: {preset: v1}   # the physics its results were made with (bench/studies/turning_fidelity.md)
  max_iterations: 0
  max_env_steps: 1000000
  checkpoint_every: 10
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
    path: paths/bend_left.yaml
    latent_dim: 4
    ars: {num_directions: 16}
  - name: expert_pretrain
    method: expert
    task: expert_pretrain
    seeds: [1, 2]
  - name: latent_path2
    method: latent
    path: paths/s_right_left.yaml
    init_from: latent_path1
    freeze: [low_level]
    inherit: [latent_dim, low_level_bias, ars.num_directions, ars.top_directions]
    seeds: [1, 2]
  - name: latent2_path1
    method: latent
    path: paths/bend_left.yaml
    latent_dim: 2
    ars: {num_directions: 16}
    seeds: [1, 2, 3]
