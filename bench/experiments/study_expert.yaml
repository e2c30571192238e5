# Learning-budget study, part 3: a fair expert baseline, one whose
# pre-trained low level steers both ways for every seed. Paper's reward
# (alpha 80, one command per episode) unless a stage says otherwise; sweep
# seeds 1, 2; results: bench/studies/study_expert.md, "A fair expert baseline".
#
# The hypothesis behind top_directions = num_directions: every direction of an
# iteration is measured on its own steering command, so the top-b rule ranks
# directions mostly by how easy their command is for the current policy (a
# right-drifting policy scores highest on right turns) and the update then
# improves the turn it already makes. With b = N every direction counts.
#
# Run from the repository root:   hrl batch bench/experiments/study_expert.yaml
experiment: study_expert
description: expert pre-training levers (top-b selection, antithetic commands, budget), sweep seeds
seeds: [1, 2]
sweep_seeds: [1, 2]
select: {by: final_eval_return, last_evals: 5}
defaults:
  pmtg: {generator: per_leg}  # the TG these results used (the default before tg_simple)
  sim: {preset: v1}   # the physics its results were made with (bench/studies/turning_fidelity.md)
  method: expert
  task: expert_pretrain
  max_iterations: 0
  max_env_steps: 1000000      # BUDGET: every run
  checkpoint_every: 5
  ars:
    version: V2
    num_directions: 8
    top_directions: 4
    step_size: 0.015
    noise_std: 0.03
    eval_episodes: 1
stages:
  # Every direction in the update (b = N = 8).
  - name: pre_allb
    ars: {top_directions: 8}
  # b = N with antithetic commands (l for the first half, -l for the second).
  - name: pre_allb_anti
    ars: {top_directions: 8}
    expert: {antithetic_command: true}
  # The paper's settings, three times the budget.
  # Seed 2 first: the one that learnt no left turn at 1 M (seed 1 did).
  - name: pre_long
    max_env_steps: 3000000    # BUDGET
    seeds: [2]
    sweep_seeds: [2]
  # b = N at twice the budget (2 M): does the low level turn more sharply?
  # Path 1's first bend needs 0.23-0.35 rad/s at the expert's speeds
  # (bench/studies/study_long.md, "Budgets above 1 M env steps"); at 1 M it turns left
  # at 0.03-0.12 rad/s at input -0.5.
  - name: pre_allb_2m
    max_env_steps: 2000000    # BUDGET
    ars: {top_directions: 8}
  # Sharper turns (2026-12-17, fourth session). The b = N low levels turn
  # left at 0.03-0.12 rad/s at input -0.5, a third to a half of what path 1's
  # first bend needs at their speed, and a longer pre-training makes them
  # walk faster rather than turn more sharply (pre_allb_2m). Two ways to make
  # turning worth more against speed, one at a time, same formula otherwise:
  # a lower forward cap (0.0015 m per 6 ms step = 0.25 m/s: speed above it
  # buys nothing), or full steering at half the yaw rate (0.3 rad/s, what the
  # bend needs at 0.3-0.4 m/s: each rad/s of turn is worth twice as much).
  - name: pre_allb_cap15
    ars: {top_directions: 8}
    expert: {forward_cap_m: 0.0015}
  - name: pre_allb_turn03
    ars: {top_directions: 8}
    expert: {max_turn_rate_radps: 0.3}
