# The quick experiment as it was until 2026-12-23 (bench/experiments/quick.yaml
# then; its committed results are results/reference/quick/, written under the
# name "quick"): the per-leg TG and the first path 1 (paths/path1_v1.yaml).
# The quick scale of `make reproduce-all` is now bench/experiments/quick.yaml.
# the paper's comparison at one setting per method, 5 seeds, with path 3 as a
# check of generalisation. Hyper-parameters come from the studies
# (bench/LEVERS.md, "Learning budget"); the full sweeps stay in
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
# Re-planned on 2026-12-18 from the studies since the first quick run (0.5 M
# per path-1 run, uncoupled gait: no method reached any goal):
#   - frequency_coupling 1 for every method (study_gait.yaml: one frequency
#     for all legs keeps the trot; with it flat and latent reach path 1's goal
#     on both sweep seeds within 2.1 M env steps, uncoupled flat never did);
#   - the expert's low level pre-trained with the coupled gait at alpha 40,
#     full steering at 0.3 rad/s, b = N, for 3 M env steps (study_levers.yaml:
#     at 1 M only seed 2 of 5 steered both ways, at 3 M seeds 4 and 5 too;
#     seed 3 did not, seed 1 is first measured here);
#   - path-1 budgets of 2 M env steps (the coupled runs reached the goal at
#     0.43-2.07 M on the sweep seeds, the expert at 2.87 M on one);
#   - stop_at_goal on the runs whose policy nothing reuses (flat and expert on
#     every path, latent on paths 2 and 3): steps until the goal are those of
#     the run without it, and the time is spent where it is needed. The
#     latent path-1 runs train to their budget, as the paper's, since their
#     low level is what the transfers reuse;
#   - transfers at 0.5 M (over an ideal steering low level the paper's high
#     level needs 0.37 M on path 2 and 0.29 M on path 3: `hrl path unicycle`).
#   - the expert's high level (8 weights over the frozen low level) at ARS
#     step 0.03, twice the others' (study_rest.yaml, 2026-12-18: on path 1
#     it reaches the goal on 2 seeds of 5 within 2 M env steps, at 0.015 on
#     none; N 16 and b 8 on 1). Flat and latent keep 0.015.
#
# 52 runs, at most 64 M env steps (15 M of expert pre-training, 34 M on
# path 1, 15 M of transfers; stop_at_goal makes it less). On the 2-core AMD
# EPYC at 4,000-7,000 training env steps/s: bench/studies/quick.md, "The quick
# experiment", has the wall time measured.
#
# Run from the repository root:   hrl batch bench/experiments/quick_v1.yaml
experiment: quick_v1
description: flat vs expert vs latent on path 1, transfer to paths 2 and 3, 5 seeds, one setting each, coupled gait
seeds: [1, 2, 3, 4, 5]
sweep_seeds: [1, 2]
select: {by: final_eval_return, last_evals: 5}
defaults:
  sim: {preset: v1}   # the physics its results were made with (bench/studies/turning_fidelity.md)
  max_iterations: 0
  max_env_steps: 2000000      # BUDGET: path-1 runs
  checkpoint_every: 5
  no_progress_s: 2            # the study: fewer steps per update, same goal criterion
  no_progress_m: 0.1
  stop_at_goal: true
  pmtg: {generator: per_leg, frequency_coupling: 1}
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
    max_env_steps: 3000000    # BUDGET: expert pre-training
    no_progress_s: 0          # no path: the rule does not apply
    stop_at_goal: false       # no path, no goal
    # The paper's reward with the forward term's weight halved (alpha 40),
    # full steering at 0.3 rad/s and every direction in the update (b = N):
    # bench/studies/study_expert.md, "A fair expert baseline" and "Levers for the second
    # turn".
    ars: {top_directions: 8}
    expert: {max_turn_rate_radps: 0.3, alpha: 40}
  - name: flat_path1
    method: flat
    path: paths/path1_v1.yaml
  - name: expert_path1
    method: expert
    path: paths/path1_v1.yaml
    init_from: expert_pretrain
    freeze: [low_level]
    ars: {step_size: 0.03}    # the expert's high level (study_rest.yaml)
  - name: latent_path1
    method: latent
    path: paths/path1_v1.yaml
    stop_at_goal: false       # its low level is reused: train to the budget
    grid:
      latent_dim: [2, 4]      # chosen on sweep seeds 1, 2 by `select`
  - name: flat_path2
    max_env_steps: 500000     # BUDGET: transfer runs
    method: flat
    path: paths/path2.yaml
  - name: expert_path2
    max_env_steps: 500000     # BUDGET: transfer runs
    method: expert
    path: paths/path2.yaml
    init_from: expert_pretrain
    freeze: [low_level]
    ars: {step_size: 0.03}    # the expert's high level (study_rest.yaml)
  - name: latent_path2
    max_env_steps: 500000     # BUDGET: transfer runs
    method: latent
    path: paths/path2.yaml
    init_from: latent_path1
    freeze: [low_level]
    inherit: [latent_dim, low_level_bias]
  - name: flat_path3
    max_env_steps: 500000     # BUDGET: transfer runs
    method: flat
    path: paths/path3.yaml
  - name: expert_path3
    max_env_steps: 500000     # BUDGET: transfer runs
    method: expert
    path: paths/path3.yaml
    init_from: expert_pretrain
    freeze: [low_level]
    ars: {step_size: 0.03}    # the expert's high level (study_rest.yaml)
  - name: latent_path3
    max_env_steps: 500000     # BUDGET: transfer runs
    method: latent
    path: paths/path3.yaml
    init_from: latent_path1
    freeze: [low_level]
    inherit: [latent_dim, low_level_bias]
