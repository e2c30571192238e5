# Learning-budget study, part 7: levers for the second turn.
# Every linear policy trained so far on a two-turn path (path 2, path1_lr;
# flat and latent, coupled gait, 3 M env steps, sweep seeds 1 and 2) stops in
# its second turn (bench/studies/study_gait.md, "What the low levels can steer"): on
# path 2 both methods' final policies turn right to a heading of about -0.7
# rad and hold it until they leave the region, short of the left bend. Twice
# the budget and N = 16 did not get flat past it. Here, one lever at a time
# against study_gait.yaml's flat_path2_fc1 and latent_path2_fc1 (same
# settings otherwise: N 8, b 4, step 0.015, noise 0.03, the no-progress rule
# at 2 s, frequency coupling 1, 3 M env steps), stopping at the first
# evaluation that reaches the goal:
#
#   *_nu015   ARS's exploration noise halved (0.015): a perturbation of 0.03
#             often wrecks an episode (perturbed returns 0.6-3.3 m around a
#             policy at 3.3), and a pair where one side falls dominates the
#             update with a difference that says nothing about the bend.
#   *_t30     training episodes of 30 s instead of the path's 20 s
#             (episode_time_limit_s 30), evaluation episodes still of 20 s
#             (eval_time_limit_s 20: the goal is judged as before). The
#             reward, termination and no-progress rule are unchanged; a slow
#             policy (flat's seed 2 ran out of time at 0.86 of path 2) gets
#             to practise the second bend before it is fast enough to reach
#             it in 20 s.
#
# And the expert's pre-training (bench/studies/study_gait.md, "What the low levels can
# steer"): with the coupled gait at alpha 40 and full steering at 0.3 rad/s
# (study_gait.yaml's pre_turn03_a40_fc1) only seed 2 of 5 steers both ways;
# seeds 3-5 walk at 0.40-0.57 m/s and hardly turn, as if the forward term
# still won. Two ways to make turning worth more, one each, 5 seeds, 1 M env
# steps, b = N:
#
#   pre_a20_fc1          the forward term's weight halved again (alpha 20)
#   pre_turn015_a40_fc1  full steering reward at 0.15 rad/s instead of 0.3
#                        (about what paths 1-3 need at 0.3 m/s: 0.38-0.46
#                        1/m is 0.11-0.14 rad/s)
#   pre_allb_turn03_fc0  study_expert.yaml's pre_allb_turn03 (alpha 80, full
#                        steering at 0.3 rad/s, b = N) without the coupling,
#                        where it steered both ways on seeds 1 and 2: on
#                        seeds 3-5 (and seed 1 again, as a check that this
#                        config reproduces it)
#   pre_turn03_a40_fc1_3m  study_gait.yaml's pre_turn03_a40_fc1 for 3 M env
#                        steps instead of 1 M, on the seeds that did not
#                        steer both ways (3-5): in every coupled variant the
#                        seed that steers (2) earns the highest return, so
#                        the others may only need more updates
#
# Results: bench/studies/study_levers.md, "Levers for the second turn".
#
# Run from the repository root:   hrl batch bench/experiments/study_levers.yaml
experiment: study_levers
description: levers for the second turn of a two-turn path (path 2 from scratch), flat and latent k 4, 3 M, sweep seeds
seeds: [1, 2]
sweep_seeds: [1, 2]
select: {by: final_eval_return, last_evals: 5}
defaults:
  sim: {preset: v1}   # the physics its results were made with (bench/studies/turning_fidelity.md)
  max_iterations: 0
  max_env_steps: 3000000      # BUDGET: path runs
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
  - name: flat_path2_nu015
    method: flat
    path: paths/path2.yaml
    ars: {noise_std: 0.015}
  - name: latent_path2_nu015
    method: latent
    latent_dim: 4
    path: paths/path2.yaml
    ars: {noise_std: 0.015}
  - name: flat_path2_t30
    method: flat
    path: paths/path2.yaml
    episode_time_limit_s: 30
    eval_time_limit_s: 20
  - name: latent_path2_t30
    method: latent
    latent_dim: 4
    path: paths/path2.yaml
    episode_time_limit_s: 30
    eval_time_limit_s: 20
  - name: pre_a20_fc1
    method: expert
    task: expert_pretrain
    seeds: [1, 2, 3, 4, 5]
    max_env_steps: 1000000    # BUDGET: expert pre-training
    no_progress_s: 0
    stop_at_goal: false
    ars: {top_directions: 8}
    expert: {max_turn_rate_radps: 0.3, alpha: 20}
  - name: pre_turn015_a40_fc1
    method: expert
    task: expert_pretrain
    seeds: [1, 2, 3, 4, 5]
    max_env_steps: 1000000    # BUDGET: expert pre-training
    no_progress_s: 0
    stop_at_goal: false
    ars: {top_directions: 8}
    expert: {max_turn_rate_radps: 0.15, alpha: 40}
  - name: pre_allb_turn03_fc0
    method: expert
    task: expert_pretrain
    seeds: [1, 3, 4, 5]
    sweep_seeds: [1]
    max_env_steps: 1000000    # BUDGET: expert pre-training
    no_progress_s: 0
    stop_at_goal: false
    ars: {top_directions: 8}
    expert: {max_turn_rate_radps: 0.3}
    pmtg: {frequency_coupling: 0}
  - name: pre_turn03_a40_fc1_3m
    method: expert
    task: expert_pretrain
    seeds: [3, 4, 5]
    sweep_seeds: [3]
    max_env_steps: 3000000    # BUDGET: expert pre-training
    no_progress_s: 0
    stop_at_goal: false
    ars: {top_directions: 8}
    expert: {max_turn_rate_radps: 0.3, alpha: 40}
